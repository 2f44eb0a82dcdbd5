# Shannon entropy of Voronoi cluster classes (issue 4): H(n) per packing, the entropy
# density s = H(n+1) - H(n) over the window where H(n) stays well below ln m_eff, and the
# mu = 0 value that equation_of_state takes as s(phi_RCP). Uses STATE_POINTS and packing_dir
# (common.smk).

SHANNON_CONFIG = config["shannon"]


rule shannon:
    input:
        final=f"{packing_dir('{sp}')}/final.dump",
        contacts=f"{packing_dir('{sp}')}/contacts.dump",
        summary=f"{packing_dir('{sp}')}/summary.json",
    output:
        H=f"{RESULTS}/shannon/{{sp}}/H.csv",
        entropy=f"{RESULTS}/shannon/{{sp}}/entropy.csv",
    log:
        f"{RESULTS}/logs/shannon/{{sp}}.log",
    conda:
        "../envs/jammed.yaml"
    params:
        n_min=SHANNON_CONFIG["n_min"],
        n_max=SHANNON_CONFIG["n_max"],
        m=SHANNON_CONFIG["m"],
        min_face_area=SHANNON_CONFIG["min_face_area"],
        mark_seed=SHANNON_CONFIG["mark_seed"],
        bias_correction=SHANNON_CONFIG["bias_correction"],
        window_n_min=SHANNON_CONFIG["window_n_min"],
        ceiling_margin=SHANNON_CONFIG["ceiling_margin"],
        max_class_fraction=SHANNON_CONFIG["max_class_fraction"],
        s_estimator=SHANNON_CONFIG["s_estimator"],
        bootstrap=SHANNON_CONFIG["bootstrap"],
        seed=SHANNON_CONFIG["seed"],
    script:
        "../scripts/shannon.py"


rule shannon_tables:
    input:
        H=expand(f"{RESULTS}/shannon/{{sp}}/H.csv", sp=STATE_POINTS),
        entropy=expand(f"{RESULTS}/shannon/{{sp}}/entropy.csv", sp=STATE_POINTS),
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
    log:
        f"{RESULTS}/logs/shannon_tables.log",
    conda:
        "../envs/jammed.yaml"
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
