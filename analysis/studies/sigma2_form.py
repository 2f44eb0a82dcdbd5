"""How much do the collapse verdict, X and s depend on the form of the sigma2 fit?

Rule study_sigma2_form (docs/paper_scale/sigma2_form.md). Reads a finished campaign's tables
folder (fluctuation_density.csv, s_rcp.json, equation_of_state.csv and its provenance). Eqs.
1 and 2 integrate a smooth model of the fluctuation density, ln sigma2 = polynomial(phi):
the config keys ``equation_of_state.sigma2_model`` (one curve for every Z line,
``collapse``, or one per line, ``per_line``) and ``equation_of_state.degree``. Both are
choices, not measurements. This study reruns the workflow's equation of state
(``analysis.equation_of_state``, with its ``fluctuation_density_used``) on the campaign's own
table with every model and degree 1-3
(all other keys as the campaign's provenance has them) and reports:

1. the collapse test of Fig. 1b (``analysis.eos.collapse_test``) at each degree;
2. whether the data ask for a higher degree: the nested chi2 step from degree d to d + 1
   (Delta dof = the coefficients added), for the one-curve fit and for the per-line fits;
3. X and s at three phi of each line (25, 50 and 75 % of its measured range, the range
   the campaign's table covers) for every model and degree, and their spread against the
   campaign's choice in units of its total error (statistical and systematic).

Nothing here changes the campaign's tables.
"""

from pathlib import Path

import numpy as np
import pandas as pd
from scipy import stats

from analysis.eos import fit_sigma2_model
from analysis.equation_of_state import fluctuation_density_used
from analysis.io import read_json
from analysis.studies import (
    equation_of_state_frame,
    measured_line,
    mu_label,
    read_table,
    write_markdown,
)

MODELS = ("collapse", "per_line")
DEGREES = (1, 2, 3)
FRACTIONS = (0.25, 0.5, 0.75)


def collapse_rows(runs: dict) -> list[str]:
    out = [
        "## 1. The collapse test of Fig. 1b at each degree",
        "",
        "| degree | chi2/dof one curve | chi2/dof per line | Delta chi2 | Delta dof | p "
        "| p (errors scaled) | verdict |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for degree in DEGREES:
        if ("collapse", degree) not in runs:
            out.append(f"| {degree} | fails (above) | | | | | | |")
            continue
        c = runs[("collapse", degree)][1]["sigma2_collapse"]
        out.append(
            f"| {degree} | {c['chi2_dof_collapse']:.2f} | {c['chi2_dof_per_line']:.2f} "
            f"| {c['delta_chi2']:.1f} | {c['delta_dof']} | {c['p_value']:.2g} "
            f"| {c['p_value_scaled']:.2g} | {c['verdict']} |"
        )
    return out + [""]


def degree_rows(fd: pd.DataFrame, plateau_max: float) -> list[str]:
    """The nested chi2 step d -> d + 1 for the one-curve and the per-line fits."""
    df = fd[np.isfinite(fd["phi"].to_numpy(float))].reset_index(drop=True)
    used, used_err, *_ = fluctuation_density_used(df, plateau_max)
    ok = np.isfinite(used) & np.isfinite(used_err) & (used > 0) & (used_err > 0)
    phi, s2, s2e = df["phi"].to_numpy(float)[ok], used[ok], used_err[ok]
    line = np.unique(df["mu"].to_numpy(float)[ok], return_inverse=True)[1]
    out = [
        "## 2. Does the data ask for a higher degree? (nested chi2, degree d -> d + 1)",
        "",
        "| model | d -> d + 1 | chi2 at d | chi2 at d + 1 | Delta dof | p |",
        "|---|---|---|---|---|---|",
    ]
    for model in MODELS:
        chi2 = {}
        for degree in (*DEGREES, DEGREES[-1] + 1):
            fits = fit_sigma2_model(phi, s2, s2e, line, model, degree)
            fits = fits[:1] if model == "collapse" else fits
            chi2[degree] = (sum(f.chi2 for f in fits), sum(f.dof for f in fits))
        for d in DEGREES:
            (c0, dof0), (c1, dof1) = chi2[d], chi2[d + 1]
            ddof = dof0 - dof1
            p = stats.chi2.sf(max(c0 - c1, 0.0), ddof) if ddof > 0 else float("nan")
            out.append(
                f"| {model} | {d} -> {d + 1} | {c0:.1f} ({dof0} dof) | {c1:.1f} ({dof1} dof) "
                f"| {ddof} | {p:.2g} |"
            )
    return out + [
        "",
        "p: the probability of a chi2 drop this large if the higher coefficient is zero and "
        "the jackknife errors are right (a per-line degree is capped at the line's distinct "
        "phi - 1, so a short line adds no coefficient).",
        "",
    ]


def eos_rows(runs: dict, base: tuple) -> list[str]:
    ref = runs[base][0]
    keys = [k for k in ((m, d) for m in MODELS for d in DEGREES) if k in runs]
    head = " | ".join(f"{m} {d}" for m, d in keys)
    out = [
        "## 3. X and s at three phi of each frictional line, by model and degree",
        "",
        f"The campaign's choice is `{base[0]}`, degree {base[1]}. Its errors: statistical "
        "and systematic added in quadrature. The last column is the largest |difference| "
        "from the campaign's value over the other choices, in units of that error.",
        "",
        f"| mu | phi | quantity | {head} | max |d| / err |",
        "|---|---|---|" + "---|" * len(keys) + "---|",
    ]
    worst = {"X": [], "s": []}
    for mu in sorted(ref.mu.unique()):
        if mu == 0:
            continue  # the mu = 0 line: only its own packings' short range (see physics.md)
        r = measured_line(ref, mu)
        others = [measured_line(runs[key][0], mu) for key in keys]
        if min(len(t) for t in [r, *others]) < 2:  # no measured range to read X and s on
            out.append(f"| {mu_label(mu)} | | fewer than two measured phi |" + " |" * len(keys))
            continue
        lo, hi = r.phi.min(), r.phi.max()
        for phi in lo + (hi - lo) * np.array(FRACTIONS):
            for q in ("X", "s"):
                vals = [float(np.interp(phi, t.phi, t[q])) for t in others]
                err = float(np.hypot(np.interp(phi, r.phi, r[f"{q}_err"]),
                                     np.interp(phi, r.phi, r[f"{q}_sys"])))  # fmt: skip
                centre = float(np.interp(phi, r.phi, r[q]))
                dev = max(abs(v - centre) for v in vals) / err
                worst[q].append(dev)
                cells = " | ".join(f"{v:.3g}" for v in vals)
                out.append(f"| {mu_label(mu)} | {phi:.4f} | {q} | {cells} | {dev:.1f} |")
    if not worst["X"]:
        return out + ["", "No frictional line has two measured phi.", ""]
    out += [
        "",
        f"Largest |difference| / err over the frictional lines: X {max(worst['X']):.1f} "
        f"(median {np.median(worst['X']):.1f}), s {max(worst['s']):.1f} "
        f"(median {np.median(worst['s']):.1f}).",
        "",
    ]
    return out


def render(tables, name: str | None = None) -> str:
    """The sigma2-form page of a campaign's ``tables`` folder."""
    tables = Path(tables)
    name = name or tables.parent.name
    fd = read_table(tables, "fluctuation_density.csv")
    record = read_json(tables / "s_rcp.json")
    cfg = read_json(tables / "equation_of_state.csv.provenance.json")["config"]
    base = (cfg["sigma2_model"], int(cfg["degree"]))
    runs, failed = {}, {}
    for m in MODELS:
        for d in DEGREES:
            try:
                runs[(m, d)] = equation_of_state_frame(
                    fd, record, None, **{**cfg, "sigma2_model": m, "degree": d}
                )
            except ValueError as err:  # reported, not hidden: the workflow would stop too
                failed[(m, d)] = str(err)
    lines = [
        f"# The form of the sigma2 fit: {name}",
        "",
        "Made by rule `study_sigma2_form` (`analysis/studies/sigma2_form.py`, see its "
        f"docstring). The campaign's equation_of_state config: `{cfg}`.",
        "",
    ]
    if failed:
        lines += ["The workflow's equation_of_state step fails for:", ""]
        lines += [f"- `{m}`, degree {d}: {msg}" for (m, d), msg in failed.items()]
        lines += [""]
    lines += collapse_rows(runs)
    lines += degree_rows(fd, float(cfg["plateau_max"]))
    lines += eos_rows(runs, base)
    return "\n".join(lines)


def study_sigma2_form(tables, output, name=None):
    """Write the sigma2-form page of a campaign's ``tables`` folder to ``output``."""
    write_markdown(render(tables, name), output)
