# Shared helpers of the rules: the validated config, the state points, folders.

from pathlib import Path

from analysis.campaign import packing_params, state_points, validate_config

validate_config(config)

#: Output root (config key results_dir).
RESULTS = config["results_dir"]

#: Sweep state points, {id: {mu, Gamma, phi_i, N, seed}}.
SWEEP = state_points(config)


def external_ids():
    """Ids of packings made elsewhere (config key external_packings), if any."""
    try:
        from analysis.steps.import_packing import external_state_points
    except ImportError:
        return []
    return external_state_points(config)


#: Every packing the analysis stages run on: the sweep, then imported packings.
STATE_POINTS = list(SWEEP) + external_ids()


def packing_dir(sp):
    return f"{RESULTS}/packing/{sp}"


def packing_files(sp):
    """The files of one packing folder that analysis rules take as input."""
    return {
        "dump": f"{packing_dir(sp)}/final.dump",
        "contacts": f"{packing_dir(sp)}/contacts.dump",
        "summary": f"{packing_dir(sp)}/summary.json",
    }
