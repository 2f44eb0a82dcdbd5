"""Rule `campaign_record`: the campaign's tables, manifest and figures under results_dir."""

from pathlib import Path

from analysis.steps import redirect_log
from analysis.studies.record import campaign_record

sm = snakemake  # noqa: F821 (injected by Snakemake)
with redirect_log(sm.log[0]):
    figures = {Path(f).stem: f for f in sm.input.figures}
    campaign_record(
        Path(sm.input.tables).parent, Path(sm.output.manifest).parent,
        Path(sm.output.figures[0]).parent, figures, sm.params.configfiles, sm.params.previous,
        sm.params.name, sm.params.docs_dir, sm.params.commit, sm.params.pages,
    )  # fmt: skip
