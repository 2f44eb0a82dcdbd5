"""Rule `overlapping_histograms`: 1/X differences of neighbouring packings from the ratio of
their histograms of the cluster volume W_n, against Eq. (1)'s."""

from analysis.steps import redirect_log, step_inputs
from analysis.steps.overlapping_histograms import overlapping_histograms

sm = snakemake  # noqa: F821 (injected by Snakemake)
with redirect_log(sm.log[0]):
    overlapping_histograms(**step_inputs(sm.input), **sm.output, **sm.params)
