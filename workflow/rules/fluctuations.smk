# Voronoi volume fluctuations (issue 3): per packing, <W_n> and var(W_n) of clusters of n
# contacting particles and the extensive window -> fluctuation density sigma2; tables over
# all state points (STATE_POINTS, common.smk); figure 1b.

FLUCT_CONFIG = config["fluctuations"]
FLUCT_FIG_KEYS = ("color_by", "max_curves")


rule fluctuations:
    input:
        dump=f"{RESULTS}/packing/{{sp}}/final.dump",
        contacts=f"{RESULTS}/packing/{{sp}}/contacts.dump",
        summary=f"{RESULTS}/packing/{{sp}}/summary.json",
    output:
        clusters=f"{RESULTS}/fluctuations/{{sp}}/clusters.csv",
        density=f"{RESULTS}/fluctuations/{{sp}}/density.json",
    log:
        f"{RESULTS}/logs/fluctuations/{{sp}}.log",
    conda:
        "../envs/jammed.yaml"
    params:
        physics={k: v for k, v in FLUCT_CONFIG.items() if k not in FLUCT_FIG_KEYS},
    script:
        "../scripts/fluctuations.py"


rule fluctuation_tables:
    input:
        clusters=expand(f"{RESULTS}/fluctuations/{{sp}}/clusters.csv", sp=STATE_POINTS),
        density=expand(f"{RESULTS}/fluctuations/{{sp}}/density.json", sp=STATE_POINTS),
    output:
        fluctuations=report(
            f"{RESULTS}/tables/fluctuations.csv",
            caption="../report/fluctuations.rst",
            category="Tables",
            subcategory="Fluctuations",
        ),
        density=report(
            f"{RESULTS}/tables/fluctuation_density.csv",
            caption="../report/fluctuation_density.rst",
            category="Tables",
            subcategory="Fluctuations",
        ),
    log:
        f"{RESULTS}/logs/fluctuation_tables.log",
    conda:
        "../envs/jammed.yaml"
    script:
        "../scripts/fluctuation_tables.py"


rule fig1b:
    input:
        density=rules.fluctuation_tables.output.density,
        fluctuations=rules.fluctuation_tables.output.fluctuations,
    output:
        figure=report(
            f"{RESULTS}/figures/fig1b.png",
            caption="../report/fig1b.rst",
            category="Figure 1",
            subcategory="Panels",
        ),
    log:
        f"{RESULTS}/logs/fig1b.log",
    conda:
        "../envs/jammed.yaml"
    params:
        color_by=FLUCT_CONFIG["color_by"],
        max_curves=FLUCT_CONFIG["max_curves"],
    script:
        "../scripts/fig1b.py"
