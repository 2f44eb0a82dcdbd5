"""Voronoi volumes and network on crystals with known answers, and the consistency checks."""

from __future__ import annotations

import numpy as np
import pytest

from analysis.packing import Packing
from analysis.voronoi import (
    VoronoiCheckError,
    check_volumes,
    fold_network,
    voronoi_network,
    voronoi_volumes,
)

BASIS = {
    "sc": [[0, 0, 0]],
    "bcc": [[0, 0, 0], [0.5, 0.5, 0.5]],
    "fcc": [[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]],
}


def lattice(kind: str, m: int, a: float = 1.0e-4, shift: float = 0.013) -> Packing:
    """m^3 conventional cells of side a (SI-sized lengths on purpose), shifted off the box."""
    g = np.arange(m) * a
    cells = np.array(np.meshgrid(g, g, g, indexing="ij")).reshape(3, -1).T
    pos = np.concatenate([cells + np.array(b) * a for b in BASIS[kind]]) + shift * a
    return Packing(pos, np.full(len(pos), 0.2 * a), np.zeros(3), np.full(3, m * a))


@pytest.mark.parametrize("kind", ["sc", "bcc", "fcc"])
def test_lattice_volumes_equal(kind):
    p = lattice(kind, 4)
    w = voronoi_volumes(p)
    assert w.shape == (p.N,)
    np.testing.assert_allclose(w, p.volume / p.N, rtol=1e-6)
    assert w.sum() == pytest.approx(p.volume, rel=1e-12)


@pytest.mark.parametrize(
    "kind, n_neigh, areas",
    [
        ("sc", 6, [1.0]),
        ("fcc", 12, [1.0]),
        # BCC: truncated octahedron, 8 hexagons (side a sqrt2/4) and 6 squares (side a sqrt2/4).
        ("bcc", 14, None),
    ],
)
def test_lattice_network(kind, n_neigh, areas):
    p = lattice(kind, 4)
    pairs, rel = voronoi_network(p, min_face_area=0.0)
    assert pairs.dtype == np.int64 and pairs.shape[1] == 2
    assert np.all(pairs[:, 0] < pairs[:, 1])
    assert len(np.unique(pairs, axis=0)) == len(pairs)
    order = np.lexsort((pairs[:, 1], pairs[:, 0]))
    np.testing.assert_array_equal(order, np.arange(len(pairs)))
    counts = np.bincount(pairs.ravel(), minlength=p.N)
    assert np.all(counts == n_neigh)
    assert rel.mean() == pytest.approx(1.0)
    if areas is not None:
        np.testing.assert_allclose(rel, areas[0], rtol=1e-5)
    else:
        side = np.sqrt(2) / 4
        hexagon, square = 1.5 * np.sqrt(3) * side**2, side**2
        mean = (8 * hexagon + 6 * square) / 14
        got = np.unique(np.round(rel, 5))
        np.testing.assert_allclose(got, [square / mean, hexagon / mean], rtol=1e-4)
        # Dropping faces below the mean keeps only the 8 hexagons (nearest neighbours).
        pairs8, rel8 = voronoi_network(p, min_face_area=1.0)
        assert np.all(np.bincount(pairs8.ravel(), minlength=p.N) == 8)
        assert np.all(rel8 >= 1.0)


def test_small_box_images_folded():
    # 2x2x2 simple cubic: each particle meets the same neighbour through two opposite faces.
    p = lattice("sc", 2)
    pairs, rel = voronoi_network(p, min_face_area=0.0)
    assert len(pairs) == 12  # 8 particles x 3 distinct neighbours / 2
    np.testing.assert_allclose(rel, 1.0)  # every pair shares two equal faces: areas summed


def test_fold_network_sums_and_drops_self():
    i = np.array([0, 1, 0, 0, 2, 2])
    j = np.array([1, 0, 1, 0, 0, 1])
    a = np.array([1.0, 1.0, 2.0, 5.0, 3.0, 4.0])
    pairs, area = fold_network(i, j, a, 3)
    np.testing.assert_array_equal(pairs, [[0, 1]])
    np.testing.assert_allclose(area, [3.0])


def test_random_points_tile_box():
    rng = np.random.default_rng(3)
    n, length = 2000, 2.0e-3
    p = Packing(
        rng.random((n, 3)) * length,
        np.full(n, 1e-5),
        np.zeros(3),
        [length, 1.1 * length, 0.9 * length],
    )
    w = voronoi_volumes(p)
    assert np.all(w > 0)
    assert w.sum() == pytest.approx(p.volume, rel=1e-9)


def test_duplicate_points_rejected():
    p = lattice("sc", 3)
    pos = p.positions.copy()
    pos[5] = pos[7]
    bad = Packing(pos, p.radii, p.box_lo, p.box_length)
    with pytest.raises(VoronoiCheckError, match="duplicate"):
        voronoi_volumes(bad)


def test_duplicate_across_periodic_face_rejected():
    p = lattice("sc", 3, shift=0.0)
    pos = p.positions.copy()
    pos[1] = p.positions[0] + np.array([p.box_length[0], 0, 0]) * (1 - 1e-9)
    bad = Packing(pos, p.radii, p.box_lo, p.box_length)
    with pytest.raises(VoronoiCheckError, match="duplicate"):
        voronoi_volumes(bad)


def test_sum_check_fails_loudly():
    w = np.full(10, 1.0)
    check_volumes(w, 10.0)
    w[3] *= 1 + 1e-6
    with pytest.raises(VoronoiCheckError, match="sum to"):
        check_volumes(w, 10.0)
    w[3] = -1.0
    with pytest.raises(VoronoiCheckError, match="non-positive"):
        check_volumes(w, 10.0)


def test_bad_min_face_area():
    with pytest.raises(ValueError, match="min_face_area"):
        voronoi_network(lattice("sc", 3), min_face_area=-1)
