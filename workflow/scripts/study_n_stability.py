"""Rule `study_n_stability`: the campaign against the same protocol at another N."""

from analysis.steps import redirect_log
from analysis.studies.n_stability import study_n_stability

sm = snakemake  # noqa: F821 (injected by Snakemake)
with redirect_log(sm.log[0]):
    study_n_stability(sm.params.large, sm.params.small, sm.output[0], sm.params.names)
