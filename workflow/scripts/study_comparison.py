"""Rule `study_comparison`: a campaign's comparison with the paper, tests apart."""

from analysis.steps import redirect_log
from analysis.studies.comparison import study_comparison

sm = snakemake  # noqa: F821 (injected by Snakemake)
with redirect_log(sm.log[0]):
    study_comparison(sm.params.tables, sm.params.name, sm.output[0])
