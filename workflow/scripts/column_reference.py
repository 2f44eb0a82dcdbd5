"""Rule `column_reference`: docs/columns.md and the report captions' column lists."""

from analysis.steps import redirect_log
from analysis.steps.column_reference import column_reference

sm = snakemake  # noqa: F821 (injected by Snakemake)
with redirect_log(sm.log[0]):
    column_reference(sm.output.columns, sm.output.captions)
