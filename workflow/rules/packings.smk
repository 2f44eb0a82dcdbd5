# Make the jammed packings with LAMMPS, then tabulate and plot them.

from analysis.campaign import check_programs, gas_id, gas_params
from analysis.steps.characterise import characterise_criteria
from analysis.steps.jamming_point import ladder_deck_stamp
from analysis.steps.packing import deck_stamp, gas_stamp, params_stamp

#: The LAMMPS deck of a packing; the include it reads (gas_agitate.in) sits beside it.
DECK = Path(workflow.basedir) / "lammps_inputs" / "jam.in"
#: The deck of the initial gas, with its includes gas_rest.in, gas_fluid.in, gas_agitated.in.
GAS_DECK = Path(workflow.basedir) / "lammps_inputs" / "gas.in"
#: The deck's sha256, rewritten only when the deck changes: packings rerun after an edit of
#: the deck, not after a fresh clone (analysis.steps.packing.deck_stamp).
DECK_STAMP = str(deck_stamp(RESULTS, DECK))
LADDER_DECK_STAMP = str(ladder_deck_stamp(RESULTS))
#: The gas of each state point, and what each gas is made from: one gas per (N, phi_i,
#: seed, gas settings), shared by every mu and Gamma.
GAS_OF = {sp: gas_id(config, SWEEP[sp]) for sp in SWEEP}
GASES = {GAS_OF[sp]: gas_params(config, SWEEP[sp]) for sp in SWEEP}
#: Each gas's stamp (its params, the LAMMPS launch, the sha256 of gas.in and its includes),
#: rewritten only when it changes: an edit of jam.in never remakes a gas
#: (analysis.steps.packing.gas_stamp).
GAS_STAMPS = {
    g: str(gas_stamp(RESULTS, g, GASES[g], config["lammps"], GAS_DECK)) for g in GASES
}
#: Each packing's params, rewritten only when they change: an edited protocol or material
#: key reruns its packings also from a checkout with no .snakemake/
#: (analysis.steps.packing.params_stamp).
PARAMS_STAMPS = {
    sp: str(params_stamp(RESULTS, sp, packing_params(config, SWEEP[sp]), DECK))
    for sp in SWEEP
}


onstart:
    # LAMMPS and the MPI launcher exist before the first job (not checked in a dry run).
    check_programs(config)


#: The resources of the rules that run LAMMPS on lammps.mpi_ranks (gas, packing) on a
#: scheduler. With several ranks the job starts LAMMPS with lammps.mpiexec ("srun --mpi=pmi2"
#: on SLURM) itself: the mpi resource tells the SLURM plugins so (no `srun -n1` around the
#: job, whose own srun would never get a step); "" with one rank.
LAMMPS_RESOURCES = dict(
    runtime=config["lammps"]["runtime_minutes"],
    mem_mb=config["lammps"]["mem_mb"],
    tasks=config["lammps"]["mpi_ranks"],
    cpus_per_task=config["lammps"]["omp_threads"],
    mpi=config["lammps"]["mpiexec"] if config["lammps"]["mpi_ranks"] > 1 else "",
)


rule gas:
    """One initial gas: LAMMPS gas.in, written as a restart file that every packing of its
    (N, phi_i, seed) is compressed from."""
    input:
        deck=ancient(str(GAS_DECK)),
        stamp=lambda wildcards: GAS_STAMPS[wildcards.gas],
    output:
        restart=f"{RESULTS}/gas/{{gas}}/gas.restart",
        record=f"{RESULTS}/gas/{{gas}}/gas.json",
    log:
        f"{RESULTS}/logs/gas/{{gas}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/gas/{{gas}}.tsv"
    wildcard_constraints:
        gas="[a-z]+_phii[^/]+",
    conda:
        "../envs/jammed.yaml"
    threads: config["lammps"]["mpi_ranks"] * config["lammps"]["omp_threads"]
    resources:
        **LAMMPS_RESOURCES,
    params:
        physics=lambda wildcards: GASES[wildcards.gas],
        work=lambda wildcards: f"{RESULTS}/work/gas/{wildcards.gas}",
    script:
        "../scripts/gas.py"


rule packing:
    """One jammed packing of the sweep: LAMMPS jam.in with the state point's -var values,
    compressed from its gas."""
    input:
        gas=lambda wildcards: f"{RESULTS}/gas/{GAS_OF[wildcards.sp]}/gas.restart",
        gas_record=lambda wildcards: f"{RESULTS}/gas/{GAS_OF[wildcards.sp]}/gas.json",
        # the deck's date is not compared (a fresh clone dates it now); its text is, by the
        # stamp (analysis.steps.packing.deck_stamp)
        deck=ancient(str(DECK)),
        deck_stamp=DECK_STAMP,
        # its params: Snakemake compares them only with the .snakemake/ of the checkout
        params_stamp=lambda wildcards: PARAMS_STAMPS[wildcards.sp],
    output:
        dump=f"{RESULTS}/packing/{{sp}}/final.dump",
        contacts=f"{RESULTS}/packing/{{sp}}/contacts.dump",
        thermo=f"{RESULTS}/packing/{{sp}}/thermo.csv",
        summary=f"{RESULTS}/packing/{{sp}}/summary.json",
        # the jammed state with its tangential contact history (rule jamming_point)
        restart=f"{RESULTS}/packing/{{sp}}/final.restart",
    log:
        f"{RESULTS}/logs/packing/{{sp}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/packing/{{sp}}.tsv"
    wildcard_constraints:
        sp="mu[^/]+",
    conda:
        "../envs/jammed.yaml"
    threads: config["lammps"]["mpi_ranks"] * config["lammps"]["omp_threads"]
    resources:
        **LAMMPS_RESOURCES,
    params:
        physics=lambda wildcards: packing_params(config, SWEEP[wildcards.sp]),
        work=lambda wildcards: f"{RESULTS}/work/packing/{wildcards.sp}",
    script:
        "../scripts/packing.py"


rule characterise:
    """Contacts, coordination Z and z, rattlers of one packing (sweep or imported): the
    contact and rattler criteria rerun only this, never LAMMPS."""
    input:
        unpack(packing_outputs),
    output:
        record=f"{RESULTS}/characterise/{{sp}}/characterise.json",
    log:
        f"{RESULTS}/logs/characterise/{{sp}}.log",
    conda:
        "../envs/jammed.yaml"
    params:
        criteria=lambda wildcards: characterise_criteria(config, wildcards.sp),
    script:
        "../scripts/characterise.py"


rule jamming_point:
    """phi_J, Z_J of one sweep packing as p -> 0: the pressure ladder of
    lammps_inputs/jamming_point.in from the packing's final.restart, Hertz fits."""
    input:
        restart=f"{RESULTS}/packing/{{sp}}/final.restart",
        summary=f"{RESULTS}/packing/{{sp}}/summary.json",
        # the ladder deck's content stamp: a deck edit reruns the ladders made with the old
        # deck (analysis.steps.jamming_point.ladder_deck_stamp)
        deck_stamp=LADDER_DECK_STAMP,
    output:
        record=f"{RESULTS}/jamming_point/{{sp}}/jamming_point.json",
        ladder=f"{RESULTS}/jamming_point/{{sp}}/ladder.csv",
    log:
        f"{RESULTS}/logs/jamming_point/{{sp}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/jamming_point/{{sp}}.tsv"
    wildcard_constraints:
        sp="mu[^/]+",
    conda:
        "../envs/jammed.yaml"
    # one LAMMPS rank (analysis.steps.jamming_point): a short ladder from the restart
    resources:
        runtime=config["lammps"]["runtime_minutes"],
        mem_mb=config["lammps"]["mem_mb"],
    params:
        sp=lambda wildcards: wildcards.sp,
        settings=config["jamming_point"],
        criteria=lambda wildcards: characterise_criteria(config, wildcards.sp),
        lammps=config["lammps"],
        work_dir=lambda wildcards: f"{RESULTS}/work/jamming_point/{wildcards.sp}",
    script:
        "../scripts/jamming_point.py"


rule packings_table:
    """results/tables/packings.csv: one row per packing."""
    input:
        **with_checksums(
            {
                "records": [packing_files(sp)["summary"] for sp in STATE_POINTS],
                "homogeneity": expand(
                    f"{RESULTS}/homogeneity/{{sp}}/homogeneity.json", sp=STATE_POINTS
                ),
                "jamming_point": expand(
                    f"{RESULTS}/jamming_point/{{sp}}/jamming_point.json",
                    sp=list(SWEEP),
                ),
            }
        ),
        state_points_stamp=STATE_POINTS_STAMP,
    output:
        table=report(
            f"{RESULTS}/tables/packings.csv",
            caption="../report/packings.rst",
            category="Tables",
            subcategory="Packings",
        ),
    log:
        f"{RESULTS}/logs/packings_table.log",
    conda:
        "../envs/jammed.yaml"
    params:
        homogeneity_sigma=config["packings_table"]["homogeneity_sigma"],
    script:
        "../scripts/packings_table.py"


rule phase_diagram:
    """results/figures/phase_diagram.png: phi against Z with the RLP and RCP lines."""
    input:
        f"{RESULTS}/tables/packings.csv",
    output:
        report(
            f"{RESULTS}/figures/phase_diagram.png",
            caption="../report/phase_diagram.rst",
            category="Figure 1",
            subcategory="Panels",
        ),
    log:
        f"{RESULTS}/logs/phase_diagram.log",
    conda:
        "../envs/jammed.yaml"
    script:
        "../scripts/phase_diagram.py"
