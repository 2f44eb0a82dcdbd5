"""Our numbers beside the paper's: the rows of ``paper_comparison.csv`` (pure core).

``compare_with_paper`` makes the table from the result tables in memory (DataFrames and
the JSON records, None where absent); ``agreement_count`` counts the tests that agree.
Rule ``paper_comparison`` (``analysis.steps.report``) reads the tables and writes it.

``paper_comparison.csv`` has one row per quantity of ``QUANTITIES`` with columns

- ``quantity``  what is compared;
- ``paper``     the paper's value (Briscoe, Song, Wang, Makse), ``paper_err`` half its last
  quoted digit (a value quoted as 0.55 is known to +-0.005; 0 for the yes/no checks);
- ``ours``      our value from the tables of this run (NaN when the input has none);
- ``ours_err``  its statistical error, ``ours_sys`` its systematic error (NaN: none
  assessed; the ``note`` and ``SYSTEMATICS`` say which systematic each row carries);
- ``deviation`` ours - paper;
- ``deviation_sigma`` deviation / sqrt(ours_err^2 + ours_sys^2 + paper_err^2), NaN errors
  counting as 0; +-inf when that total is 0 and the values differ, 0 when they are equal;
- ``agrees``    |deviation_sigma| <= 2 (no fixed tolerance; False when ours is NaN), or
  the row's own verdict where it is a test with one (the collapse test);
- ``kind``      ``test``: the row could have disagreed with the paper; ``by_construction``:
  it holds whatever the packings are (Eq. 2 makes s fall wherever X > 0; X = inf at the
  loosest packing when phi_RLP is that packing; the theory rows are limits of Eq. 5 and its
  normalisation). "N of M agree" counts the tests only;
- ``note``      where ours comes from (and, for by_construction rows, why it cannot fail).

Tests beyond the paper's quoted numbers: X(phi_RCP) -> 0 on every frictional line (X at
the line's phi_RCP with X_err and the systematics X_sys, X_form, X_gas); sigma2 -> 0 at the
RCP state (mu = 0 packings; Eq. 1 gives X -> 0 at a finite phi_RCP only if sigma2 vanishes
there); the collapse of sigma2 onto one curve (``analysis.eos.collapse_test``); exact
extensivity in the box (the plateau against ``plateau_reference``); the overlapping
histograms against Eq. (1) (slope R = 1); s(phi_RCP) for every cluster rule that
``s_rcp.json`` lists.

Systematics (``SYSTEMATICS``), each attached to the rows it affects:

- *N*, finite size: where the mu = 0 packings span several N, phi_RCP and Z at mu = 0 are
  taken at the largest N and the change from the smallest N is their systematic; with one N
  it is not assessed (NaN) and the note says so.
- *Gamma -> 0 extrapolation*: phi_RLP comes from ``rlp.csv`` with ``phi_rlp_sys`` (the
  exponent of phi_RLP + a Gamma^beta moved by +-rlp_beta_sys).
- *face cut and growth rule*: the Shannon entropy at RCP carries the systematic ``sys_err``
  of ``s_rcp.json`` (the minimum Voronoi face area that makes two cells neighbours, and the
  order in which clusters are grown; NaN until the Shannon stage reports ``s_sys``).
- *window*: X and s of the equation of state carry X_sys, s_sys, the change when the
  non-extensive packings enter Eq. (1) with var/n at the window's end (n ~ N/10) or with
  the window fit. The s(phi) checks compare the fall of s along a line with the error of
  that difference (s_err and s_sys of both ends, less the error of s(phi_RCP), which is
  common to the whole line and cancels).
- *theory grid*: the theory rows carry half the phi spacing of meso.csv at the value.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from analysis.fluctuations import extensivity_against_reference, plateau_reference

COMPARISON_COLUMNS = [
    "quantity",
    "paper",
    "paper_err",
    "ours",
    "ours_err",
    "ours_sys",
    "deviation",
    "deviation_sigma",
    "agrees",
    "kind",
    "note",
]
KINDS = ("test", "by_construction")
#: |deviation_sigma| at or below this agrees (the rule of every row).
AGREE_SIGMA = 2.0

SYSTEMATICS = {
    "N": "finite size: change between the smallest and the largest N of the campaign",
    "extrapolation": "phi_rlp_sys of rlp.csv: exponent beta of phi_RLP + a Gamma^beta",
    "face_cut_growth": "sys_err of s_rcp.json: Voronoi face cut and cluster growth rule",
    "window": "X_sys, s_sys of equation_of_state.csv: var/n at n ~ N/10 or the window fit; "
    "X_form, s_form: the form of the sigma2 fit",
    "grid": "half the phi spacing of the meso.csv grid at the value",
    "eos_x": "X_sys, X_form, X_gas of equation_of_state.csv in quadrature: the reading of "
    "sigma2 (window fit or n ~ N/10), the form of its fit, and the gas (one ln sigma2 offset "
    "per phi_i)",
    "none": "none: a yes/no verdict or a count",
    "binomial": "the binomial spread of the fraction expected under exact extensivity",
    "oh": "Eq. (1)'s systematic (X_sys, X_form, X_gas) in the effective variance of the fit",
}

#: The columns each input table must have (rule paper_comparison checks them on reading).
TABLE_COLUMNS = {
    "packings": ["mu", "Gamma", "phi_i", "phi", "Z", "N"],
    "eos": ["mu", "Z", "phi", "s"],
    "meso": ["Z", "h_z", "X", "phi", "s_meso"],
    "rlp": ["mu", "phi_rlp", "phi_rlp_err", "phi_rlp_sys", "method"],
    "density": ["N", "plateau"],
}
#: How a row agrees, and which rows count (the provenance of paper_comparison.csv).
AGREEMENT_RULE = (
    "agrees = |deviation_sigma| <= 2, deviation_sigma = (ours - paper) / "
    "sqrt(ours_err^2 + ours_sys^2 + paper_err^2) (the collapse row: its verdict); "
    "kind test: could have disagreed; by_construction: holds whatever the packings, "
    "not counted"
)


def _mean_err(values) -> tuple[float, float]:
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return math.nan, math.nan
    err = v.std(ddof=1) / math.sqrt(v.size) if v.size > 1 else math.nan
    return float(v.mean()), float(err)


def _largest_n(rows: pd.DataFrame, column: str):
    """(mean, err, sys, note) of ``column`` at the largest N; sys = change from the smallest N."""
    if "N" not in rows or rows["N"].nunique() < 2:
        m, e = _mean_err(rows[column])
        n_txt = f"N = {rows['N'].iloc[0]:g}" if "N" in rows and len(rows) else "one N"
        return m, e, math.nan, f"{len(rows)} packings; {n_txt}: finite-N systematic not assessed"
    big, small = rows["N"].max(), rows["N"].min()
    m, e = _mean_err(rows.loc[rows["N"] == big, column])
    m_small, _ = _mean_err(rows.loc[rows["N"] == small, column])
    return m, e, abs(m - m_small), f"at N = {big:g}; sys = change from N = {small:g}"


# ---------------------------------------------------------------------- where ours comes from
def _phi_rcp(t):
    return _largest_n(t["packings"][t["packings"]["mu"] == 0], "phi")


def _z_mu0(t):
    return _largest_n(t["packings"][t["packings"]["mu"] == 0], "Z")


def _z_mu_max(t):
    pk = t["packings"]
    return _largest_n(pk[pk["mu"] == pk["mu"].max()], "Z")


def _phi_rlp(t):
    rlp, pk = t.get("rlp"), t["packings"]
    if rlp is not None and len(rlp):
        row = rlp[rlp["mu"] == rlp["mu"].max()].iloc[0]
        if math.isfinite(row["phi_rlp"]):
            return (float(row["phi_rlp"]), float(row["phi_rlp_err"]),
                    float(row["phi_rlp_sys"]),
                    f"rlp.csv, mu = {row['mu']:g}: {row['method']}")  # fmt: skip
    top = pk[pk["mu"] == pk["mu"].max()]
    loosest = min((g for _, g in top.groupby(["Gamma", "phi_i"])), key=lambda g: g["phi"].mean())
    m, e = _mean_err(loosest["phi"])
    return (
        m,
        e,
        math.nan,
        (
            f"no rlp fit: loosest protocol mu={top['mu'].iloc[0]:g}, "
            f"Gamma={loosest['Gamma'].iloc[0]:g}, phi_i={loosest['phi_i'].iloc[0]:g} "
            f"({len(loosest)} packings), not extrapolated to Gamma -> 0"
        ),
    )


def _s_rcp(t):
    r = t["s_rcp"]
    return float(r["value"]), float(r["stat_err"]), float(r["sys_err"]), r["source"]


def _trend(g, line) -> float:
    """+1 where s falls from the loosest to the densest phi of ``g`` beyond the error of that
    difference (s_err, s_sys, s_form), -1 where it rises beyond it, 0 else. The error of
    s(phi_RCP), common to every phi of the line (``line``: all its rows; it is their
    smallest error of each kind, reached at phi_RCP), cancels in the difference and is taken
    out of both ends."""
    g = g.sort_values("phi")
    diff = float(g["s"].iloc[0] - g["s"].iloc[-1])
    var = 0.0
    for col in ("s_err", "s_sys", "s_form"):
        if col not in g:
            continue
        common = float(np.nanmin(line[col])) if np.isfinite(line[col]).any() else 0.0
        for v in (g[col].iloc[0], g[col].iloc[-1]):
            if np.isfinite(v):
                var += max(v * v - common * common, 0.0)
    return float(np.sign(diff)) if abs(diff) > math.sqrt(var) else 0.0


def _measured_lines(t):
    """(measured rows, all rows) of every line of the EOS table with two or more measured phi."""
    out = []
    for _, line in t["eos"].groupby("mu"):
        meas = line[~line["extrapolated"].astype(bool)] if "extrapolated" in line else line
        meas = meas[np.isfinite(meas["s"])]
        if len(meas) >= 2:
            out.append((meas, line))
    return out


def _s_decreasing(t):
    lines = _measured_lines(t)
    if not lines:
        return math.nan, math.nan, math.nan, "no line of equation_of_state.csv spans two phi"
    trends = [_trend(g, line) for g, line in lines]
    ok = [tr >= 0 for tr in trends]
    return (
        float(np.mean(ok)),
        0.0,
        0.0,
        (
            f"{sum(ok)} of {len(ok)} lines measured at two or more phi do not rise beyond the "
            f"error of s(loosest) - s(densest) ({sum(tr > 0 for tr in trends)} fall beyond it)"
        ),
    )


def _s_rlp_above_rcp(t):
    eos = t["eos"]
    line = eos[(eos["Z"] == eos["Z"].min()) & np.isfinite(eos["s"])]
    if len(line) < 2:
        return math.nan, math.nan, math.nan, "lowest-Z line has fewer than two rows"
    return (
        float(_trend(line, line) > 0),
        0.0,
        0.0,
        (
            "s at the lowest-Z line's phi_RLP above s at its densest phi beyond the error of the "
            "difference (1 = yes)"
        ),
    )


def _grid_half_step(phi_sorted, value):
    k = int(np.clip(np.searchsorted(phi_sorted, value), 1, len(phi_sorted) - 1))
    return 0.5 * abs(phi_sorted[k] - phi_sorted[k - 1])


def _meso_phi_x0(t):
    meso = t["meso"]
    first = meso.sort_values("X").groupby("Z").head(1)
    lo, hi = float(first["phi"].min()), float(first["phi"].max())
    return lo, hi - lo, 0.0, f"smallest X = {first['X'].min():.3g}; err = spread over Z"


def _meso_zero_entropy(t):
    crossings, grid = [], []
    for _, g in t["meso"].groupby("Z"):
        g = g.sort_values("phi")
        phi, s = g["phi"].to_numpy(float), g["s_meso"].to_numpy(float)
        k = np.nonzero(np.diff(np.sign(s)) != 0)[0]
        if k.size and np.ptp(phi) > 1e-9:
            k = k[-1]
            crossings.append(phi[k] - s[k] * (phi[k + 1] - phi[k]) / (s[k + 1] - s[k]))
            grid.append(_grid_half_step(phi, crossings[-1]))
    m, e = _mean_err(crossings)
    return (
        m,
        e,
        float(max(grid)) if grid else math.nan,
        (
            f"{len(crossings)} Z curves cross zero on the X grid "
            f"(h_z = {t['meso']['h_z'].iloc[0]:g}); linear interpolation between nodes"
        ),
    )


def _meso_s_decreasing(t):
    dec = []
    for _, g in t["meso"].groupby("Z"):
        g = g.sort_values("X")
        phi, s = g["phi"].to_numpy(float), g["s_meso"].to_numpy(float)
        order = np.argsort(phi)
        dec.append(
            bool(
                np.ptp(phi) < 1e-9 or np.all(np.diff(s[order]) <= 1e-9 * max(1.0, np.abs(s).max()))
            )
        )
    return float(np.mean(dec)), 0.0, 0.0, f"{len(dec)} Z curves of meso.csv"


def _loosest_x_inf(t):
    lines = _measured_lines(t)
    inf = [bool(np.isinf(line.sort_values("phi")["X"].iloc[0])) for _, line in lines]
    src = set(t["eos"]["phi_rlp_source"].dropna().astype(str)) if "phi_rlp_source" in t["eos"] \
        else set()  # fmt: skip
    note = (
        f"{sum(inf)} of {len(inf)} lines; phi_RLP from {sorted(src)}: with 'lowest', "
        "X = inf at the loosest packing is the integration's lower limit, not a measurement"
    )
    return float(np.mean(inf)) if inf else math.nan, 0.0, 0.0, note


def _x_at_rcp(t):
    """One row per integrated line: X at the line's phi_RCP node (the paper: X -> 0)."""
    rows = []
    eos = t["eos"]
    if "phi_rcp" not in eos or "X" not in eos:
        return rows
    for mu, line in eos.groupby("mu"):
        src = str(line["phi_rcp_source"].iloc[0]) if "phi_rcp_source" in line else ""
        if src in ("rcp_state", "degenerate") or len(line) < 2:
            continue
        k = int(np.argmin(np.abs(line["phi"].to_numpy(float) - float(line["phi_rcp"].iloc[0]))))
        r = line.iloc[k]
        sys = math.sqrt(sum(float(r[c]) ** 2 for c in ("X_sys", "X_form", "X_gas")
                            if c in r and math.isfinite(float(r[c]))))  # fmt: skip
        rows.append((f"mu = {mu:g}", float(r["X"]), float(r.get("X_err", math.nan)), sys,
                     f"X at phi_RCP = {r['phi']:.4f} ({src}), V_g/lambda"))  # fmt: skip
    return rows


def _sigma2_at_rcp(t):
    rcp = (t["eos_provenance"] or {}).get("rcp_state")
    if not rcp:
        return math.nan, math.nan, math.nan, "no mu = 0 packing: no RCP state"
    return (float(rcp["sigma2"]), float(rcp["sigma2_err"]), math.nan,
            f"{rcp['n']} mu = 0 packings at phi = {rcp['phi']:.4f}; X -> 0 at a finite phi_RCP "
            "needs sigma2 -> 0 there (Eq. 1); d(1/X)/dphi = "
            f"{rcp['inv_X_slope']:.4g} +- {rcp['inv_X_slope_err']:.2g} per V_g there; "
            "V_g^2 per particle")  # fmt: skip


def _collapse(t):
    c = (t["eos_provenance"] or {}).get("sigma2_collapse")
    if not c:
        return math.nan, math.nan, math.nan, "no collapse test recorded"
    value = {True: 1.0, False: 0.0, None: 0.5}[c["collapses"]]
    return (value, 0.0, 0.0,
            f"1 = collapse, 0 = no collapse, 0.5 = undecided ({c['verdict']}): chi2/dof "
            f"{c['chi2_dof_collapse']:.3g} one curve, {c['chi2_dof_per_line']:.3g} per line; "
            f"p = {c['p_value']:.2g}, {c['p_value_scaled']:.2g} with errors scaled "
            f"(alpha = {c['alpha']:g})", c["collapses"] is True)  # fmt: skip


def _extensivity(t):
    d = t["density"]
    if "plateau" not in d or "plateau_err" not in d:
        return math.nan, math.nan, math.nan, "fluctuation_density.csv has no plateau_err"
    res = extensivity_against_reference(d["plateau"], d["plateau_err"], d["N"], AGREE_SIGMA,
                                        t["plateau_max"])  # fmt: skip
    raw = int(np.sum(d["plateau"].to_numpy(float) <= t["plateau_max"]))
    refs = sorted({round(plateau_reference(int(n)), 4) for n in d["N"].unique()})
    return (res["fraction_within"], res["expected_within_err"], math.nan,
            f"{res['n_within']} of {res['n']} plateaus within {AGREE_SIGMA:g} sigma of exact "
            f"extensivity in their box (reference (1 - a/N)/(1 - c/N) = {refs}); paper = the "
            f"fraction expected for exactly extensive packings; plateau/reference <= "
            f"{t['plateau_max']:g}: {res['n_below']} of {res['n']} (plateau itself: {raw})",
            )  # fmt: skip


def _overlapping_histograms(t):
    agreement = t["histograms"]
    a = agreement.get("frictional") or agreement.get("all")
    if not a or not math.isfinite(a.get("R", math.nan)):
        return math.nan, math.nan, math.nan, "no pair with both estimates"
    zero = (agreement.get("lines") or {}).get("0.0")
    rcp = f"; mu = 0 (RCP state): R = {zero['R']:.3g} +- {zero['R_err']:.2g}" if zero else ""
    gauss = agreement.get("gauss_frictional") or {}
    if math.isfinite(gauss.get("R", math.nan)):
        rcp += (f"; against two Gaussians' n (1/phi2 - 1/phi1)/var(W_n): "
                f"R = {gauss['R']:.3g} +- {gauss['R_err']:.2g}")  # fmt: skip
    others = [
        f"n = {n}: {f['R']:.3g} +- {f['R_err']:.2g}"
        for n, s in (agreement.get("by_n") or {}).items()
        if (f := s.get("frictional")) and math.isfinite(f.get("R", math.nan))
    ]
    return (
        float(a["R"]),
        float(a["R_err"]),
        math.nan,
        f"slope R of Delta(1/X)_hist = R Delta(1/X)_Eq1 over {a['n']} pairs of neighbouring "
        f"frictional packings, clusters of n = {agreement.get('n')} grains (chi2/dof "
        f"{a['chi2'] / max(a['dof'], 1):.3g}; {a['n_within']} of {a['n_pairs']} pairs within "
        f"{agreement['z_max']:g} sigma){rcp}"
        + (f"; R by n: {', '.join(others)}" if others else ""),
    )


def _s_rcp_rules(t):
    """One row per cluster rule of s_rcp.json, read generically: any list of records (or
    mapping of name -> record) whose records hold ``value`` (and ``stat_err``,
    ``sys_err``) and a name (the mapping's key, else ``rule``, ``cluster_rule`` or
    ``reading``). The primary reading (``primary`` true) is the row s(phi_RCP) already: it
    is not counted twice."""
    rows = []
    for key, item in t["s_rcp"].items():
        if isinstance(item, dict) and all(isinstance(v, dict) for v in item.values()):
            records = [{"name": k, **v} for k, v in item.items()]
        elif isinstance(item, list) and item and all(isinstance(v, dict) for v in item):
            records = item
        else:
            continue
        for r in records:
            if "value" not in r or r.get("primary") is True:
                continue
            name = next((r[k] for k in ("name", "rule", "cluster_rule", "reading") if k in r),
                        None)  # fmt: skip
            if name is None:
                continue
            rows.append((f"{name}", float(r["value"]), float(r.get("stat_err", math.nan)),
                         float(r.get("sys_err", math.nan)),
                         f"s_rcp.json {key}: {r.get('source', name)}"))  # fmt: skip
    return rows


#: (quantity, paper value, half its last quoted digit, tables needed, where ours comes from,
#: systematic, kind). Each quantity is named here once. A source returns (ours, err, sys,
#: note) or (ours, err, sys, note, agrees), or a list of (name, ours, err, sys, note), one
#: row each ("quantity, name").
T, BC = KINDS
QUANTITIES = [
    ("phi_RCP (mean phi, mu = 0)", 0.64, 0.005, ("packings",), _phi_rcp, "N", T),
    ("phi_RLP (Gamma -> 0, largest mu)", 0.55, 0.005, ("packings",), _phi_rlp, "extrapolation",
     T),
    ("Z at mu = 0 (isostatic 2d)", 6.0, 0.05, ("packings",), _z_mu0, "N", T),
    ("Z at largest mu (isostatic d+1)", 4.0, 0.05, ("packings",), _z_mu_max, "N", T),
    ("s(phi_RCP) / lambda (Shannon, mu = 0)", 1.1, 0.05, ("s_rcp",), _s_rcp, "face_cut_growth",
     T),
    ("s(phi_RCP) / lambda (Shannon, mu = 0), cluster rule", 1.1, 0.05, ("s_rcp",),
     _s_rcp_rules, "face_cut_growth", T),
    ("X(phi_RCP) -> 0 (V_g / lambda)", 0.0, 0.0, ("eos",), _x_at_rcp, "eos_x", T),
    ("sigma2 at the RCP state -> 0 (mu = 0 packings)", 0.0, 0.0, ("eos_provenance",),
     _sigma2_at_rcp, "none", T),
    ("sigma2 collapses onto one curve (Fig. 1b)", 1.0, 0.0, ("eos_provenance",), _collapse,
     "none", T),
    ("extensive at n ~ N/10: fraction within 2 sigma of the box's reference", 0.9545, 0.0,
     ("density",), _extensivity, "binomial", T),
    ("overlapping histograms / Eq. (1): slope R of 1/X differences", 1.0, 0.0,
     ("histograms",), _overlapping_histograms, "oh", T),
    ("X = inf at each line's loosest packing (fraction)", 1.0, 0.0, ("eos",), _loosest_x_inf,
     "none", BC),
    ("fraction of Z lines with s(phi) decreasing", 1.0, 0.0, ("eos",), _s_decreasing, "window",
     BC),
    ("s(RLP) > s(RCP) (1 = yes)", 1.0, 0.0, ("eos",), _s_rlp_above_rcp, "window", BC),
    ("theory phi(X -> 0), every Z", 0.634, 0.0005, ("meso",), _meso_phi_x0, "grid", BC),
    ("theory phi where s_meso = 0", 0.634, 0.0005, ("meso",), _meso_zero_entropy, "grid", BC),
    ("theory: fraction of Z with s_meso(phi) decreasing", 1.0, 0.0, ("meso",),
     _meso_s_decreasing, "grid", BC),
]  # fmt: skip

#: Why a by_construction row cannot fail, by its source.
WHY_BY_CONSTRUCTION = {
    _loosest_x_inf: "Eq. 1 starts at phi_RLP with 1/X = 0",
    _s_decreasing: "Eq. 2: ds/dphi = -1/(X phi^2) < 0 wherever X > 0",
    _s_rlp_above_rcp: "Eq. 2 with X > 0 makes s fall from phi_RLP to phi_RCP",
    _meso_phi_x0: "the X -> 0 limit of Eq. 5 is 6/(6 + 2 sqrt 3) analytically",
    _meso_zero_entropy: "the normalisation of g(z) is derived from this condition",
    _meso_s_decreasing: "Eq. 5 has ds/dphi = -1/(X phi^2) < 0 for every X > 0",
}


def deviation_sigma(deviation: float, *errors: float) -> float:
    """deviation / sqrt(sum of squared errors), NaN errors as 0; +-inf (0) for a zero total."""
    if not math.isfinite(deviation):
        return math.nan
    total = math.sqrt(sum(e * e for e in errors if math.isfinite(e)))
    if total > 0:
        return deviation / total
    return 0.0 if deviation == 0 else math.copysign(math.inf, deviation)


def compare_with_paper(
    packings: pd.DataFrame | None = None,
    eos: pd.DataFrame | None = None,
    s_rcp: dict | None = None,
    meso: pd.DataFrame | None = None,
    rlp: pd.DataFrame | None = None,
    *,
    eos_provenance: dict | None = None,
    density: pd.DataFrame | None = None,
    histograms: dict | None = None,
    plateau_max: float = 1.15,
) -> pd.DataFrame:
    """The comparison table (COMPARISON_COLUMNS) from the tables in memory (None: absent).
    One row per quantity of ``QUANTITIES`` (per line, or per cluster rule, where the source
    gives several); a quantity whose input is None or empty has NaN values and a note.

    packings, eos, meso, rlp : packings.csv, equation_of_state.csv, meso.csv, rlp.csv, each
    with at least its ``TABLE_COLUMNS``; s_rcp : the ``s_rcp.json`` record;
    eos_provenance : the JSON beside equation_of_state.csv (rcp_state, sigma2_collapse);
    density : fluctuation_density.csv; histograms : the ``agreement`` of
    overlapping_histograms.csv's provenance; plateau_max : the homogeneity target of the
    plateau (the equation_of_state key), for the second extensivity count.
    """
    tables = dict(packings=packings, eos=eos, s_rcp=s_rcp, meso=meso, rlp=rlp,
                  eos_provenance=eos_provenance, density=density, histograms=histograms,
                  plateau_max=plateau_max)  # fmt: skip
    rows = []
    for quantity, paper, paper_err, needs, source, systematic, kind in QUANTITIES:
        absent = [n for n in needs if tables[n] is None or len(tables[n]) == 0]
        if absent:
            out = (math.nan, math.nan, math.nan, f"{absent[0]} not available")
        else:
            out = source(tables)
        named = out if isinstance(out, list) else [(None, *out)]
        for name, ours, err, sys, note, *verdict in named:
            dev = ours - paper
            dsig = deviation_sigma(dev, err, sys, paper_err)
            agrees = bool(math.isfinite(dsig) and abs(dsig) <= AGREE_SIGMA)
            if verdict and math.isfinite(ours):
                agrees = bool(verdict[0])
            why = WHY_BY_CONSTRUCTION.get(source)
            rows.append(
                dict(
                    quantity=quantity if name is None else f"{quantity}, {name}",
                    paper=paper,
                    paper_err=paper_err,
                    ours=ours,
                    ours_err=err,
                    ours_sys=sys,
                    deviation=dev,
                    deviation_sigma=dsig,
                    agrees=agrees,
                    kind=kind,
                    note=f"{note}; systematic: {SYSTEMATICS[systematic]}"
                    + (f"; cannot fail: {why}" if kind == KINDS[1] and why else ""),
                )
            )
    return pd.DataFrame(rows, columns=COMPARISON_COLUMNS)


def agreement_count(df: pd.DataFrame) -> tuple[int, int]:
    """(tests that agree, tests with a value): by_construction rows and NaN values left out."""
    tests = df[(df["kind"] == KINDS[0]) & np.isfinite(df["ours"].to_numpy(float))]
    return int(tests["agrees"].astype(bool).sum()), len(tests)
