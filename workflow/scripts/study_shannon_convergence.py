"""Rule `study_shannon_convergence`: H(n) against m and n (docs/shannon_convergence.md)."""

from analysis.steps import redirect_log
from analysis.studies.shannon_convergence import study_shannon_convergence

sm = snakemake  # noqa: F821 (injected by Snakemake)
with redirect_log(sm.log[0]):
    study_shannon_convergence(sm.params.packings, sm.params.shannon, sm.output.table)
