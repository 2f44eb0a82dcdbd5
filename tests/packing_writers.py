"""Writers of a ``Packing`` in the formats of packings made elsewhere (``csv``, ``xyz``,
``lammps-data``; ``analysis.external`` reads them, and writes ``lammps-dump`` itself), for
the tests of the import step (tests/unit/test_external.py, tests/workflow/test_reliability.py).

Every number is written with 17 significant digits, so a round trip is exact.
"""

from analysis.packing import Packing


def g17(x) -> str:
    return format(float(x), ".17g")


def write_csv(p: Packing, path, diameter=False, count=False):
    with open(path, "w") as fh:
        fh.write(f"# box_lo: {' '.join(map(g17, p.box_lo))}\n")
        fh.write(f"# box_hi: {' '.join(map(g17, p.box_lo + p.box_length))}\n")
        if count:
            fh.write(f"# N: {p.N}\n")
        fh.write("id,x,y,z,diameter\n" if diameter else "id,x,y,z,radius\n")
        for k in range(p.N):
            r = 2 * p.radii[k] if diameter else p.radii[k]
            fh.write(f"{p.ids[k]},{p.positions[k, 0]:.17g},{p.positions[k, 1]:.17g},"
                     f"{p.positions[k, 2]:.17g},{r:.17g}\n")  # fmt: skip


def write_xyz(p: Packing, path):
    L = p.box_length
    with open(path, "w") as fh:
        fh.write(f"{p.N}\n")
        origin = " ".join(map(g17, p.box_lo))
        fh.write(f'Lattice="{L[0]:.17g} 0 0 0 {L[1]:.17g} 0 0 0 {L[2]:.17g}" '
                 f'Origin="{origin}" Properties=species:S:1:pos:R:3\n')  # fmt: skip
        for k in range(p.N):
            x, y, z = p.positions[k]
            fh.write(f"G {x:.17g} {y:.17g} {z:.17g} {p.radii[k]:.17g}\n")


def write_data(p: Packing, path):
    lo, hi = p.box_lo, p.box_lo + p.box_length
    with open(path, "w") as fh:
        fh.write(f"LAMMPS data file\n\n{p.N} atoms\n1 atom types\n\n")
        for a, ax in enumerate("xyz"):
            fh.write(f"{lo[a]:.17g} {hi[a]:.17g} {ax}lo {ax}hi\n")
        fh.write("\nAtoms # sphere\n\n")
        for k in range(p.N):
            x, y, z = p.positions[k]
            fh.write(f"{p.ids[k]} 1 {2 * p.radii[k]:.17g} 2500 {x:.17g} {y:.17g} {z:.17g} 0 0 0\n")
