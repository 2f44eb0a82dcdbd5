# Shared helpers of the rules: the validated config, the state points, folders.

from pathlib import Path

from analysis.campaign import (
    packing_params,
    state_points,
    state_points_stamp,
    validate_config,
)
from analysis.steps.import_packing import external_state_points

validate_config(config)

#: Output root (config key results_dir).
RESULTS = config["results_dir"]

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


def packing_inputs(wildcards):
    """`input: unpack(packing_inputs)` of every per-packing analysis rule: dump, contacts
    of results/packing/{sp}/, summary = results/characterise/{sp}/characterise.json."""
    return packing_files(wildcards.sp)
