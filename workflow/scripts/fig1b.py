"""Rule `fig1b`: fluctuation density against phi, inset extensivity of var(W_n)."""

from analysis.steps import redirect_log
from analysis.steps.fluctuations import fig1b

sm = snakemake  # noqa: F821 (injected by Snakemake)
with redirect_log(sm.log[0]):
    fig1b(
        sm.input.density,
        sm.input.fluctuations,
        sm.output.figure,
        color_by=sm.params.color_by,
        max_curves=sm.params.max_curves,
    )
