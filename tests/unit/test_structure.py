"""Structure-factor and Q6 diagnostics on cases with known answers (analysis.structure)."""

import numpy as np
import pytest

from analysis.structure import (
    box_wave_vectors,
    configuration_structure,
    gas_structure,
    q6_global,
    s_kmin,
    structure_factor_small_k,
)


def _lattice(cells, basis, a=1.0):
    """Points of a lattice of ``cells`` cubic cells (edge a) with the given fractional basis."""
    g = np.stack(np.meshgrid(*[np.arange(c) for c in cells], indexing="ij"), -1).reshape(-1, 3)
    return a * (g[:, None, :] + np.asarray(basis)[None]).reshape(-1, 3)


FCC_BASIS = [[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]]


def test_wave_vectors_cubic_box_are_the_61_smallest():
    n, k = box_wave_vectors([7.0, 7.0, 7.0], 3.0)
    assert len(n) == 61  # half of the 122 non-zero integer points with |n|^2 <= 9
    assert np.all(np.sum(n**2, axis=1) <= 9)
    # one of each +-n pair
    as_set = {tuple(v) for v in n}
    assert not any(tuple(-v) in as_set for v in n)
    np.testing.assert_allclose(k, 2 * np.pi * n / 7.0)


def test_wave_vectors_orthorhombic_box():
    L = np.array([10.0, 10.0, 20.0])
    n, k = box_wave_vectors(L, 3.0)
    kmax = 3 * 2 * np.pi / np.prod(L) ** (1 / 3)
    assert np.all(np.linalg.norm(k, axis=1) <= kmax * (1 + 1e-12))
    # complete: a brute-force count of integer triples gives the same number
    r = range(-10, 11)
    brute = sum(
        1
        for a in r
        for b in r
        for c in r
        if (a, b, c) != (0, 0, 0)
        and np.linalg.norm(2 * np.pi * np.array([a, b, c]) / L) <= kmax * (1 + 1e-12)
    )
    assert len(n) == brute // 2
    assert np.any(n[:, 2] % 2 == 1)  # the long axis has the finer wave vectors


def test_simple_cubic_lattice_has_no_small_k_fluctuations():
    # 10^3 cells of edge 1 in a box of 10: no reciprocal lattice vector (2 pi per axis)
    # has |n| <= 3, so every box vector gives S = 0; the lattice may sit anywhere.
    pts = _lattice((10, 10, 10), [[0.37, 0.11, 0.8]])
    _, S = structure_factor_small_k(pts, [10.0, 10.0, 10.0])
    assert S.max() < 1e-20
    assert s_kmin(pts + 123.4, [10.0, 10.0, 10.0]) < 1e-20  # unwrapped positions: the same


def test_bragg_peak_inside_the_range():
    # 3^3 cells in a box of 3: n = (3, 0, 0) is a reciprocal lattice vector, S = N there.
    pts = _lattice((3, 3, 3), [[0.2, 0.5, 0.1]])
    n, k = box_wave_vectors([3.0, 3.0, 3.0])
    _, S = structure_factor_small_k(pts, [3.0, 3.0, 3.0])
    bragg = np.all(np.abs(n) % 3 == 0, axis=1)
    assert bragg.sum() == 3  # (3,0,0), (0,3,0), (0,0,3)
    np.testing.assert_allclose(S[bragg], len(pts), rtol=1e-12)
    assert S[~bragg].max() < 1e-20


def test_uniform_random_points_have_S_one():
    # Each S(k) of independent points is exponential with mean 1 (1 - 1/N exactly for
    # k != 0), so the mean over 61 vectors and 20 draws has sd ~ 1 / sqrt(1220) = 0.029.
    rng = np.random.default_rng(12)
    L = np.array([15.0, 15.0, 15.0])
    means = [s_kmin(rng.uniform(0, 15.0, (2000, 3)), L) for _ in range(20)]
    sd = 1 / np.sqrt(61 * 20)
    assert abs(np.mean(means) - 1) < 4 * sd
    # and the spread of single S values is that of an exponential (sd = mean)
    _, S = structure_factor_small_k(rng.uniform(0, 15.0, (2000, 3)), L)
    assert 0.5 < S.std() / S.mean() < 1.5


def test_q6_of_fcc():
    pts = _lattice((5, 5, 5), FCC_BASIS, a=1.0e-4)  # SI-sized lattice
    L = [5.0e-4] * 3
    assert q6_global(pts, L) == pytest.approx(0.5745, abs=1e-3)
    nn = 1.0e-4 / np.sqrt(2)
    assert q6_global(pts, L, r_max=1.1 * nn) == pytest.approx(0.5745, abs=1e-3)


def test_q6_of_random_points_is_small():
    rng = np.random.default_rng(3)
    L = np.array([14.0, 14.0, 14.0])
    q = q6_global(rng.uniform(0, 14.0, (3000, 3)), L)
    assert 0 < q < 0.05


def test_q6_is_reproducible_and_equals_freuds_global_order():
    import freud

    rng = np.random.default_rng(3)
    L = np.full(3, 14.0)
    r = rng.uniform(0.0, 14.0, (3000, 3))
    values = {q6_global(r, L) for _ in range(5)}
    assert len(values) == 1  # bit for bit, run after run
    box = freud.box.Box(*L)
    st = freud.order.Steinhardt(l=6, average=False, wl=False, weighted=False)
    st.compute((box, box.wrap(r - L / 2)), neighbors={"num_neighbors": 12, "exclude_ii": True})
    assert values.pop() == pytest.approx(float(st.order), rel=1e-5)


def test_configuration_structure_of_fcc():
    # 5^3 FCC cells of edge a in a box of 5 a: the reciprocal lattice (n = 5 (h, k, l), h, k,
    # l all even or all odd) has no point with |n| <= 3, so S = 0 at all 61 box vectors;
    # every grain has 12 nearest neighbours in aligned shells, Q6 = 0.5745.
    a = 1.0e-4
    rec = configuration_structure(_lattice((5, 5, 5), FCC_BASIS, a=a), [5 * a] * 3)
    assert rec["n_k"] == 61
    assert rec["S_kmin"] < 1e-20 and rec["S_kmin_err"] < 1e-20
    assert rec["Q6"] == pytest.approx(0.5745, abs=1e-3)


def test_configuration_structure_error_is_the_standard_error_over_the_vectors():
    rng = np.random.default_rng(8)
    pts, L = rng.uniform(0, 12.0, (1500, 3)), np.full(3, 12.0)
    rec = configuration_structure(pts, L)
    _, S = structure_factor_small_k(pts, L)
    assert rec["S_kmin"] == pytest.approx(S.mean(), rel=1e-12)
    assert rec["S_kmin_err"] == pytest.approx(S.std(ddof=1) / np.sqrt(61), rel=1e-12)
    assert 0 < rec["Q6"] < 0.05


def test_gas_structure_over_snapshots():
    # A lattice (S = 0, Q6 = 0.5745) and random points (S ~ 1, Q6 ~ 0.02), given out of
    # step order: the rows come back by step, the means and sds are over the snapshots.
    fcc, L = _lattice((5, 5, 5), FCC_BASIS), np.full(3, 5.0)
    rand = np.random.default_rng(4).uniform(0, 5.0, (500, 3))
    out = gas_structure([(2000, rand, L), (100, fcc, L)])
    assert out["snapshots"] == 2
    assert [r["step"] for r in out["per_snapshot"]] == [100, 2000]
    first, second = out["per_snapshot"]
    assert first["S_kmin"] < 1e-20 and first["Q6"] == pytest.approx(0.5745, abs=1e-3)
    assert second["S_kmin"] == pytest.approx(s_kmin(rand, L), rel=1e-12)
    assert out["S_kmin"] == pytest.approx((first["S_kmin"] + second["S_kmin"]) / 2)
    assert out["Q6_sd"] == pytest.approx(abs(first["Q6"] - second["Q6"]) / np.sqrt(2))


def test_gas_structure_of_one_and_of_no_snapshot():
    fcc, L = _lattice((5, 5, 5), FCC_BASIS), np.full(3, 5.0)
    one = gas_structure([(7, fcc, L)])
    assert one["snapshots"] == 1 and one["Q6"] == pytest.approx(0.5745, abs=1e-3)
    assert np.isnan(one["S_kmin_sd"]) and np.isnan(one["Q6_sd"])
    none = gas_structure([])
    assert none["snapshots"] == 0 and none["per_snapshot"] == []
    assert all(np.isnan(none[k]) for k in ("S_kmin", "S_kmin_sd", "Q6", "Q6_sd"))
