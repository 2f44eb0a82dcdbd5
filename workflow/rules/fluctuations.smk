# Voronoi volume fluctuations (issue 3): per packing, <W_n> and var(W_n) of clusters of n
# contacting particles and the extensive window -> fluctuation density sigma2; tables over
# all state points (STATE_POINTS, common.smk); figure 1b.

FLUCT_RESULTS = config["results_dir"]
FLUCT_CONFIG = config["fluctuations"]
FLUCT_FIG_KEYS = ("color_by", "max_curves")


rule fluctuations:
    input:
        dump=f"{FLUCT_RESULTS}/packings/{{sp}}/final.dump",
        contacts=f"{FLUCT_RESULTS}/packings/{{sp}}/contacts.dump",
        summary=f"{FLUCT_RESULTS}/packings/{{sp}}/summary.json",
    output:
        clusters=f"{FLUCT_RESULTS}/fluctuations/{{sp}}/clusters.csv",
        density=f"{FLUCT_RESULTS}/fluctuations/{{sp}}/density.json",
    log:
        f"{FLUCT_RESULTS}/logs/fluctuations/{{sp}}.log",
    params:
        physics={k: v for k, v in FLUCT_CONFIG.items() if k not in FLUCT_FIG_KEYS},
    script:
        "../scripts/fluctuations.py"


rule fluctuation_tables:
    input:
        clusters=expand(
            f"{FLUCT_RESULTS}/fluctuations/{{sp}}/clusters.csv", sp=STATE_POINTS
        ),
        density=expand(
            f"{FLUCT_RESULTS}/fluctuations/{{sp}}/density.json", sp=STATE_POINTS
        ),
    output:
        fluctuations=f"{FLUCT_RESULTS}/tables/fluctuations.csv",
        density=f"{FLUCT_RESULTS}/tables/fluctuation_density.csv",
    log:
        f"{FLUCT_RESULTS}/logs/fluctuation_tables.log",
    script:
        "../scripts/fluctuation_tables.py"


rule fig1b:
    input:
        density=rules.fluctuation_tables.output.density,
        fluctuations=rules.fluctuation_tables.output.fluctuations,
    output:
        figure=f"{FLUCT_RESULTS}/figures/fig1b.png",
    log:
        f"{FLUCT_RESULTS}/logs/fig1b.log",
    params:
        color_by=FLUCT_CONFIG["color_by"],
        max_curves=FLUCT_CONFIG["max_curves"],
    script:
        "../scripts/fig1b.py"
