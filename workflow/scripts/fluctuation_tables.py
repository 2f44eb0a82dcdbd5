"""Rule `fluctuation_tables`: fluctuations.csv and fluctuation_density.csv over all packings."""

from analysis.steps import redirect_log, step_inputs
from analysis.steps.fluctuations import fluctuation_tables

sm = snakemake  # noqa: F821 (injected by Snakemake)
with redirect_log(sm.log[0]):
    fluctuation_tables(**step_inputs(sm.input), **sm.output, **sm.params)
