"""Rule `study_eos_systematics`: treatments A-D of the equation of state.

phi_RLP, s(phi_RCP) and the paper comparison are computed by the step layer today; they are
passed to the study."""

from types import SimpleNamespace

from analysis.steps import redirect_log
from analysis.steps.report import compare_with_paper
from analysis.steps.rlp import rlp_table
from analysis.steps.s_rcp import s_rcp_from_tables
from analysis.studies.eos_systematics import study_eos_systematics

sm = snakemake  # noqa: F821 (injected by Snakemake)
steps = SimpleNamespace(compare_with_paper=compare_with_paper, rlp_table=rlp_table,
                        s_rcp_from_tables=s_rcp_from_tables)  # fmt: skip
with redirect_log(sm.log[0]):
    study_eos_systematics(sm.params.tables, steps, sm.output.table, sm.output.figure)
