"""Rule `deck_defaults`: the index defaults of lammps_inputs/jam.in and gas.in, from the schema."""

from analysis.steps import redirect_log
from analysis.steps.deck_defaults import deck_defaults

sm = snakemake  # noqa: F821 (injected by Snakemake)
with redirect_log(sm.log[0]):
    deck_defaults(sm.output.decks, sm.params.texts)
