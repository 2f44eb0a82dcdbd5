"""Rule `packings_table`: results/tables/packings.csv, one row per packing."""

from analysis.steps import redirect_log, step_inputs
from analysis.steps.packing import packings_table

sm = snakemake  # noqa: F821 (injected by Snakemake)
with redirect_log(sm.log[0]):
    packings_table(**step_inputs(sm.input), **sm.output, **sm.params)
