"""Packing characterisation on hand-built cases with known answers."""

import numpy as np
import pytest

from analysis.packing import (
    Packing,
    characterise,
    coordination,
    geometric_contacts,
    remove_rattlers,
    volume_fraction,
)


def lattice(kind: str, cells: int, a: float = 1.0):
    """Points of a cubic lattice (sc, bcc, fcc) in a periodic cube of cells^3 unit cells."""
    basis = {
        "sc": [[0, 0, 0]],
        "bcc": [[0, 0, 0], [0.5, 0.5, 0.5]],
        "fcc": [[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]],
    }[kind]
    g = np.arange(cells)
    cell = np.stack(np.meshgrid(g, g, g, indexing="ij"), -1).reshape(-1, 3)
    pts = (cell[:, None, :] + np.asarray(basis)[None]).reshape(-1, 3) * a
    return pts, np.full(3, cells * a)


# nearest-neighbour distance and count of each lattice (a = 1)
TOUCHING = {
    "sc": (1.0, 6, np.pi / 6),
    "bcc": (np.sqrt(3) / 2, 8, np.sqrt(3) * np.pi / 8),
    "fcc": (np.sqrt(2) / 2, 12, np.pi / (3 * np.sqrt(2))),
}


@pytest.mark.parametrize("kind", ["sc", "bcc", "fcc"])
def test_touching_lattice_phi_and_contacts(kind):
    dnn, coord, phi_exact = TOUCHING[kind]
    pts, box = lattice(kind, 4)
    pk = Packing(pts, np.full(len(pts), dnn / 2), np.zeros(3), box)
    assert volume_fraction(pk.radii, pk.box_length) == pytest.approx(phi_exact, rel=1e-12)
    pairs, gap = geometric_contacts(pk, gap_tol=1e-6)
    assert len(pairs) == coord * len(pts) // 2
    assert np.allclose(gap, 0, atol=1e-12)
    assert np.all(np.bincount(pairs.ravel(), minlength=pk.N) == coord)


def test_contacts_across_periodic_faces():
    # Two spheres of radius 0.5 at opposite faces of a box of side 10: they touch through
    # the x face (minimum image), and a third is 0.2 away from both.
    pos = np.array([[0.1, 5.0, 5.0], [9.2, 5.0, 5.0], [5.0, 5.0, 5.0]])
    pk = Packing(pos, np.full(3, 0.5), np.zeros(3), np.full(3, 10.0))
    pairs, gap = geometric_contacts(pk, gap_tol=0.0)
    # overlap 0.1 through the face
    assert pairs.tolist() == [[0, 1]]
    assert gap[0] == pytest.approx(-0.1)
    # a gap tolerance brings nobody else in: the third sphere is far
    pairs, _ = geometric_contacts(pk, gap_tol=0.5)
    assert pairs.tolist() == [[0, 1]]


def test_positions_are_wrapped_and_box_lo_respected():
    pos = np.array([[-0.4, 0.0, 0.0], [10.6, 0.0, 0.0]])  # both outside [1, 11)
    pk = Packing(pos, np.full(2, 0.5), np.ones(3), np.full(3, 10.0))
    assert np.all(pk.positions >= 1) and np.all(pk.positions < 11)
    pairs, gap = geometric_contacts(pk, gap_tol=0.0)
    assert pairs.tolist() == [[0, 1]] and gap[0] == pytest.approx(0.0, abs=1e-12)


def test_rattler_removal_is_iterative():
    # A complete graph K5 (every node 4 contacts) plus a tail 5-6-7 hanging from node 0:
    # 7 has one contact, removing it leaves 6 with one, then 5 with one.
    k5 = [(i, j) for i in range(5) for j in range(i + 1, 5)]
    pairs = np.array(k5 + [(0, 5), (5, 6), (6, 7)])
    keep, iterations = remove_rattlers(pairs, 8, min_contacts=2)
    assert keep.tolist() == [True] * 5 + [False] * 3
    assert iterations == 3
    c = coordination(pairs, 8, min_contacts=2)
    assert c["Z"] == pytest.approx(4.0)  # K5 alone
    assert c["rattler_fraction"] == pytest.approx(3 / 8)
    # with threshold 4 the K5 survives too; node 0 loses the tail and keeps 4
    keep4, _ = remove_rattlers(pairs, 8, min_contacts=4)
    assert keep4.tolist() == [True] * 5 + [False] * 3
    # an isolated particle is a rattler
    keep, _ = remove_rattlers(np.zeros((0, 2), int), 3, 1)
    assert not keep.any()


def test_characterise_uses_forces_and_geometry():
    dnn, coord, phi = TOUCHING["fcc"]
    pts, box = lattice("fcc", 3)
    radii = np.full(len(pts), dnn / 2 * 1.0001)  # tiny overlaps everywhere
    pk0 = Packing(pts, radii, np.zeros(3), box)
    pairs, _ = geometric_contacts(pk0, gap_tol=1e-3)
    fn = np.ones(len(pairs))
    on_zero = (pairs == 0).any(axis=1)
    fn[on_zero] = 1e-9  # particle 0 touches its 12 neighbours without carrying force
    pk = Packing(
        pts,
        radii,
        np.zeros(3),
        box,
        contacts=pairs,
        normal_force=fn,
        tangential_force=np.zeros(len(pairs)),
    )
    out = characterise(pk, force_tol=1e-6, gap_tol=1e-3, min_contacts=4)
    assert out["z"] == pytest.approx(12.0)
    assert out["n_contacts"] == len(pairs) - 12
    assert out["rattler_fraction"] == pytest.approx(1 / pk.N)
    assert out["Z"] == pytest.approx(2 * (len(pairs) - 12) / (pk.N - 1))
    assert out["mean_overlap"] == pytest.approx(1e-4, rel=1e-3)
    assert out["phi"] == pytest.approx(phi * 1.0001**3, rel=1e-9)


def test_packing_rejects_bad_shapes():
    with pytest.raises(ValueError, match="positions"):
        Packing(np.zeros((3, 2)), np.ones(3), np.zeros(3), np.ones(3))
    with pytest.raises(ValueError, match="radii"):
        Packing(np.zeros((3, 3)), np.ones(2), np.zeros(3), np.ones(3))
    with pytest.raises(ValueError, match="contact indices"):
        Packing(
            np.zeros((2, 3)),
            np.ones(2),
            np.zeros(3),
            np.full(3, 10.0),
            contacts=[[0, 5]],
            normal_force=[1.0],
            tangential_force=[0.0],
        )


def test_prefix_table():
    from analysis.graph import prefix_table

    rows = np.array([0, 0, 0, 1, 2, 2])
    nodes = np.array([5, 3, 9, 7, 1, 4])
    t = prefix_table(rows, nodes, 4, 2)
    assert t.tolist() == [[5, 3], [7, -1], [1, 4], [-1, -1]]
