# Shannon entropy of cluster classes: H(n) per packing for the primary reading
# (random-point clusters of the Voronoi network) and its one-factor alternatives (the
# grown clusters of the paper's "n contacting particles", the contact network, face cuts),
# the entropy density s with its statistical (s_err) and systematic (s_sys) error, and the
# tables over all state points (STATE_POINTS, packing_inputs: common.smk).

SHANNON_CONFIG = config["shannon"]


rule shannon:
    input:
        unpack(packing_inputs),
    output:
        H=f"{RESULTS}/shannon/{{sp}}/H.csv",
        entropy=f"{RESULTS}/shannon/{{sp}}/entropy.csv",
    log:
        f"{RESULTS}/logs/shannon/{{sp}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/shannon/{{sp}}.tsv"
    conda:
        "../envs/jammed.yaml"
    resources:
        runtime=config["cluster"]["shannon"]["runtime_minutes"],
        mem_mb=config["cluster"]["shannon"]["mem_mb"],
    params:
        config=SHANNON_CONFIG,
    script:
        "../scripts/shannon.py"


rule shannon_tables:
    input:
        **with_checksums(
            {
                "H": expand(f"{RESULTS}/shannon/{{sp}}/H.csv", sp=STATE_POINTS),
                "entropy": expand(
                    f"{RESULTS}/shannon/{{sp}}/entropy.csv", sp=STATE_POINTS
                ),
            }
        ),
        state_points_stamp=STATE_POINTS_STAMP,
    output:
        shannon=report(
            f"{RESULTS}/tables/shannon.csv",
            caption="../report/shannon.rst",
            category="Tables",
            subcategory="Shannon",
        ),
        shannon_entropy=report(
            f"{RESULTS}/tables/shannon_entropy.csv",
            caption="../report/shannon_entropy.rst",
            category="Tables",
            subcategory="Shannon",
        ),
        shannon_thresholds=report(
            f"{RESULTS}/tables/shannon_thresholds.csv",
            caption="../report/shannon_thresholds.rst",
            category="Tables",
            subcategory="Shannon",
        ),
        # H(n) and dH(n) of every reading (cluster rule, network, face cut) of every packing
        shannon_readings=f"{RESULTS}/tables/shannon_readings.csv",
    log:
        f"{RESULTS}/logs/shannon_tables.log",
    conda:
        "../envs/jammed.yaml"
    params:
        config=SHANNON_CONFIG,
    script:
        "../scripts/shannon_tables.py"


rule shannon_figure:
    input:
        shannon=rules.shannon_tables.output.shannon,
        shannon_entropy=rules.shannon_tables.output.shannon_entropy,
    output:
        figure=report(
            f"{RESULTS}/figures/shannon.png",
            caption="../report/shannon_figure.rst",
            category="Figures",
            subcategory="Shannon",
        ),
    log:
        f"{RESULTS}/logs/shannon_figure.log",
    conda:
        "../envs/jammed.yaml"
    script:
        "../scripts/shannon_figure.py"
