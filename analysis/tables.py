"""The output tables of ``results/tables/``, declared once: columns, units, descriptions.

Plain data (no pandas). Each ``Table`` names its file, the rule that writes it, what one row
is, and its columns in the order they are written, each with its unit ("" for a label, a
count or a pure number) and a description. The declarations are used by

- the steps, which check what they write (``Table.check``: a missing or extra column is an
  error naming the table and the column; ``analysis.io.write_table``);
- the provenance beside every table (``units``, from ``Table.units``);
- the report captions (``workflow/report/<table>.rst``, ``caption``);
- the column reference ``docs/columns.md`` (``column_reference``, rule ``column_reference``).

Units: volumes in grain volumes V_g, lengths in grain diameters d, compactivity X in
V_g/lambda, entropies in lambda (nats, lambda = 1) per grain, stresses in Pa where stated.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass

STATE_POINT_COLUMNS = ["mu", "Gamma", "phi_i", "N", "seed"]


@dataclass(frozen=True)
class Column:
    name: str
    unit: str
    #: Plain text (rendered in rst and markdown: no ``|``, ``*``, backquote or ``<tag``).
    description: str
    #: A column older per-packing records may lack (the table is still written without it).
    optional: bool = False

    def __post_init__(self):
        text = self.description + self.unit
        if re.search(r"[|*`]|<[A-Za-z]", text):
            raise ValueError(f"column {self.name}: markup in its text: {text!r}")


@dataclass(frozen=True)
class Table:
    name: str
    rule: str
    row: str
    description: str
    columns: tuple[Column, ...]
    #: Whether the table has a caption in the HTML report (workflow/report/<name>.rst).
    report: bool = True

    def caption(self) -> str:
        """The report caption workflow/report/<name>.rst: its prose (``CAPTIONS``) and the
        column list of the declaration."""
        return f"{CAPTIONS[self.name]}\n\n{self.caption_columns()}"

    @property
    def file(self) -> str:
        return f"{self.name}.csv"

    def names(self) -> list[str]:
        return [c.name for c in self.columns]

    def units(self) -> dict[str, str]:
        """{column: unit} of the columns that have one."""
        return {c.name: c.unit for c in self.columns if c.unit}

    def check(self, columns: Iterable[str]) -> None:
        """Raise ValueError naming this table and the column(s) missing from or extra to
        ``columns`` (what a step is about to write) against the declaration."""
        columns = list(columns)
        required = [c.name for c in self.columns if not c.optional]
        missing = [c for c in required if c not in columns]
        extra = [c for c in columns if c not in self.names()]
        if missing or extra:
            raise ValueError(
                f"{self.file}: "
                + "; ".join(
                    part
                    for part in (
                        f"missing column(s) {missing}" if missing else "",
                        f"undeclared column(s) {extra}" if extra else "",
                    )
                    if part
                )
                + " (the declaration is analysis/tables.py)"
            )

    def caption_columns(self) -> str:
        """The generated part of the report caption: one row, every column with its unit."""
        lines = [f"One row per {self.row}. Columns of ``{self.file}``:", ""]
        for c in self.columns:
            unit = f" [{c.unit}]" if c.unit else ""
            lines.append(f"- ``{c.name}``{unit}: {c.description}")
        return "\n".join(lines) + "\n"


#: The prose of each table's report caption (rst; Jinja on ``snakemake.config`` allowed,
#: as Snakemake renders captions); the column list is added from the declaration.
CAPTIONS = {
    "packings": """\
One row per jammed packing: the state point, volume fraction phi, mechanical coordination
Z (force-carrying contacts, rattlers removed iteratively), geometric coordination z (surface
gap at most gap_tol d), reduced pressure p/G, the rattler fraction, the homogeneity of the
packing and its gas (rule homogeneity) and the jamming point phi_J, Z_J as p -> 0 (rule
jamming_point).""",
    "fluctuations": """\
Volume fluctuations of clusters of n contacting grains: per packing and cluster size n, the
mean <W_n> and variance var(W_n) of the cluster Voronoi volume (V_g, V_g^2) with errors.""",
    "fluctuation_density": """\
Fluctuation density per packing: sigma2 (V_g^2 per grain) from the fit
var(W_n) = sigma2 n (1 - n/N) + b n^(2/3) over [n_min, n_max] on contact-network clusters, with
the surface coefficient b, chi2/dof, the window-shift test and fit_status ("extensive" when the
fit passed); the cross-checks sigma2_euclid (n nearest centres) and sigma2_sk = S(k_min)/phi^2;
var(W_n)/n at n_max (sigma2_nmax) and the plateau ratio. Errors: jackknife over spatial blocks,
scaled by independent-volume surrogates (docs/fluctuation_calibration.md).""",
    "kgamma": """\
k-Gamma fits of the single-cell Voronoi volumes (Aste et al., Europhys. Lett. 2007), one row per
packing: shape k and V_min (d^3) fitted together by maximum likelihood, and k_fixed with
V_min = 0.694 d^3; errors are delete-one-block jackknifes over spatial blocks of cells.""",
    "rlp": """\
phi_RLP of each friction line at the line's lowest phi_i, by a rule that does not fix an
exponent: the plateau of the slowest rates when three or more agree within their errors, else
phi = phi_RLP + a Gamma^beta with beta free, else none; a limit above a measured looser
packing of the same mu is refused. The figure shows the packings and the limits.""",
    "equation_of_state": """\
Equation of state and entropy per Z(mu) line. X (V_g/lambda) from Eq. (1), infinite at
phi_RLP; s (lambda) from Eq. (2) with the constant s(phi_RCP) of ``s_rcp.json``; errors are
bootstrap half-widths (68 %), systematics the change when non-extensive packings enter with
var/n at n ~ N/10 or their window fit, the form of the sigma2 fit and the gas;
``extrapolated`` marks phi outside the line's fitted packings.""",
    "overlapping_histograms": """\
Compactivity differences by overlapping histograms (McNamara et al., PRE 80, 031301, 2009), one
row per pair of neighbouring packings of a Z(mu) line and cluster size n: 1/X1 - 1/X2 from the
slope of the log ratio of their histograms of the n-cluster volume W_n, beside Eq. (1)'s
difference with its errors. The figure plots one against the other; the provenance holds the
slope R (1 when they agree) for each n.""",
    "shannon": """\
Shannon entropy of Voronoi cluster classes, per packing and cluster size n: H(n) = -sum p ln p
over the nauty classes of m sampled n-clusters, with the number of classes, m and ln m.""",
    "shannon_entropy": """\
Shannon entropy density per packing, primary reading: s = H(10) - H(9) (lambda per grain,
Chao-Shen), random-point clusters on the Voronoi network, with s_err (jackknife over 2^3
spatial blocks) and s_sys (spread over the readings of ``shannon.sys_factors``). The mu = 0
mean is s(phi_RCP) (paper 1.1 lambda).""",
    "shannon_thresholds": """\
Every reading of the Shannon estimate per packing (the primary, then one factor changed at a
time: face-area cut, network, growth rule), with its window of resolved cluster sizes, s,
s_err, the factor changed and whether it enters s_sys (``shannon.sys_factors``).""",
    "meso": """\
Mesoscopic Z-ensemble theory, Eq. (5): one row per coordination Z and compactivity X
(X in V_g/lambda, s_meso in lambda). w(z) = 2 sqrt(3) V_g / z,
g(z) = C h_z^z on z in [Z, 6] with h_z = {{ snakemake.config["meso"]["h_z"] }} and the
normalisation "{{ snakemake.config["meso"]["normalisation"] }}" (default C = h_z^-7: 1/h_z
states per unit z, derived so that s_meso vanishes at phi_RCP - phi = 0.0142 h_z and is 0 for
the frictionless single state Z = 6). s_meso = <w>/X + ln int g exp(-w/X) dz and
phi = 1/(1 + <w>). The provenance JSON beside the table holds the X -> infinity limits and the
zero crossing.""",
    "paper_comparison": """\
Our numbers beside the paper's: one row per quantity (phi_RCP at mu = 0, phi_RLP as Gamma -> 0
at the largest mu, Z at mu = 0 and at the largest mu, s(phi_RCP) of s_rcp.json, the shape of
s(phi), and the theory's phi(X -> 0) and zero of s_meso). ``deviation_sigma`` is
(ours - paper) over the statistical, systematic and quoted-precision errors combined, and
``agrees`` is abs(deviation_sigma) <= 2. The same table is printed at the end of the run.""",
}


def _sp() -> tuple[Column, ...]:
    return (
        Column("mu", "", "Coulomb friction coefficient (inf: LAMMPS ran xmu = 1e4)"),
        Column("Gamma", "", "compression rate, dimensionless: -t0 dlnV/dt, t0 = d sqrt(rho/G)"),
        Column("phi_i", "", "volume fraction of the initial gas"),
        Column("N", "", "number of grains"),
        Column("seed", "", "seed of the initial gas"),
    )


def _cols(*specs) -> tuple[Column, ...]:
    out = []
    for spec in specs:
        if isinstance(spec, Column):
            out.append(spec)
        elif isinstance(spec, tuple) and spec and isinstance(spec[0], Column):
            out.extend(spec)
        else:
            out.append(Column(*spec))
    return tuple(out)


SP_ID = ("sp", "", "state-point id, e.g. mu0.1_Gamma0.001_phii0.4_N400_seed1")

#: The columns of packings.csv that rule homogeneity's ``homogeneity.json`` records add
#: (``analysis.steps.homogeneity``), in their order; optional: older records lack them.
HOMOGENEITY = _cols(
    Column("S_kmin", "", "S(k) at the box's smallest wave vectors (rule homogeneity)", True),
    Column("S_kmin_err", "", "error of S_kmin", True),
    Column("Q6", "", "global bond-orientational order Q6 (crystallinity)", True),
    Column("plateau", "", "var(W_n)/n at N/10 over that at N/100", True),
    Column("plateau_err", "", "jackknife error of plateau", True),
    Column("gas", "", "how the initial gas was made", True),
    Column("gas_S_kmin", "", "S_kmin of the gas snapshots (mean)", True),
    Column("gas_S_kmin_sd", "", "scatter of gas_S_kmin", True),
    Column("gas_Q6", "", "Q6 of the gas snapshots (mean)", True),
    Column("gas_Q6_sd", "", "scatter of gas_Q6", True),
    Column("gas_snapshots", "", "gas snapshots measured", True),
)
HOMOGENEITY_COLUMNS = [c.name for c in HOMOGENEITY]

#: The columns of packings.csv from rule characterise's records, after the state point.
CHARACTERISED = _cols(
    ("phi", "", "volume fraction of the jammed packing"),
    ("Z", "", "mechanical coordination: force-carrying contacts per grain, rattlers removed"),
    ("Z_rattler2", "", "Z with rattlers = grains with fewer than 2 contacts"),
    ("Z_rattler4", "", "Z with rattlers = grains with fewer than 4 contacts"),
    ("z", "", "geometric coordination: contacts with gap <= gap_tol d per grain"),
    ("pressure", "Pa", "final pressure"),
    ("rattler_fraction", "", "fraction of grains removed as rattlers"),
    ("pstar", "", "reduced pressure p/G"),
    ("kinetic_energy_star", "", "reduced kinetic energy E_kin/(N V_g G)"),
    ("net_force_star", "", "mean net force on a grain / (G d^2)"),
    ("mean_overlap", "d", "mean overlap of the contacts"),
    ("xmu", "", "the friction coefficient LAMMPS ran with (1e4 for mu = inf)"),
    ("md_steps", "", "MD steps of all attempts"),
    ("wall_time_s", "s", "wall time of all attempts"),
    ("id", "", "state-point id"),
    ("attempts", "", "LAMMPS runs it took"),
    ("resumed", "", "whether the packing resumed from a checkpoint"),
)
#: The state point and ``CHARACTERISED``: what every characterise.json gives packings.csv.
CHARACTERISED_COLUMNS = [c.name for c in (*_sp(), *CHARACTERISED)]

#: The columns of packings.csv from rule jamming_point's ``jamming_point.json`` records.
JAMMING_POINT = _cols(
    ("phi_J", "", "jamming point phi_J as p -> 0 (rule jamming_point; NaN without one)"),
    ("phi_J_err", "", "statistical error of phi_J"),
    ("phi_J_sys", "", "systematic error of phi_J"),
    ("phi_J_free", "", "phi_J with the Hertz exponent free"),
    ("phi_exponent_free", "", "the fitted exponent of phi - phi_J ~ p^a"),
    ("Z_J", "", "Z as p -> 0"),
    ("Z_J_err", "", "statistical error of Z_J"),
    ("Z_J_sys", "", "systematic error of Z_J"),
    ("Z_rattler2_J", "", "Z_J under the < 2 rattler rule"),
    ("Z_rattler2_J_err", "", "error of Z_rattler2_J"),
    ("Z_rattler4_J", "", "Z_J under the < 4 rattler rule"),
    ("Z_rattler4_J_err", "", "error of Z_rattler4_J"),
    ("phi_unjammed", "", "the densest rung of the ladder that unjammed"),
    ("n_rungs", "", "rungs of the pressure ladder"),
    ("jamming_point_wall_s", "s", "wall time of the ladder"),
)
JAMMING_POINT_COLUMNS = [c.name for c in JAMMING_POINT]

PACKINGS = Table(
    "packings",
    "packings_table",
    "packing",
    "every packing of the campaign, characterised (rattlers removed iteratively), with its "
    "homogeneity and its jamming point.",
    _cols(
        _sp(),
        CHARACTERISED,
        HOMOGENEITY,
        JAMMING_POINT,
        (
            "homogeneous",
            "",
            "1 unless plateau > plateau_reference(N) + homogeneity_sigma "
            "plateau_err (empty without a plateau)",
        ),
    ),
)

FLUCTUATIONS = Table(
    "fluctuations",
    "fluctuation_tables",
    "packing and cluster size n",
    "volume of clusters of n contacting grains (and of the n nearest centres), Fig. 1b inset.",
    _cols(
        _sp(),
        SP_ID,
        ("n", "", "cluster size"),
        ("mean_W", "V_g", "mean cluster volume mean(W_n)"),
        ("var_W", "V_g^2", "var(W_n) of clusters grown on the contact network"),
        ("var_W_err", "V_g^2", "jackknife error of var_W (spatial blocks, surrogate-scaled)"),
        ("var_W_euclid", "V_g^2", "var(W_n) of the seed and its n - 1 nearest centres"),
        ("var_W_euclid_err", "V_g^2", "jackknife error of var_W_euclid"),
    ),
)

FLUCTUATION_DENSITY = Table(
    "fluctuation_density",
    "fluctuation_tables",
    "packing",
    "the fluctuation density sigma2 = var(W_n)/n of every packing, Fig. 1b.",
    _cols(
        _sp(),
        SP_ID,
        ("phi", "", "volume fraction"),
        ("Z", "", "mechanical coordination"),
        ("sigma2", "V_g^2", "fit var(W_n) = sigma2 n (1 - n/N) + b n^(2/3) over [n_min, n_max]"),
        ("sigma2_err", "V_g^2", "error of sigma2"),
        ("surface_b", "V_g^2", "surface term b of the fit"),
        ("surface_b_err", "V_g^2", "error of surface_b"),
        ("chi2_dof", "", "mean squared residual over its error"),
        ("sigma2_window_shift", "V_g^2", "sigma2 over [2 n_min, n_max] minus sigma2"),
        ("fit_status", "", "extensive when the fit passed both tests, else why not"),
        ("error_scale", "", "surrogate factor applied to the jackknife errors"),
        ("n_min", "", "lower end of the fit window"),
        ("n_max", "", "upper end of the fit window"),
        ("sigma2_euclid", "V_g^2", "the same fit for clusters of the n nearest centres"),
        ("sigma2_euclid_err", "V_g^2", "error of sigma2_euclid"),
        ("fit_status_euclid", "", "fit_status of the nearest-centre fit"),
        ("sigma2_sk", "V_g^2", "S_kmin / phi^2, the structure-factor estimate"),
        ("S_kmin", "", "S(k) averaged over the box wave vectors with 0 < k <= 3 (2 pi / L)"),
        ("sigma2_nmax", "V_g^2", "var(W_n)/n at n = n_max ~ N/10, the paper's reading"),
        ("sigma2_nmax_err", "V_g^2", "error of sigma2_nmax"),
        ("plateau", "", "var(W_n)/n at N/10 over that at N/100"),
        ("plateau_err", "", "jackknife error of plateau"),
        ("alpha", "", "log-log slope of var(W_n)/(1 - n/N) over the window (diagnostic)"),
        ("alpha_err", "", "error of alpha"),
        ("var_W1", "V_g^2", "single-cell variance"),
        ("mean_W_dev", "", "largest abs(mean(W_n) phi / n - 1), a check of the cluster rule"),
        ("n_seeds", "", "cluster seeds"),
        ("n_component", "", "grains of the largest component of the contact network"),
    ),
)

KGAMMA = Table(
    "kgamma",
    "kgamma",
    "packing",
    "k-Gamma fits of the single-cell Voronoi volumes.",
    _cols(
        _sp(),
        SP_ID,
        ("phi", "", "volume fraction"),
        ("Z", "", "mechanical coordination"),
        ("k", "", "k-Gamma shape k with V_min free"),
        ("k_err", "", "error of k"),
        ("V_min", "d^3", "V_min of the free fit"),
        ("V_min_err", "d^3", "error of V_min"),
        ("k_fixed", "", "k with V_min = kgamma.v_min_fixed"),
        ("k_fixed_err", "", "error of k_fixed"),
        ("V_mean", "d^3", "mean Voronoi volume"),
    ),
)

KGAMMA_HISTOGRAMS = Table(
    "kgamma_histograms",
    "kgamma",
    "packing and bin",
    "histogram of the reduced cell volume x = (V - V_min)/(<V> - V_min), V_min fixed.",
    _cols(
        SP_ID,
        ("phi", "", "volume fraction"),
        ("x", "", "bin centre of the reduced volume"),
        ("density", "", "probability density of x over all N cells"),
    ),
    report=False,
)

RLP = Table(
    "rlp",
    "rlp",
    "mu",
    "phi_RLP of every friction line as Gamma -> 0 at its lowest phi_i.",
    _cols(
        ("mu", "", "friction of the line"),
        ("Z", "", "mean Z of the packings used"),
        ("phi_rlp", "", "the limit phi_RLP"),
        ("phi_rlp_err", "", "statistical error"),
        ("phi_rlp_sys", "", "systematic error (0: no exponent is varied)"),
        ("rule", "", "plateau, beta_free or none"),
        ("method", "", "what it found, or why not"),
        ("quantity", "", "phi_J when every packing has one, else phi"),
        ("n_packings", "", "packings used"),
        ("n_points", "", "compression rates used"),
        ("Gamma_min", "", "smallest Gamma"),
        ("phi_i", "", "the lowest phi_i of the line"),
        ("beta", "", "exponent of phi = phi_RLP + a Gamma^beta (beta_free only)"),
        ("beta_err", "", "error of beta"),
        ("amplitude", "", "amplitude a (beta_free only)"),
        ("phi_rlp_fit", "", "the limit before the refusal"),
        ("phi_loosest", "", "the loosest packing of that mu"),
        ("refused", "", "whether the limit lies above a looser measured packing"),
    ),
)

EQUATION_OF_STATE = Table(
    "equation_of_state",
    "equation_of_state",
    "Z(mu) line and phi grid node",
    "compactivity X(phi), Eq. (1), and entropy s(phi), Eq. (2), per Z(mu) line "
    "(analysis/equation_of_state.py).",
    _cols(
        ("mu", "", "friction of the line"),
        ("Z", "", "mean Z of the line"),
        ("phi", "", "grid node"),
        ("X", "V_g/lambda", "compactivity, Eq. (1); inf at phi_RLP"),
        ("X_err", "V_g/lambda", "bootstrap half-width of the central 68 %"),
        ("X_sys", "V_g/lambda", "non-extensive packings at n ~ N/10 against their window fit"),
        ("s", "lambda", "entropy per grain, Eq. (2), including s(phi_RCP)"),
        ("s_err", "lambda", "bootstrap half-width, with the error of s(phi_RCP)"),
        ("s_sys", "lambda", "as X_sys, with the systematic error of s(phi_RCP)"),
        ("X_form", "V_g/lambda", "largest change over the other sigma2_model and degree + 1"),
        ("s_form", "lambda", "as X_form, for s"),
        ("X_gas", "V_g/lambda", "largest change over the EOS of each gas (phi_i)"),
        ("s_gas", "lambda", "as X_gas, for s"),
        (
            "X_hom",
            "V_g/lambda",
            "change when the heterogeneous packings are kept instead of left out (or the reverse)",
        ),
        ("s_hom", "lambda", "as X_hom, for s"),
        ("extrapolated", "", "phi outside the phi range of the line's fitted packings"),
        ("phi_rlp", "", "lower limit phi_RLP of Eq. (1)"),
        ("phi_rlp_source", "", "lowest, theory or extrapolated (rlp.csv)"),
        ("phi_rcp", "", "upper limit phi_RCP of Eq. (2)"),
        ("phi_rcp_source", "", "value, mu0, densest, degenerate or rcp_state"),
    ),
)

OVERLAPPING_HISTOGRAMS = Table(
    "overlapping_histograms",
    "overlapping_histograms",
    "pair of neighbouring packings of a Z(mu) line and cluster size n",
    "Delta(1/X) of overlapping histograms of W_n against Eq. (1).",
    _cols(
        ("mu", "", "friction of the line"),
        ("sp_1", "", "the denser packing"),
        ("sp_2", "", "the looser packing"),
        ("phi_1", "", "phi of sp_1"),
        ("phi_2", "", "phi of sp_2"),
        ("n", "", "subsystem size: grains of the contact cluster (1: one Voronoi cell)"),
        ("delta_inv_x", "1/V_g", "1/X1 - 1/X2 from the slope of ln(c1/c2) against W_n"),
        ("delta_inv_x_err", "1/V_g", "error: block jackknife or scaled fit error, the larger"),
        ("chi2_dof", "", "how straight the log ratio is"),
        ("n_bins", "", "common bins of the fit"),
        ("delta_inv_x_eq1", "1/V_g", "Eq. (1)'s prediction for the pair"),
        ("delta_inv_x_eq1_err", "1/V_g", "its statistical error"),
        ("delta_inv_x_eq1_sys", "1/V_g", "its systematic error"),
        ("z", "", "difference over the errors combined"),
        ("delta_inv_x_gauss", "1/V_g", "n (1/phi2 - 1/phi1) / var(W_n), two Gaussians' value"),
    ),
)

_READING = (
    ("reading", "", "the reading: rule/network[/cut]"),
    ("rule", "", "cluster rule (random_point, grown, deterministic)"),
    ("network", "", "voronoi or contact"),
    ("min_face_area", "", "face-area cut a / mean(a) of the Voronoi network (NaN on contact)"),
    ("factor", "", "the factor changed from the primary ('' for the primary)"),
)
_H = (
    ("mean_degree", "", "mean degree of the network"),
    ("n", "", "cluster size"),
    ("m", "", "clusters sampled"),
    ("m_eff", "", "effective independent samples"),
    ("classes", "", "distinct nauty classes"),
    ("coverage", "", "sample coverage"),
    ("H", "lambda", "bias-corrected Shannon entropy of the classes"),
    ("H_err", "lambda", "error of H"),
    ("dH", "lambda", "H(n) - H(n - 1)"),
    ("dH_err", "lambda", "error of dH"),
    ("H_plugin", "lambda", "plug-in entropy"),
    ("H_plugin_m", "lambda", "plug-in entropy with the Miller-Madow term"),
    ("ln_m_eff", "lambda", "the ceiling ln m_eff H can never pass"),
    ("in_window", "", "whether n is in the window of s"),
    ("n_samples", "", "samples drawn"),
)
SHANNON = Table(
    "shannon",
    "shannon_tables",
    "packing and cluster size n",
    "H(n) of the primary reading of every packing.",
    _cols(_sp(), *_READING, ("in_s_sys", "", "whether the reading enters s_sys"), *_H),
)
SHANNON_READINGS = Table(
    "shannon_readings",
    "shannon_tables",
    "packing, reading and cluster size n",
    "H(n) and dH(n) of every reading of every packing.",
    _cols(
        _sp(),
        *_READING,
        ("primary", "", "whether this is the primary reading"),
        ("in_s_sys", "", "whether the reading enters s_sys"),
        *_H,
    ),
    report=False,
)
_ENTROPY = _cols(
    _sp(),
    ("phi", "", "volume fraction"),
    ("Z", "", "mechanical coordination"),
    *_READING,
    ("primary", "", "whether this is the primary reading"),
    ("in_s_sys", "", "whether the reading enters s_sys"),
    ("mean_degree", "", "mean degree of the network"),
    ("s", "lambda", "Shannon entropy per grain: H(n) - H(n - 1) at n = s_n"),
    ("s_err", "lambda", "jackknife error over spatial blocks"),
    ("s_sys", "lambda", "largest change over the readings of shannon.sys_factors (primary)"),
    ("n_window", "", "the window of resolved n"),
    ("n_lo", "", "its lower end"),
    ("n_hi", "", "its upper end"),
    ("m", "", "clusters sampled"),
    ("m_eff", "", "largest effective sample"),
    ("bias_correction", "", "entropy estimator of H"),
    ("s_estimator", "", "how s is read off dH(n)"),
    ("s_n_used", "", "the n whose increment is s"),
    ("reason", "", "why s is what it is, or why not"),
    Column("s_window", "", "plateau window used for s", True),
    Column("s_lo", "lambda", "lowest plateau of dH over the reasonable windows", True),
    Column("s_lo_err", "lambda", "error of s_lo", True),
    Column("s_hi", "lambda", "highest plateau", True),
    Column("s_hi_err", "lambda", "error of s_hi", True),
    Column("s_sys_lo", "lambda", "s - s_lo", True),
    Column("s_sys_hi", "lambda", "s_hi - s", True),
    Column("dH_slope", "lambda", "trend of dH over the last increments, per unit n", True),
    Column("dH_slope_err", "lambda", "error of dH_slope", True),
    Column("converged", "", "whether dH is flat", True),
    Column("s_extrapolate", "lambda", "1/n extrapolation of dH (information)", True),
    Column("s_extrapolate_err", "lambda", "its error", True),
    Column("boundary", "", "boundary rule of grown clusters", True),
)
SHANNON_ENTROPY = Table(
    "shannon_entropy",
    "shannon_tables",
    "packing (primary reading), then one per other cluster rule and network",
    "the Shannon entropy s of every packing; s(phi_RCP) comes from its mu = 0 rows.",
    _ENTROPY,
)
SHANNON_THRESHOLDS = Table(
    "shannon_thresholds",
    "shannon_tables",
    "packing and reading",
    "the shannon_entropy columns for every reading (network, face cut, growth rule).",
    _ENTROPY,
)

MESO = Table(
    "meso",
    "meso",
    "Z and X of the log grid",
    "the mesoscopic theory, Eq. (5).",
    _cols(
        ("Z", "", "lower limit of the z integral"),
        ("h_z", "", "spacing of states in g(z) = C h_z^z"),
        ("X", "V_g/lambda", "compactivity"),
        ("phi", "", "volume fraction V_g / (V_g + mean(w))"),
        ("s_meso", "lambda", "entropy per grain, without s(phi_RCP)"),
    ),
)

PAPER_COMPARISON = Table(
    "paper_comparison",
    "paper_comparison",
    "compared quantity",
    "the campaign against the paper's numbers.",
    _cols(
        ("quantity", "", "what is compared"),
        ("paper", "", "the paper's value"),
        ("paper_err", "", "half its last quoted digit"),
        ("ours", "", "the campaign's value"),
        ("ours_err", "", "statistical error"),
        ("ours_sys", "", "systematic error"),
        ("deviation", "", "ours - paper"),
        ("deviation_sigma", "", "deviation over the total error"),
        ("agrees", "", "abs(deviation_sigma) <= 2 (the collapse row: its verdict)"),
        ("kind", "", "test (could have disagreed) or by_construction (not counted)"),
        ("note", "", "where ours comes from"),
    ),
)

#: Every table of ``results/tables/``, by name (the file is ``<name>.csv``).
TABLES = {
    t.name: t
    for t in (
        PACKINGS,
        FLUCTUATIONS,
        FLUCTUATION_DENSITY,
        KGAMMA,
        KGAMMA_HISTOGRAMS,
        RLP,
        EQUATION_OF_STATE,
        OVERLAPPING_HISTOGRAMS,
        SHANNON,
        SHANNON_ENTROPY,
        SHANNON_READINGS,
        SHANNON_THRESHOLDS,
        MESO,
        PAPER_COMPARISON,
    )
}


def column_reference() -> str:
    """docs/columns.md: every table of ``TABLES``, its rule, one row, and its columns with
    units (generated; rule ``column_reference``)."""
    out = [
        "# Table columns",
        "",
        "Generated from `analysis/tables.py` by rule `column_reference`; do not edit by hand.",
        "Every table `T.csv` of `results/tables/` has `T.csv.provenance.json` beside it (inputs,",
        "config, units, versions). Units: volumes in grain volumes V_g, lengths in grain",
        "diameters d, X in V_g/lambda, entropies per grain in lambda (nats, lambda = 1); an",
        "empty unit is a label, a count or a pure number. Per-packing files, figures and",
        "s_rcp.json: [outputs.md](outputs.md).",
        "",
    ]
    for t in TABLES.values():
        out += [f"## `{t.file}`", "", f"Rule `{t.rule}`: {t.description} One row per {t.row}.",
                "", "| column | unit | description |", "|---|---|---|"]  # fmt: skip
        for c in t.columns:
            note = " (absent from older records)" if c.optional else ""
            out.append(f"| `{c.name}` | {c.unit} | {c.description}{note} |")
        out.append("")
    return "\n".join(out).rstrip("\n") + "\n"
