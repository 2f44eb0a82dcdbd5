# The composite Figure 1 and the comparison of our numbers with the paper's.
#
# Both read the tables of every stage from <results_dir>/tables/. `fig1` takes s(phi_RCP)
# with the equation_of_state switch (s_rcp_source "shannon" or "value"), as fig1e does;
# `paper_comparison` always reads the Shannon table (s(phi_RCP) ~ 1.1 is compared).

REPORT_TABLES = {
    name: f"{RESULTS}/tables/{name}.csv"
    for name in (
        "packings",
        "fluctuations",
        "fluctuation_density",
        "equation_of_state",
        "shannon_entropy",
        "meso",
    )
}
FIG1_INPUT = {
    key: REPORT_TABLES[key]
    for key in (
        "packings",
        "fluctuations",
        "fluctuation_density",
        "equation_of_state",
        "meso",
    )
}
if S_RCP_SOURCE == "shannon":
    FIG1_INPUT["shannon"] = REPORT_TABLES["shannon_entropy"]


rule fig1:
    input:
        unpack(lambda wildcards: FIG1_INPUT),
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
        s_rcp_source=S_RCP_SOURCE,
        s_rcp=S_RCP,
    script:
        "../scripts/fig1.py"


rule paper_comparison:
    input:
        packings=REPORT_TABLES["packings"],
        equation_of_state=REPORT_TABLES["equation_of_state"],
        shannon=REPORT_TABLES["shannon_entropy"],
        meso=REPORT_TABLES["meso"],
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
    script:
        "../scripts/paper_comparison.py"
