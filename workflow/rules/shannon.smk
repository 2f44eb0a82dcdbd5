# Shannon entropy of Voronoi cluster classes (issue 4): H(n) per packing, the entropy
# density s = H(n+1) - H(n) over the window where H(n) stays well below ln m_eff, and the
# mu = 0 value that equation_of_state takes as s(phi_RCP). Uses STATE_POINTS and packing_dir
# (common.smk).

SHANNON_RESULTS = config["results_dir"]
SHANNON_CONFIG = config["shannon"]


rule shannon:
    input:
        final=f"{packing_dir('{sp}')}/final.dump",
        contacts=f"{packing_dir('{sp}')}/contacts.dump",
        summary=f"{packing_dir('{sp}')}/summary.json",
    output:
        H=f"{SHANNON_RESULTS}/shannon/{{sp}}/H.csv",
        entropy=f"{SHANNON_RESULTS}/shannon/{{sp}}/entropy.csv",
    log:
        f"{SHANNON_RESULTS}/logs/shannon/{{sp}}.log",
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
        H=expand(f"{SHANNON_RESULTS}/shannon/{{sp}}/H.csv", sp=STATE_POINTS),
        entropy=expand(f"{SHANNON_RESULTS}/shannon/{{sp}}/entropy.csv", sp=STATE_POINTS),
    output:
        shannon=f"{SHANNON_RESULTS}/tables/shannon.csv",
        shannon_entropy=f"{SHANNON_RESULTS}/tables/shannon_entropy.csv",
        shannon_thresholds=f"{SHANNON_RESULTS}/tables/shannon_thresholds.csv",
    log:
        f"{SHANNON_RESULTS}/logs/shannon_tables.log",
    script:
        "../scripts/shannon_tables.py"


rule shannon_figure:
    input:
        shannon=rules.shannon_tables.output.shannon,
        shannon_entropy=rules.shannon_tables.output.shannon_entropy,
    output:
        figure=f"{SHANNON_RESULTS}/figures/shannon.png",
    log:
        f"{SHANNON_RESULTS}/logs/shannon_figure.log",
    script:
        "../scripts/shannon_figure.py"
