from analysis.steps import redirect_log
from analysis.steps.packing import phase_diagram

with redirect_log(snakemake.log[0]):
    phase_diagram(snakemake.input[0], snakemake.output[0])
