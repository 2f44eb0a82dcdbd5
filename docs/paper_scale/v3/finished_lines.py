"""The campaign's tables over the mu lines it has finished, while the rest is still running.

    python3 docs/paper_scale/v3/finished_lines.py CAMPAIGN_FILE RESULTS_DIR OUT_DIR

Reads the sweep of CAMPAIGN_FILE (merged over config.yaml, validated as the workflow does)
and finds every state point that has its per-packing outputs in RESULTS_DIR (characterise,
fluctuations, homogeneity and shannon). It copies those state points' directories, with
their dates, into OUT_DIR, and writes OUT_DIR/finished_lines.yaml: CAMPAIGN_FILE with
sweep.mu restricted to the mu lines whose whole product (Gamma x phi_i x seeds) is
finished, and sweep.extra replaced by one entry for each other finished state point (the
further seeds, and the finished part of an unfinished line). Then

    python3 -m snakemake --cores 2 --configfile OUT_DIR/finished_lines.yaml \
        --config results_dir=OUT_DIR

makes only the aggregate rules (a dry run shows no packing), and their tables carry the
restricted sweep in their provenance. A study script beside the workflow: nothing of the
workflow reads it, and RESULTS_DIR is only read.
"""

import copy
import shutil
import sys
from pathlib import Path

import yaml
from snakemake.utils import update_config

from analysis.campaign import load_config_file, state_points, validate_config

# per-packing outputs of the workflow's rules, relative to results_dir/<step>/<sp>/
STEPS = {
    "characterise": "characterise.json",
    "fluctuations": "density.json",
    "homogeneity": "homogeneity.json",
    "shannon": "entropy.csv",
}
# what a state point has in results_dir: its outputs, benchmark files and logs
COPY = [f"{top}{step}" for top in ("", "benchmarks/", "logs/") for step in ("packing", *STEPS)]


def load_campaign(campaign_file: str) -> tuple[dict, dict]:
    """(the campaign file as written, the config the workflow runs: it over config.yaml,
    merged as Snakemake merges a --configfile, with snakemake.utils.update_config)."""
    campaign = load_config_file(campaign_file)
    config = load_config_file("config.yaml")
    update_config(config, copy.deepcopy(campaign))
    return campaign, validate_config(config)


def main(campaign_file: str, results_dir: str, out_dir: str) -> None:
    campaign, config = load_campaign(campaign_file)
    root, out = Path(results_dir), Path(out_dir)
    sps = state_points(config)

    def done(sp: str) -> bool:
        return all((root / step / sp / name).is_file() for step, name in STEPS.items())

    finished = {sp for sp in sps if done(sp)}
    product = state_points({**config, "sweep": {**config["sweep"], "extra": []}})
    complete = [
        mu
        for mu in config["sweep"]["mu"]
        if all(sp in finished for sp, v in product.items() if v["mu"] == mu)
    ]
    if not complete:
        sys.exit(f"{results_dir}: no mu line of {campaign_file} is finished")
    in_product = {sp for sp, v in product.items() if v["mu"] in complete}
    for sp in sorted(finished):
        for step in COPY:
            for path in [root / step / sp, *sorted(root.glob(f"{step}/{sp}.*"))]:
                if path.exists():
                    dst = out / path.relative_to(root)
                    dst.parent.mkdir(parents=True, exist_ok=True)
                    if path.is_dir():
                        shutil.copytree(path, dst, copy_function=shutil.copy2, dirs_exist_ok=True)
                    else:
                        shutil.copy2(path, dst)
    extra = [
        {"mu": [v["mu"]], "Gamma": [v["Gamma"]], "phi_i": [v["phi_i"]], "seeds": [v["seed"]]}
        for sp, v in sps.items()
        if sp in finished and sp not in in_product
    ]
    restricted = dict(campaign)
    restricted["sweep"] = {**campaign["sweep"], "mu": complete, "extra": extra}
    partial = sorted({sps[sp]["mu"] for sp in finished} - set(complete))
    text = (
        f"# {campaign_file} restricted to its finished mu lines in {results_dir}\n"
        f"# (docs/paper_scale/v3/finished_lines.py)\n" + yaml.safe_dump(restricted, sort_keys=False)
    )
    (out / "finished_lines.yaml").write_text(text)
    print(
        f"{len(finished)} of {len(sps)} state points finished; whole lines mu = {complete}, "
        f"part of mu = {partial}; wrote {out / 'finished_lines.yaml'}"
    )


if __name__ == "__main__":
    main(*sys.argv[1:4])
