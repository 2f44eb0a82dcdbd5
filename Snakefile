# The jammed-matter entropy workflow (Briscoe, Song, Wang, Makse, "Entropy of jammed matter").
#
#   snakemake --cores 2                          # default campaign (config.yaml)
#   snakemake --cores 2 --configfile config/paper.yaml
#   snakemake --profile workflow/profiles/slurm --configfile config/paper.yaml
#
# The config is validated against workflow/schemas/config.schema.yaml before any job.


configfile: "config.yaml"


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/packings.smk"
include: "workflow/rules/import_packing.smk"
include: "workflow/rules/fluctuations.smk"
include: "workflow/rules/equation_of_state.smk"
include: "workflow/rules/shannon.smk"
include: "workflow/rules/meso.smk"
include: "workflow/rules/report.smk"


rule all:
    input:
        f"{RESULTS}/tables/packings.csv",
        f"{RESULTS}/figures/phase_diagram.png",
