"""Rule `study_shannon_intensivity`: H(n), dH(n) and s of each cluster rule against N
(docs/shannon.md)."""

from analysis.steps import redirect_log
from analysis.studies.shannon_intensivity import study_shannon_intensivity

sm = snakemake  # noqa: F821 (injected by Snakemake)
with redirect_log(sm.log[0]):
    study_shannon_intensivity(sm.params.packings, sm.params.fcc_sizes, sm.params.m,
                              sm.params.shannon, sm.output.table)  # fmt: skip
