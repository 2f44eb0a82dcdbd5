# Shared helpers of the rules: the validated config, the state points, folders, and the
# checksums of every output (analysis.io: sidecars <file>.sha256).

import sys
from pathlib import Path

from analysis.campaign import (
    packing_params,
    state_points,
    state_points_stamp,
    validate_config,
)
from analysis.io import check_results, checksum_stamp
from analysis.steps.import_packing import external_state_points

validate_config(config)

#: Output root (config key results_dir).
RESULTS = config["results_dir"]

# Before any job: every output that differs from its checksum is moved aside
# (<file>.corrupt), and the checksum of every missing or moved output is re-dated, so that
# Snakemake remakes it and reruns what depends on it (analysis.io.check_results). Only in
# the main process: a job's own Snakemake (cluster, subprocess) must not judge files that
# other jobs are writing.
if workflow.is_main_process:
    for problem in check_results(RESULTS):
        print(f"checksum check: {problem}", file=sys.stderr)


def verified(path):
    """The checksum sidecar of an output, as a further input of the rule that reads it
    (name it ``<name>_stamp``): the rule reruns when the file is remade, found missing or
    found corrupt (analysis.io.checksum_stamp)."""
    return checksum_stamp(path)


#: Sweep state points, {id: {mu, Gamma, phi_i, N, seed}}.
SWEEP = state_points(config)


#: Every packing the analysis stages run on: the sweep, then imported packings.
STATE_POINTS = list(SWEEP) + external_state_points(config)

#: Their ids, rewritten (dated now) only when the set changes: an input of every rule that
#: tabulates all state points, so that an edited sweep makes the new packings also from a
#: checkout with no .snakemake/ (analysis.campaign.state_points_stamp).
STATE_POINTS_STAMP = str(state_points_stamp(RESULTS, STATE_POINTS))

#: s(phi_RCP) with its errors, written by rule `s_rcp` and read by every stage that adds
#: it (equation_of_state, fig1e, fig1, paper_comparison).
S_RCP_JSON = f"{RESULTS}/tables/s_rcp.json"


def packing_dir(sp):
    return f"{RESULTS}/packing/{sp}"


def packing_files(sp):
    """The files of one packing that analysis rules take as input: its dump and contacts,
    and as `summary` its record with the characterisation (rule characterise)."""
    return {
        "dump": f"{packing_dir(sp)}/final.dump",
        "contacts": f"{packing_dir(sp)}/contacts.dump",
        "summary": f"{RESULTS}/characterise/{sp}/characterise.json",
    }


def with_checksums(files):
    """``files`` ({name: path or list of paths}) and, as ``<name>_stamp``, the checksum
    sidecar of each (``verified``); ``analysis.steps.step_inputs`` drops the stamps. A
    deleted or corrupt input is remade and its reader reruns, also when the reader is a
    table over the per-packing files of all state points."""
    return files | {
        f"{k}_stamp": verified(v) if isinstance(v, str) else [verified(p) for p in v]
        for k, v in files.items()
    }


def packing_inputs(wildcards):
    """`input: unpack(packing_inputs)` of every per-packing analysis rule: dump, contacts
    of results/packing/{sp}/, summary = results/characterise/{sp}/characterise.json, and
    their checksums (a deleted or corrupt one is remade and the rule reruns)."""
    return with_checksums(packing_files(wildcards.sp))


def packing_outputs(wildcards):
    """The input of the characterise step (`unpack(packing_outputs)`): final.dump,
    contacts.dump and summary.json of results/packing/{sp}/, with their checksums, and
    (for sweep packings) thermo.csv as a stamp, which nothing reads: a lost or corrupt
    thermo.csv is remade too."""
    folder = packing_dir(wildcards.sp)
    names = {
        "dump": "final.dump",
        "contacts": "contacts.dump",
        "summary": "summary.json",
    }
    files = with_checksums({k: f"{folder}/{v}" for k, v in names.items()})
    if wildcards.sp in SWEEP:
        thermo = f"{folder}/thermo.csv"
        files |= {"thermo_stamp": thermo, "thermo_checksum_stamp": verified(thermo)}
    return files
