# The composite Figure 1 and the comparison of our numbers with the paper's.
#
# Both read the tables of every stage from <results_dir>/tables/ and s(phi_RCP) from
# s_rcp.json (rule s_rcp). Rule column_reference writes docs/columns.md from the table
# declarations (analysis/tables.py).

import analysis.tables
from analysis.tables import TABLES

REPORT_TABLES = {
    name: f"{RESULTS}/tables/{name}.csv"
    for name in (
        "packings",
        "fluctuations",
        "fluctuation_density",
        "equation_of_state",
        "meso",
        "rlp",
    )
}


rule fig1:
    input:
        packings=REPORT_TABLES["packings"],
        fluctuations=REPORT_TABLES["fluctuations"],
        fluctuation_density=REPORT_TABLES["fluctuation_density"],
        equation_of_state=REPORT_TABLES["equation_of_state"],
        meso=REPORT_TABLES["meso"],
        s_rcp=S_RCP_JSON,
    output:
        figure=report(
            f"{RESULTS}/figures/fig1.png",
            caption="../report/fig1.rst",
            category="Figure 1",
            subcategory="Composite",
        ),
    log:
        f"{RESULTS}/logs/fig1.log",
    conda:
        "../envs/jammed.yaml"
    params:
        color_by=config["fluctuations"]["color_by"],
        max_curves=config["fluctuations"]["max_curves"],
    script:
        "../scripts/fig1.py"


rule paper_comparison:
    input:
        packings=REPORT_TABLES["packings"],
        equation_of_state=REPORT_TABLES["equation_of_state"],
        s_rcp=S_RCP_JSON,
        meso=REPORT_TABLES["meso"],
        rlp=REPORT_TABLES["rlp"],
        fluctuation_density=REPORT_TABLES["fluctuation_density"],
        overlapping_histograms=f"{RESULTS}/tables/overlapping_histograms.csv",
        eos_provenance=f"{RESULTS}/tables/equation_of_state.csv.provenance.json",
    output:
        table=report(
            f"{RESULTS}/tables/paper_comparison.csv",
            caption="../report/paper_comparison.rst",
            category="Tables",
            subcategory="Comparison with the paper",
        ),
    log:
        f"{RESULTS}/logs/paper_comparison.log",
    conda:
        "../envs/jammed.yaml"
    params:
        plateau_max=config["equation_of_state"]["plateau_max"],
    script:
        "../scripts/paper_comparison.py"


rule column_reference:
    """docs/columns.md and the column lists of the table captions (workflow/report/), from
    the table declarations of analysis/tables.py. Not part of rule all: run it from the
    repository after editing a declaration (tests/unit/test_tables.py checks that the committed
    files are what it writes)."""
    input:
        declarations=analysis.tables.__file__,
    output:
        columns="docs/columns.md",
        captions=[f"workflow/report/{t.name}.rst" for t in TABLES.values() if t.report],
    log:
        f"{RESULTS}/logs/column_reference.log",
    localrule: True
    conda:
        "../envs/jammed.yaml"
    script:
        "../scripts/column_reference.py"


#: The decks' text when the workflow is parsed (rule deck_defaults rewrites them: Snakemake
#: removes a job's outputs before it runs, so the job cannot read them then).
DECK_TEXTS = {
    name: (Path(workflow.basedir) / "lammps_inputs" / name).read_text()
    for name in ("jam.in", "gas.in", "jamming_point.in")
}


rule deck_defaults:
    """The index defaults of lammps_inputs/jam.in, gas.in and jamming_point.in (kept so that
    a deck runs by hand), from the schema: what the workflow passes by -var for the default
    state point (analysis/steps/deck_defaults.py). Not part of rule all: run it from the repository
    after editing a schema default (tests/unit/test_defaults.py checks that the committed
    decks are what it writes)."""
    input:
        schema=str(
            Path(workflow.basedir) / "workflow" / "schemas" / "config.schema.yaml"
        ),
    output:
        decks=[
            "lammps_inputs/jam.in",
            "lammps_inputs/gas.in",
            "lammps_inputs/jamming_point.in",
        ],
    log:
        f"{RESULTS}/logs/deck_defaults.log",
    localrule: True
    conda:
        "../envs/jammed.yaml"
    params:
        texts=DECK_TEXTS,
    script:
        "../scripts/deck_defaults.py"
