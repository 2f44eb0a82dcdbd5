"""Rule `study_sigma2_form`: the collapse verdict, X and s against the form of the sigma2 fit."""

from analysis.steps import redirect_log
from analysis.studies.sigma2_form import study_sigma2_form

sm = snakemake  # noqa: F821 (injected by Snakemake)
with redirect_log(sm.log[0]):
    study_sigma2_form(sm.params.tables, sm.output[0], sm.params.name)
