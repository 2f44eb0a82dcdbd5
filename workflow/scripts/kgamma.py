"""Rule `kgamma`: k-Gamma fits of the single-cell Voronoi volumes of every packing."""

from analysis.steps import redirect_log, step_inputs
from analysis.steps.kgamma import kgamma

sm = snakemake  # noqa: F821 (injected by Snakemake)
with redirect_log(sm.log[0]):
    kgamma(**step_inputs(sm.input), **sm.output, **sm.params)
