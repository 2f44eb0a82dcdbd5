"""Rule `fig1`: the 2 x 3 composite of Fig. 1, simulation and theory overlaid."""

from analysis.steps import redirect_log
from analysis.steps.report import fig1

sm = snakemake  # noqa: F821 (injected by Snakemake)
with redirect_log(sm.log[0]):
    fig1(
        sm.output.figure,
        packings=sm.input.packings,
        fluctuations=sm.input.fluctuations,
        fluctuation_density=sm.input.fluctuation_density,
        equation_of_state=sm.input.equation_of_state,
        meso=sm.input.meso,
        s_rcp_source=sm.params.s_rcp_source,
        s_rcp=sm.params.s_rcp,
        shannon=sm.input.get("shannon"),
    )
