# s(phi_RCP) (rule s_rcp), phi_RLP as Gamma -> 0 (rule rlp), compactivity X(phi), Eq. (1),
# and entropy s(phi), Eq. (2), per Z(mu) line (rule equation_of_state); figures 1c, 1d;
# the compactivity differences by overlapping histograms (rule overlapping_histograms).
#
# The Shannon table is an input of `s_rcp` only when equation_of_state.s_rcp_source is
# "shannon"; with "value" the Shannon stage is not triggered. rlp.csv is an input of
# `equation_of_state` only when equation_of_state.phi_rlp is "extrapolated".

EOS_CONFIG = config["equation_of_state"]
S_RCP_INPUT = {}
if EOS_CONFIG["s_rcp_source"] == "shannon":
    S_RCP_INPUT["shannon"] = f"{RESULTS}/tables/shannon_entropy.csv"
EOS_INPUT = {
    "fluctuations": f"{RESULTS}/tables/fluctuation_density.csv",
    "s_rcp": S_RCP_JSON,
    # the homogeneity rule (equation_of_state.heterogeneous) and phi_J
    "packings": f"{RESULTS}/tables/packings.csv",
}
if EOS_CONFIG["phi_rlp"] == "extrapolated":
    EOS_INPUT["rlp"] = f"{RESULTS}/tables/rlp.csv"


rule s_rcp:
    input:
        unpack(lambda wildcards: S_RCP_INPUT),
    output:
        estimate=S_RCP_JSON,
    log:
        f"{RESULTS}/logs/s_rcp.log",
    conda:
        "../envs/jammed.yaml"
    params:
        source=EOS_CONFIG["s_rcp_source"],
        value=EOS_CONFIG["s_rcp"],
        value_err=EOS_CONFIG["s_rcp_err"],
    script:
        "../scripts/s_rcp.py"


rule rlp:
    input:
        packings=f"{RESULTS}/tables/packings.csv",
    output:
        table=report(
            f"{RESULTS}/tables/rlp.csv",
            caption="../report/rlp.rst",
            category="Tables",
            subcategory="Equation of state",
        ),
        figure=report(
            f"{RESULTS}/figures/rlp.png",
            caption="../report/rlp.rst",
            category="Figure 1",
            subcategory="Panels",
        ),
    log:
        f"{RESULTS}/logs/rlp.log",
    conda:
        "../envs/jammed.yaml"
    params:
        min_points=EOS_CONFIG["rlp_plateau_points"],
        sigma=EOS_CONFIG["rlp_sigma"],
        n_free=EOS_CONFIG["rlp_n_free"],
    script:
        "../scripts/rlp.py"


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
        settings=EOS_CONFIG,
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


rule overlapping_histograms:
    input:
        **with_checksums(
            {
                "cluster_volumes": expand(
                    f"{RESULTS}/fluctuations/{{sp}}/cluster_volumes.csv",
                    sp=STATE_POINTS,
                ),
            }
        ),
        equation_of_state=rules.equation_of_state.output.table,
        eos_provenance=rules.equation_of_state.output.provenance,
        fluctuation_density=f"{RESULTS}/tables/fluctuation_density.csv",
    output:
        table=report(
            f"{RESULTS}/tables/overlapping_histograms.csv",
            caption="../report/overlapping_histograms.rst",
            category="Tables",
            subcategory="Equation of state",
        ),
        figure=report(
            f"{RESULTS}/figures/overlapping_histograms.png",
            caption="../report/overlapping_histograms.rst",
            category="Figures",
            subcategory="Equation of state",
        ),
    log:
        f"{RESULTS}/logs/overlapping_histograms.log",
    conda:
        "../envs/jammed.yaml"
    params:
        config=config["overlapping_histograms"],
    script:
        "../scripts/overlapping_histograms.py"
