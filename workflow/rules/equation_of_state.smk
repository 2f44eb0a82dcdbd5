# Compactivity X(phi), Eq. (1), and entropy s(phi), Eq. (2), per Z(mu) line; figures 1c, 1d.
#
# The Shannon table is an input of `equation_of_state` only when
# equation_of_state.s_rcp_source is "shannon" (then its mu = 0 mean s is the integration
# constant s(phi_RCP)); with "value" the configured s_rcp is used and the Shannon stage is
# not triggered.

EOS_CONFIG = config["equation_of_state"]
EOS_INPUT = {"fluctuations": f"{RESULTS}/tables/fluctuation_density.csv"}
if S_RCP_SOURCE == "shannon":
    EOS_INPUT["shannon"] = SHANNON_ENTROPY_TABLE


rule equation_of_state:
    input:
        unpack(lambda wildcards: EOS_INPUT),
    output:
        table=report(
            f"{RESULTS}/tables/equation_of_state.csv",
            caption="../report/equation_of_state.rst",
            category="Tables",
            subcategory="Equation of state",
        ),
        provenance=f"{RESULTS}/tables/equation_of_state.csv.provenance.json",
    log:
        f"{RESULTS}/logs/equation_of_state.log",
    conda:
        "../envs/jammed.yaml"
    params:
        sigma2_model=EOS_CONFIG["sigma2_model"],
        degree=EOS_CONFIG["degree"],
        phi_rlp=EOS_CONFIG["phi_rlp"],
        phi_rcp_source=EOS_CONFIG["phi_rcp_source"],
        phi_rcp=EOS_CONFIG["phi_rcp"],
        s_rcp_source=EOS_CONFIG["s_rcp_source"],
        s_rcp=EOS_CONFIG["s_rcp"],
        s_rcp_err=EOS_CONFIG["s_rcp_err"],
        n_grid=EOS_CONFIG["n_grid"],
        n_boot=EOS_CONFIG["n_boot"],
        seed=EOS_CONFIG["seed"],
    script:
        "../scripts/equation_of_state.py"


rule fig1c:
    input:
        table=rules.equation_of_state.output.table,
    output:
        figure=report(
            f"{RESULTS}/figures/fig1c.png",
            caption="../report/fig1c.rst",
            category="Figure 1",
            subcategory="Panels",
        ),
    log:
        f"{RESULTS}/logs/fig1c.log",
    conda:
        "../envs/jammed.yaml"
    script:
        "../scripts/fig1c.py"


rule fig1d:
    input:
        table=rules.equation_of_state.output.table,
    output:
        figure=report(
            f"{RESULTS}/figures/fig1d.png",
            caption="../report/fig1d.rst",
            category="Figure 1",
            subcategory="Panels",
        ),
    log:
        f"{RESULTS}/logs/fig1d.log",
    conda:
        "../envs/jammed.yaml"
    script:
        "../scripts/fig1d.py"
