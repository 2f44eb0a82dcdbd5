"""Rule `study_eos_systematics`: treatments A-D of the equation of state."""

from analysis.steps import redirect_log
from analysis.studies.eos_systematics import study_eos_systematics

sm = snakemake  # noqa: F821 (injected by Snakemake)
with redirect_log(sm.log[0]):
    study_eos_systematics(sm.params.tables, sm.output.table, sm.output.figure)
