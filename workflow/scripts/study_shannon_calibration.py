"""Rule `study_shannon_calibration`: the Shannon error against the replica scatter."""

from analysis.steps import redirect_log
from analysis.studies.shannon_calibration import study_shannon_calibration

sm = snakemake  # noqa: F821 (injected by Snakemake)
with redirect_log(sm.log[0]):
    study_shannon_calibration(sm.params.folders, sm.params.shannon, sm.output.table,
                              sm.output.summary)  # fmt: skip
