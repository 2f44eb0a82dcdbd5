# Studies of a finished campaign: the pages and figures of docs/ (docs/studies.md).
#
#   snakemake studies --configfile config/paper_scale.yaml --config results_dir=DIR
#
# makes every page, figure and the campaign's record under DIR/studies (each rule reruns
# when its tables change, as any rule does) and then publishes them: rule `studies` has no
# output, so it runs whenever it is asked for, and copies the pages and figures into
# studies.docs_dir (config/paper_scale.yaml: docs/paper_scale) and the record into
# studies.record_dir (campaigns/paper_scale). The code is analysis/studies/ (one module per
# rule). The pages made from tables read studies.tables_dir (default results_dir/tables),
# so that they can also be rebuilt from a committed campaign folder. Not part of rule all.

from analysis.studies.record import git_commit

STUDIES = config["studies"]
#: Where the study rules write: pages, figures and record/.
STUDIES_OUT = f"{RESULTS}/studies"
#: The tables the table-based studies read.
STUDIES_TABLES = STUDIES["tables_dir"] or f"{RESULTS}/tables"
CAMPAIGN = Path(STUDIES["record_dir"]).name or "campaign"
#: The figures the record copies beside the pages.
RECORD_FIGURES = ("fig1", "phase_diagram", "rlp")


localrules:
    studies,
    campaign_record,
    study_physics,
    study_comparison,
    study_history,
    study_seeds,
    study_seeds_physics,
    study_n5e4,
    study_status,
    study_cost,


#: The tables the table-based studies read: {name: path}.
ST = {n: f"{STUDIES_TABLES}/{n}" for n in ("packings.csv", "rlp.csv", "s_rcp.json")}
ST |= {
    n: f"{STUDIES_TABLES}/{n}.csv" for n in ("equation_of_state", "paper_comparison")
}
ST |= {
    n: f"{STUDIES_TABLES}/{n}.csv" for n in ("fluctuation_density", "shannon_entropy")
}
ST["meso"] = f"{STUDIES_TABLES}/meso.csv"
ST["fluctuations"] = f"{STUDIES_TABLES}/fluctuations.csv"
#: Tables folders of the side campaigns (empty list where the config names none).
N_REFERENCE = STUDIES["n_stability_reference"]
SEEDS = STUDIES["seeds_tables"]
N5E4 = {p["page"]: p["tables"] for p in STUDIES["n5e4_pages"]}
#: Characterised packings of the sweep, and those at mu = 0.
CHARACTERISED = [f"{RESULTS}/characterise/{sp}/characterise.json" for sp in SWEEP]
CHARACTERISED_MU0 = [
    f"{RESULTS}/characterise/{sp}/characterise.json"
    for sp, v in SWEEP.items()
    if v["mu"] == 0
]
#: Every input of target `studies`.
STUDY_PAGES = [
    f"{STUDIES_OUT}/{page}.md"
    for page in [
        "physics",
        "comparison",
        "history",
        "sigma2_form",
        "crystallinity",
        "force_balance",
        "status",
        "cost",
        *(["n_stability"] if N_REFERENCE else []),
        *(["seeds", "seeds_physics"] if SEEDS else []),
        *N5E4,
    ]
] + [f"{STUDIES_OUT}/record/manifest.yaml"]
STUDY_FIGURES = [f"{STUDIES_OUT}/{name}.png" for name in RECORD_FIGURES]


rule studies:
    """Every study page of the campaign, its figures and its record, published into
    studies.docs_dir and studies.record_dir (no output: it runs whenever asked for)."""
    input:
        pages=STUDY_PAGES[:-1],
        manifest=STUDY_PAGES[-1],
        figures=STUDY_FIGURES,
    log:
        f"{RESULTS}/logs/studies.log",
    conda:
        "../envs/jammed.yaml"
    params:
        docs_dir=STUDIES["docs_dir"],
        record_dir=STUDIES["record_dir"],
    script:
        "../scripts/studies.py"


rule campaign_record:
    """The campaign's tables (with provenance) and manifest.yaml in its campaign folder,
    its figures beside the pages."""
    input:
        tables=f"{RESULTS}/tables/paper_comparison.csv",
        figures=expand(f"{RESULTS}/figures/{{name}}.png", name=RECORD_FIGURES),
    output:
        tables=directory(f"{STUDIES_OUT}/record/tables"),
        manifest=f"{STUDIES_OUT}/record/manifest.yaml",
        figures=STUDY_FIGURES,
    log:
        f"{RESULTS}/logs/campaign_record.log",
    conda:
        "../envs/jammed.yaml"
    params:
        configfiles=[str(f) for f in workflow.configfiles],
        previous=STUDIES["previous_versions"],
        name=CAMPAIGN,
        docs_dir=STUDIES["docs_dir"],
        commit=lambda w: git_commit(workflow.basedir),
        pages=[Path(p).name for p in STUDY_PAGES[:-1]],
    script:
        "../scripts/campaign_record.py"


rule study_physics:
    input:
        ST["packings.csv"],
        ST["rlp.csv"],
        ST["equation_of_state"],
        ST["paper_comparison"],
    output:
        f"{STUDIES_OUT}/physics.md",
    log:
        f"{RESULTS}/logs/study_physics.log",
    conda:
        "../envs/jammed.yaml"
    params:
        tables=lambda w, input: str(Path(input[0]).parent),
        name=CAMPAIGN,
    script:
        "../scripts/study_physics.py"


rule study_comparison:
    input:
        ST["paper_comparison"],
    output:
        f"{STUDIES_OUT}/comparison.md",
    log:
        f"{RESULTS}/logs/study_comparison.log",
    conda:
        "../envs/jammed.yaml"
    params:
        tables=lambda w, input: str(Path(input[0]).parent),
        name=CAMPAIGN,
    script:
        "../scripts/study_comparison.py"


rule study_history:
    input:
        ST["packings.csv"],
        ST["fluctuation_density"],
        ST["equation_of_state"],
        STUDIES["history_extras"],
    output:
        f"{STUDIES_OUT}/history.md",
    log:
        f"{RESULTS}/logs/study_history.log",
    conda:
        "../envs/jammed.yaml"
    params:
        tables=lambda w, input: str(Path(input[0]).parent),
        extras=STUDIES["history_extras"],
        name=CAMPAIGN,
    script:
        "../scripts/study_history.py"


rule study_sigma2_form:
    input:
        ST["fluctuation_density"],
        ST["s_rcp.json"],
        ST["equation_of_state"],
    output:
        f"{STUDIES_OUT}/sigma2_form.md",
    log:
        f"{RESULTS}/logs/study_sigma2_form.log",
    conda:
        "../envs/jammed.yaml"
    params:
        tables=lambda w, input: str(Path(input[0]).parent),
        name=CAMPAIGN,
    script:
        "../scripts/study_sigma2_form.py"


rule study_n_stability:
    input:
        large=ST["packings.csv"],
        large_tables=[
            ST[n]
            for n in (
                "rlp.csv",
                "fluctuation_density",
                "s_rcp.json",
                "equation_of_state",
                "shannon_entropy",
            )
        ],
        small=[f"{N_REFERENCE}/packings.csv"] if N_REFERENCE else [],
    output:
        f"{STUDIES_OUT}/n_stability.md",
    log:
        f"{RESULTS}/logs/study_n_stability.log",
    conda:
        "../envs/jammed.yaml"
    params:
        large=lambda w, input: str(Path(input.large).parent),
        small=lambda w, input: str(Path(input.small[0]).parent),
        names=[CAMPAIGN, Path(N_REFERENCE).parent.name],
    script:
        "../scripts/study_n_stability.py"


rule study_seeds:
    input:
        tables=[f"{SEEDS}/packings.csv", f"{SEEDS}/rlp.csv"] if SEEDS else [],
        reference_rlp=STUDIES["seeds_reference_rlp"] or [],
    output:
        f"{STUDIES_OUT}/seeds.md",
    log:
        f"{RESULTS}/logs/study_seeds.log",
    conda:
        "../envs/jammed.yaml"
    params:
        tables=lambda w, input: str(Path(input.tables[0]).parent),
        reference_rlp=lambda w, input: input.reference_rlp,
    script:
        "../scripts/study_seeds.py"


rule study_seeds_physics:
    input:
        [
            f"{SEEDS}/{n}.csv"
            for n in ("packings", "rlp", "equation_of_state", "paper_comparison")
        ]
        if SEEDS
        else [],
    output:
        f"{STUDIES_OUT}/seeds_physics.md",
    log:
        f"{RESULTS}/logs/study_seeds_physics.log",
    conda:
        "../envs/jammed.yaml"
    params:
        tables=lambda w, input: str(Path(input[0]).parent),
        name=Path(SEEDS).parent.name,
    script:
        "../scripts/study_physics.py"


rule study_n5e4:
    input:
        lambda w: [
            f"{f}/{t}.csv"
            for f in N5E4[w.page]
            for t in ("packings", "fluctuation_density")
        ],
    output:
        f"{STUDIES_OUT}/{{page}}.md",
    log:
        f"{RESULTS}/logs/study_n5e4/{{page}}.log",
    wildcard_constraints:
        page="|".join(N5E4) or "no_n5e4_page",
    conda:
        "../envs/jammed.yaml"
    params:
        folders=lambda w, input: [str(Path(f).parent) for f in input[::2]],
    script:
        "../scripts/study_n5e4.py"


rule study_crystallinity:
    input:
        [f"{RESULTS}/packing/{sp}/summary.json" for sp in SWEEP],
        [f"{RESULTS}/homogeneity/{sp}/homogeneity.json" for sp in SWEEP],
        CHARACTERISED,
    output:
        f"{STUDIES_OUT}/crystallinity.md",
    log:
        f"{RESULTS}/logs/study_crystallinity.log",
    conda:
        "../envs/jammed.yaml"
    params:
        results_dir=lambda w, input: str(Path(input[0]).parents[2]),
        name=CAMPAIGN,
    script:
        "../scripts/study_crystallinity.py"


rule study_force_balance:
    input:
        CHARACTERISED_MU0,
    output:
        f"{STUDIES_OUT}/force_balance.md",
    log:
        f"{RESULTS}/logs/study_force_balance.log",
    conda:
        "../envs/jammed.yaml"
    params:
        results_dir=lambda w, input: str(Path(input[0]).parents[2]),
        name=CAMPAIGN,
    script:
        "../scripts/study_force_balance.py"


rule study_status:
    input:
        CHARACTERISED,
        [f"{RESULTS}/homogeneity/{sp}/homogeneity.json" for sp in SWEEP],
    output:
        f"{STUDIES_OUT}/status.md",
    log:
        f"{RESULTS}/logs/study_status.log",
    conda:
        "../envs/jammed.yaml"
    params:
        results_dir=lambda w, input: str(Path(input[0]).parents[2]),
        name=CAMPAIGN,
    script:
        "../scripts/study_status.py"


rule study_cost:
    input:
        f"{RESULTS}/tables/paper_comparison.csv",
    output:
        f"{STUDIES_OUT}/cost.md",
    log:
        f"{RESULTS}/logs/study_cost.log",
    conda:
        "../envs/jammed.yaml"
    params:
        results_dirs=lambda w, input: [str(Path(input[0]).parents[1])],
    script:
        "../scripts/study_cost.py"


rule study_eos_systematics:
    """Treatments A-D of the equation of state (docs/eos_systematics.md)."""
    input:
        ST["fluctuation_density"],
        ST["packings.csv"],
        ST["shannon_entropy"],
        ST["meso"],
        ST["fluctuations"],
    output:
        table=f"{STUDIES_OUT}/eos_systematics_tables.md",
        figure=f"{STUDIES_OUT}/eos_systematics.png",
    log:
        f"{RESULTS}/logs/study_eos_systematics.log",
    conda:
        "../envs/jammed.yaml"
    params:
        tables=lambda w, input: str(Path(input[0]).parent),
    script:
        "../scripts/study_eos_systematics.py"


rule study_protocol_study:
    """Rows of the protocol study (docs/protocol_study.md) from the runs of
    studies.protocol_runs."""
    input:
        [f"{r['results_dir']}/tables/packings.csv" for r in STUDIES["protocol_runs"]],
    output:
        table=f"{STUDIES_OUT}/protocol_study_rows.csv",
        rows=f"{STUDIES_OUT}/protocol_study_rows.md",
    log:
        f"{RESULTS}/logs/study_protocol_study.log",
    conda:
        "../envs/jammed.yaml"
    params:
        runs={r["label"]: r["results_dir"] for r in STUDIES["protocol_runs"]},
        mus=STUDIES["protocol_mu"] or None,
    script:
        "../scripts/study_protocol_study.py"


rule study_shannon_calibration:
    """The Shannon error against the replica scatter (docs/shannon_convergence.md)."""
    input:
        [f"{p}/final.dump" for p in STUDIES["calibration_packings"]],
    output:
        table=f"{STUDIES_OUT}/shannon_calibration.csv",
        summary=f"{STUDIES_OUT}/shannon_calibration.md",
    log:
        f"{RESULTS}/logs/study_shannon_calibration.log",
    conda:
        "../envs/jammed.yaml"
    params:
        folders=lambda w, input: [str(Path(f).parent) for f in input],
        shannon=config["shannon"],
    script:
        "../scripts/study_shannon_calibration.py"


rule study_shannon_convergence:
    """H(n) against the sample size m and n (docs/shannon_convergence.md)."""
    input:
        [f"{p['folder']}/final.dump" for p in STUDIES["convergence_packings"]],
    output:
        table=f"{STUDIES_OUT}/shannon_convergence.csv",
    log:
        f"{RESULTS}/logs/study_shannon_convergence.log",
    conda:
        "../envs/jammed.yaml"
    params:
        packings=STUDIES["convergence_packings"],
        shannon=config["shannon"],
    script:
        "../scripts/study_shannon_convergence.py"


rule study_shannon_intensivity:
    """H(n), dH(n) and s of each cluster rule against N (docs/shannon.md)."""
    input:
        [f"{p}/final.dump" for p in STUDIES["intensivity_packings"]],
    output:
        table=f"{STUDIES_OUT}/shannon_intensivity.csv",
    log:
        f"{RESULTS}/logs/study_shannon_intensivity.log",
    conda:
        "../envs/jammed.yaml"
    params:
        packings=STUDIES["intensivity_packings"],
        fcc_sizes=STUDIES["intensivity_fcc_sizes"],
        m=STUDIES["intensivity_m"],
        shannon=config["shannon"],
    script:
        "../scripts/study_shannon_intensivity.py"
