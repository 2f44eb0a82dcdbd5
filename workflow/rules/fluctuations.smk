# Voronoi volume fluctuations: per packing, <W_n> and var(W_n) of clusters of n
# contacting particles (and of the n nearest centres), the surface-corrected extensive fit
# -> fluctuation density sigma2; tables over all state points (STATE_POINTS, common.smk);
# figure 1b; k-Gamma fits of the single-cell volumes.


rule fluctuations:
    input:
        unpack(packing_inputs),
    output:
        clusters=f"{RESULTS}/fluctuations/{{sp}}/clusters.csv",
        record=f"{RESULTS}/fluctuations/{{sp}}/density.json",
        cluster_volumes=f"{RESULTS}/fluctuations/{{sp}}/cluster_volumes.csv",
    log:
        f"{RESULTS}/logs/fluctuations/{{sp}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/fluctuations/{{sp}}.tsv"
    conda:
        "../envs/jammed.yaml"
    resources:
        runtime=config["cluster"]["fluctuations"]["runtime_minutes"],
        mem_mb=config["cluster"]["fluctuations"]["mem_mb"],
    params:
        config=config["fluctuations"],
    script:
        "../scripts/fluctuations.py"


rule fluctuation_tables:
    input:
        **with_checksums(
            {
                "clusters": expand(
                    f"{RESULTS}/fluctuations/{{sp}}/clusters.csv", sp=STATE_POINTS
                ),
                "records": expand(
                    f"{RESULTS}/fluctuations/{{sp}}/density.json", sp=STATE_POINTS
                ),
            }
        ),
        state_points_stamp=STATE_POINTS_STAMP,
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
    params:
        config=config["fluctuations"],
    script:
        "../scripts/fluctuation_tables.py"


rule fig1b:
    input:
        density=rules.fluctuation_tables.output.density,
        fluctuations=rules.fluctuation_tables.output.fluctuations,
        eos_provenance=f"{RESULTS}/tables/equation_of_state.csv.provenance.json",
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
        color_by=config["fluctuations"]["color_by"],
        max_curves=config["fluctuations"]["max_curves"],
    script:
        "../scripts/fig1b.py"


rule kgamma:
    input:
        **with_checksums(
            {
                "dumps": [packing_files(sp)["dump"] for sp in STATE_POINTS],
                "summaries": [packing_files(sp)["summary"] for sp in STATE_POINTS],
            }
        ),
        state_points_stamp=STATE_POINTS_STAMP,
    output:
        table=report(
            f"{RESULTS}/tables/kgamma.csv",
            caption="../report/kgamma.rst",
            category="Tables",
            subcategory="Fluctuations",
        ),
        histograms=f"{RESULTS}/tables/kgamma_histograms.csv",
    log:
        f"{RESULTS}/logs/kgamma.log",
    conda:
        "../envs/jammed.yaml"
    params:
        config=config["kgamma"],
    script:
        "../scripts/kgamma.py"


rule kgamma_figure:
    input:
        table=rules.kgamma.output.table,
        histograms=rules.kgamma.output.histograms,
    output:
        figure=report(
            f"{RESULTS}/figures/kgamma.png",
            caption="../report/kgamma_figure.rst",
            category="Figures",
            subcategory="Single cells",
        ),
    log:
        f"{RESULTS}/logs/kgamma_figure.log",
    conda:
        "../envs/jammed.yaml"
    script:
        "../scripts/kgamma_figure.py"
