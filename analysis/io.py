"""I/O layer: LAMMPS dumps and logs in, packings and tables out.

Everything that touches a path lives here or in ``analysis.steps``; the numerical core never
does. Writers are atomic: they write a temporary file beside the target and ``os.replace``
it, so an output is either complete or absent, never half-written.

Packing folder layout (one per state point, ``results/packing/{sp}/``):

- ``final.dump``    LAMMPS ``dump custom``: ``id x y z radius ix iy iz`` and the box.
- ``contacts.dump`` LAMMPS ``dump local``: ``id1 id2`` and the contact force terms
  (``fn`` normal and ``ft`` tangential magnitude in N, ``dist`` the centre distance in m;
  the overlap is ``r_i + r_j - dist``).
- ``thermo.csv``    the thermo log (step, time, phi, p*, e*, ...).
- ``summary.json``  the summary record, with provenance and the SHA-256 ``checksums`` of the
  two dumps, which every packing reader checks (``verify_packing``). The contact network,
  Z and the rattlers are in ``results/characterise/{sp}/characterise.json`` (rule
  ``characterise``).

Checksums. Every file a writer of this module puts in place (and every packing dump the
packing step installs, ``install_file``) gets a sidecar ``<name>.sha256`` in the format of
``sha256sum`` (``sha256sum -c`` checks it). Every reader here verifies the sidecar before
it parses the file (``verify_file``), and when the workflow is parsed ``check_results``
moves every file that differs from its sidecar aside (``<name>.corrupt``) and re-dates the
sidecar of every missing or moved file, so that Snakemake remakes it and reruns what
depends on it (the sidecars are inputs of the rules that read the files:
``checksum_stamp``). A file without a sidecar (made before sidecars existed) is adopted
as it is.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import math
import os
import re
import sys
import tempfile
import time
from collections.abc import Mapping
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from analysis.packing import Packing
from analysis.tables import STATE_POINT_COLUMNS  # noqa: F401 (re-exported)


class DumpFormatError(ValueError):
    """A dump or table file does not have the expected content."""


class CorruptOutputError(DumpFormatError):
    """An output file differs from the checksum recorded when it was written."""


class CorruptPackingError(CorruptOutputError):
    """A packing file differs from the checksum recorded in its ``summary.json``."""


def sha256_file(path) -> str:
    """Hex SHA-256 of a file's bytes."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


# --------------------------------------------------------------------------- checksums
#: Suffix of a file's checksum sidecar: ``table.csv`` -> ``table.csv.sha256``.
SIDECAR_SUFFIX = ".sha256"
#: Suffix of a file moved aside because it differs from its sidecar.
CORRUPT_SUFFIX = ".corrupt"


def sidecar_path(path) -> Path:
    """``<path>.sha256``: the checksum sidecar of ``path``."""
    path = Path(path)
    return path.with_name(path.name + SIDECAR_SUFFIX)


def _sidecar_text(path: Path, digest: str) -> str:
    return f"{digest}  {path.name}\n"


def write_sidecar(path, digest: str | None = None) -> Path:
    """Write ``<path>.sha256`` (atomically) with the SHA-256 of ``path`` (or ``digest``)."""
    path = Path(path)
    digest = sha256_file(path) if digest is None else digest
    side = sidecar_path(path)
    with atomic_output(side, checksum=False) as tmp:
        tmp.write_text(_sidecar_text(path, digest))
    return side


def recorded_sha256(path) -> str | None:
    """The SHA-256 that the sidecar of ``path`` records, or None (no sidecar, an empty
    placeholder, or the note of a file found missing or corrupt)."""
    side = sidecar_path(path)
    try:
        words = side.read_text(errors="replace").split()
    except OSError:
        return None
    if (
        len(words) == 2
        and re.fullmatch(r"[0-9a-f]{64}", words[0])
        and words[1] == side.name[: -len(SIDECAR_SUFFIX)]
    ):
        return words[0]
    return None


def is_sidecar(side) -> bool:
    """A sidecar: an empty placeholder, ``<sha256>  <name>`` or a note of ``_note`` (not a
    stamp that happens to end in .sha256, such as ``deck/deck.sha256``)."""
    side = Path(side)
    if not side.name.endswith(SIDECAR_SUFFIX):
        return False
    try:
        text = side.read_text(errors="replace")
    except OSError:
        return False
    name = side.name[: -len(SIDECAR_SUFFIX)]
    return text == "" or text.split()[1:2] == [name] or text.startswith(f"# {name} ")


def verify_file(path) -> None:
    """Raise ``CorruptOutputError`` naming ``path`` if it differs from the SHA-256 of its
    sidecar (truncated, cut or edited since it was written). No sidecar: nothing to check."""
    path = Path(path)
    expected = recorded_sha256(path)
    if expected is None or not path.is_file():
        return
    if sha256_file(path) != expected:
        raise CorruptOutputError(
            f"{path}: content differs from the checksum in {sidecar_path(path)} (truncated or "
            "edited since it was written); run the workflow again: it moves the file aside "
            f"({path.name}{CORRUPT_SUFFIX}) and remakes it and what depends on it"
        )


def install_file(src, dest) -> None:
    """Move ``src`` onto ``dest`` (same file system) and write the sidecar of ``dest``."""
    dest = Path(dest)
    digest = sha256_file(src)
    os.replace(src, dest)
    write_sidecar(dest, digest)


def _note(path: Path, what: str) -> None:
    """Rewrite the sidecar of ``path`` with a note (dated now, a new content): every rule
    that takes the sidecar as input is older than it and reruns."""
    stamp = time.strftime("%Y-%m-%dT%H:%M:%S", time.gmtime()) + f".{time.time_ns() % 10**9:09d}"
    with atomic_output(sidecar_path(path), checksum=False) as tmp:
        tmp.write_text(f"# {path.name} {what} at {stamp} UTC: remade by the workflow\n")


def checksum_stamp(path) -> str:
    """The sidecar of ``path`` as a rule input (a ``*_stamp`` input: ``step_inputs`` drops
    it). Called by input functions when the workflow is parsed: a missing sidecar is made,
    for an existing file with its checksum and its date (nothing reruns: the file is
    adopted as it is), else empty and dated ``STAMP_EPOCH`` (the file is still to be
    made; its writer replaces the sidecar)."""
    path = Path(path)
    side = sidecar_path(path)
    if not side.exists():
        if path.is_file():
            write_sidecar(path)
            st = path.stat()
            os.utime(side, ns=(st.st_atime_ns, st.st_mtime_ns))
        else:
            with atomic_output(side, checksum=False) as tmp:
                tmp.write_text("")
                os.utime(tmp, (STAMP_EPOCH, STAMP_EPOCH))
    return str(side)


def check_results(results_dir, skip=("work",)) -> list[str]:
    """Check every file under ``results_dir`` that has a sidecar; one message per problem.

    - differs from its sidecar: moved aside to ``<name>.corrupt`` and its sidecar re-dated
      (``_note``), so that Snakemake remakes it and reruns what depends on it;
    - missing while its sidecar records a checksum (deleted): its sidecar is re-dated;
    - an empty sidecar beside an existing file: the file is adopted (checksum written).

    Folders named in ``skip`` (the packing step's checkpoints) are not searched. Run when
    the workflow is parsed (workflow/rules/common.smk), before any job.
    """
    root = Path(results_dir)
    problems = []
    if not root.is_dir():
        return problems
    for dirpath, dirnames, filenames in os.walk(root):
        if Path(dirpath) == root:
            dirnames[:] = [d for d in dirnames if d not in skip]
        for name in filenames:
            if not name.endswith(SIDECAR_SUFFIX) or name.startswith("."):
                continue
            path = Path(dirpath) / name[: -len(SIDECAR_SUFFIX)]
            if not is_sidecar(sidecar_path(path)):
                continue
            expected = recorded_sha256(path)
            if expected is None:
                if path.is_file() and sidecar_path(path).stat().st_size == 0:
                    write_sidecar(path)  # a placeholder beside a file its writer made
                continue
            if not path.is_file():
                _note(path, "missing")
                problems.append(f"{path}: missing; remade, with what depends on it")
            elif sha256_file(path) != expected:
                aside = path.with_name(path.name + CORRUPT_SUFFIX)
                os.replace(path, aside)
                _note(path, "corrupt")
                problems.append(
                    f"{path}: differs from its checksum (truncated or edited); moved to "
                    f"{aside.name} and remade, with what depends on it"
                )
    return problems


# --------------------------------------------------------------------------- atomic writers
def _atomic_path(path: Path):
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    # mkstemp creates 0600 files; give the final file the usual umask-based mode.
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)
    return path, Path(tmp)


@contextlib.contextmanager
def atomic_output(path, checksum: bool = True):
    """Yield a temporary path beside ``path``; on success rename it onto ``path``.

    Whatever the body writes to the temporary path appears under ``path`` whole or not at
    all (the temporary file is removed on error). With ``checksum`` the sidecar
    ``<path>.sha256`` is written after the rename (a crash between the two leaves a file
    that differs from its sidecar: it is remade, never trusted).
    """
    path, tmp = _atomic_path(path)
    try:
        yield tmp
        digest = sha256_file(tmp) if checksum else None
        os.replace(tmp, path)
        if checksum:
            write_sidecar(path, digest)
    finally:
        tmp.unlink(missing_ok=True)


#: Date of a stamp that says "nothing changed" (1 Jan 1970): older than every output.
STAMP_EPOCH = 0.0


def write_stamp(path, text: str, dated_now) -> None:
    """Write ``text`` to the stamp file ``path`` (atomically) unless it already holds it.

    A stamp is a rule's input that stands for something Snakemake cannot date, such as a
    text or a set: Snakemake reruns the rule when the stamp is newer than its outputs. A
    rewritten stamp is dated now if ``dated_now()`` is true (its dependants rerun), else
    ``STAMP_EPOCH`` (nothing is out of date). ``dated_now`` is called only when the stamp
    is rewritten.
    """
    path = Path(path)
    if path.is_file() and path.read_text() == text:
        return
    with atomic_output(path, checksum=False) as tmp:
        tmp.write_text(text)
        if not dated_now():
            os.utime(tmp, (STAMP_EPOCH, STAMP_EPOCH))


def _json_default(obj):
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.floating):
        return float(obj)
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, Path):
        return str(obj)
    raise TypeError(f"not JSON serialisable: {type(obj)}")


def clean_json(obj):
    """``obj`` with non-finite floats mapped to strings so the JSON stays standard ('inf',
    'nan'), as every JSON file of the workflow writes them."""
    if isinstance(obj, float | np.floating) and not math.isfinite(obj):
        return "inf" if obj > 0 else ("-inf" if obj < 0 else "nan")
    if isinstance(obj, Mapping):
        return {str(k): clean_json(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [clean_json(v) for v in obj]
    return obj


def atomic_write_json(obj: Mapping[str, Any], path, checksum: bool = True) -> None:
    """Write ``obj`` as indented JSON, atomically, with its sidecar (``atomic_output``).
    Infinite floats become the string 'inf'."""
    with atomic_output(path, checksum) as tmp, open(tmp, "w") as fh:
        json.dump(clean_json(obj), fh, indent=2, sort_keys=False, default=_json_default)
        fh.write("\n")


def versions() -> dict[str, str]:
    """Versions of Python and of the packages that make and analyse the packings."""
    out = {"python": sys.version.split()[0]}
    for pkg in (
        "jammed-entropy",
        "lammps",
        "numpy",
        "scipy",
        "freud-analysis",
        "pynauty",
        "pandas",
        "matplotlib",
        "snakemake",
    ):
        try:
            out[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            out[pkg] = "not installed"
    return out


def atomic_write_csv(
    df: pd.DataFrame, path, provenance: Mapping[str, Any] | None = None, sidecar: bool = True
) -> None:
    """Write a table atomically, with its provenance in ``<path>.provenance.json``.

    The provenance (what the step passes: inputs, config values, fits) always gets the
    package versions added. The CSV itself stays a plain table that pandas, numpy or a
    spreadsheet read directly. ``sidecar=False`` writes no provenance file (for a table whose
    folder already has its record, like a packing's ``thermo.csv`` beside ``summary.json``).
    """
    with atomic_output(path) as tmp:
        df.to_csv(tmp, index=False, float_format="%.10g")
        if sidecar:
            prov = {**(provenance or {}), "versions": versions()}
            atomic_write_json(prov, provenance_path(path), checksum=False)


def write_table(df: pd.DataFrame, path, name: str, provenance: Mapping[str, Any] | None = None):
    """Write a table of ``results/tables/`` (``atomic_write_csv``) after checking its columns
    against the declaration ``analysis.tables.TABLES[name]`` (a missing or undeclared column
    is an error naming the table and the column); the provenance's ``units`` are the
    declaration's."""
    from analysis.tables import TABLES

    table = TABLES[name]
    table.check(df.columns)
    prov = {**(provenance or {}), "units": table.units(), "columns": "analysis/tables.py"}
    atomic_write_csv(df, path, prov)


def provenance_path(path) -> Path:
    path = Path(path)
    return path.with_name(path.name + ".provenance.json")


def atomic_savefig(fig, path, **kwargs) -> None:
    """``fig.savefig`` to a temporary file, then rename onto ``path``."""
    path = Path(path)
    with atomic_output(path) as tmp:
        fig.savefig(tmp, format=path.suffix.lstrip(".") or "png", **kwargs)


# --------------------------------------------------------------------------- LAMMPS dumps
def read_lammps_dump(path, verify: bool = True) -> tuple[dict[str, Any], pd.DataFrame]:
    """Read the last frame of a LAMMPS text dump (``dump custom`` or ``dump local``), with
    ``verify`` checked against its sidecar first (``verify_file``).

    Returns
    -------
    header : dict with ``timestep`` (int), and for atom dumps ``box_lo`` (3,),
        ``box_length`` (3,), ``periodic`` (3 bools), or for local dumps the box too.
    table : DataFrame with one column per dumped quantity, named as in the ``ITEM:`` line.
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"dump file not found: {path}")
    if verify:
        verify_file(path)
    lines = read_text(path, "LAMMPS dump").splitlines()
    starts = [k for k, line in enumerate(lines) if line.startswith("ITEM: TIMESTEP")]
    if not starts:
        raise DumpFormatError(f"{path}: no 'ITEM: TIMESTEP' line, not a LAMMPS text dump")
    offset = starts[-1]
    lines = lines[offset:]
    header: dict[str, Any] = {}
    k = 0
    columns = None
    n_rows = None

    def number_line(j: int, n: int, conv=float) -> list:
        """n numbers from line j of the frame; DumpFormatError naming file and line."""
        try:
            words = lines[j].split()[:n]
            vals = [conv(w) for w in words]
        except (IndexError, ValueError):
            vals = []
        if len(vals) != n:
            text = lines[j] if j < len(lines) else "<end of file>"
            raise DumpFormatError(
                f"{path}, line {offset + j + 1}: expected {n} number(s), got {text!r}"
            )
        return vals

    while k < len(lines):
        line = lines[k]
        if line.startswith("ITEM: TIMESTEP"):
            header["timestep"] = number_line(k + 1, 1, int)[0]
            k += 2
        elif line.startswith("ITEM: NUMBER OF"):
            n_rows = number_line(k + 1, 1, int)[0]
            k += 2
        elif line.startswith("ITEM: BOX BOUNDS"):
            flags = line.split()[3:]
            if any(f in ("xy", "xz", "yz") for f in flags):
                raise DumpFormatError(f"{path}: triclinic boxes are not supported")
            bounds = np.array([number_line(k + 1 + a, 2) for a in range(3)])
            header["box_lo"] = bounds[:, 0]
            header["box_length"] = bounds[:, 1] - bounds[:, 0]
            header["boundary"] = flags[:3] if flags else ["pp"] * 3
            header["periodic"] = [f == "pp" for f in header["boundary"]]
            k += 4
        elif line.startswith("ITEM: ATOMS") or line.startswith("ITEM: ENTRIES"):
            columns = line.split()[2:]
            k += 1
            break
        else:
            k += 1
    if columns is None or n_rows is None:
        raise DumpFormatError(f"{path}: missing 'ITEM: ATOMS/ENTRIES' or 'NUMBER OF' section")
    body = lines[k : k + n_rows]
    if len(body) != n_rows:
        raise DumpFormatError(
            f"{path}: header announces {n_rows} rows, found {len(body)} (file truncated?)"
        )
    data = np.zeros((n_rows, len(columns)))
    for r, row in enumerate(body):
        words = row.split()
        try:
            if len(words) != len(columns):
                raise ValueError
            data[r] = [float(w) for w in words]
        except ValueError:
            raise DumpFormatError(
                f"{path}, line {offset + k + r + 1}: expected {len(columns)} numbers "
                f"({' '.join(columns)}), got {row!r} (file truncated or corrupt?)"
            ) from None
    return header, pd.DataFrame(data, columns=columns)


ATOM_COLUMNS = ["id", "x", "y", "z", "radius"]
CONTACT_COLUMNS = ["id1", "id2", "fn", "ft"]


def verify_packing(summary_path, files: dict | None = None) -> None:
    """Check the packing files against the SHA-256 checksums recorded in ``summary_path``
    (key ``checksums``: {"final.dump": ..., "contacts.dump": ...}); raise
    ``CorruptPackingError`` naming the file and how to recover. ``files`` maps those names to
    paths (default: beside the summary). A summary without checksums passes; a missing
    summary file passes too (a packing folder of an older version)."""
    summary_path = Path(summary_path)
    if summary_path.is_dir():
        summary_path = summary_path / "summary.json"
    folder = summary_path.parent
    files = {k: Path(v) for k, v in (files or {}).items()}
    if not summary_path.is_file():
        return
    try:
        sums = read_json(summary_path).get("checksums") or {}
    except CorruptOutputError:
        raise
    except ValueError as err:
        raise CorruptPackingError(
            f"{summary_path}: not valid JSON ({err}); delete the folder {folder} and run the "
            "workflow again to remake the packing"
        ) from None
    for name, expected in sums.items():
        path = files.get(name, folder / name)
        if not path.is_file() or sha256_file(path) != expected:
            raise CorruptPackingError(
                f"{path}: {'missing' if not path.is_file() else 'content differs from'} the "
                f"checksum recorded in {summary_path} (truncated or edited); delete the folder "
                f"{folder} and run the workflow again to remake the packing"
            )


def read_packing(folder, verify: bool = True) -> Packing:
    """Read ``final.dump`` and ``contacts.dump`` of a packing folder into a ``Packing``.

    Rows are sorted by atom id; contacts become 0-based row indices with i < j. With
    ``verify`` the files are first checked against the checksums of ``summary.json``
    (``verify_packing``).
    """
    folder = Path(folder)
    return read_packing_files(folder / "final.dump", folder / "contacts.dump", verify=verify)


def read_packing_files(dump, contacts=None, verify: bool = True) -> Packing:
    """``read_packing`` from explicit paths: the atoms dump and (optional) contacts dump.

    A ``contacts`` path that does not exist (or None) gives a packing without contacts. With
    ``verify``, the files are checked against the checksums of the packing folder's
    ``summary.json`` beside ``dump`` (``verify_packing``).
    """
    dump = Path(dump)
    if verify:
        files = {"final.dump": dump} | ({"contacts.dump": contacts} if contacts else {})
        verify_packing(dump.parent / "summary.json", files)
    header, atoms = read_lammps_dump(dump, verify=verify)
    missing = [c for c in ATOM_COLUMNS if c not in atoms.columns]
    if missing:
        raise DumpFormatError(f"{dump}: missing columns {missing}")
    if "box_lo" not in header:
        raise DumpFormatError(f"{dump}: no box bounds")
    atoms = atoms.sort_values("id", kind="stable")
    ids = atoms["id"].to_numpy().astype(np.int64)
    if len(np.unique(ids)) != len(ids):
        raise DumpFormatError(f"{dump}: duplicate atom ids")
    pairs = np.zeros((0, 2), dtype=np.int64)
    fn = ft = np.zeros(0)
    contacts_file = Path(contacts) if contacts is not None else None
    if contacts_file is not None and contacts_file.exists():
        _, con = read_lammps_dump(contacts_file, verify=verify)
        missing = [c for c in CONTACT_COLUMNS if c not in con.columns]
        if missing:
            raise DumpFormatError(f"{contacts_file}: missing columns {missing}")
        row_of = pd.Series(np.arange(len(ids)), index=ids)
        a = row_of.reindex(con["id1"].astype(np.int64)).to_numpy()
        b = row_of.reindex(con["id2"].astype(np.int64)).to_numpy()
        if np.isnan(a.astype(float)).any() or np.isnan(b.astype(float)).any():
            raise DumpFormatError(f"{contacts_file}: contact names an atom id not in {dump.name}")
        pairs = np.sort(np.stack([a, b], axis=1).astype(np.int64), axis=1)
        fn = con["fn"].to_numpy()
        ft = con["ft"].to_numpy()
        # A pair may be listed once per rank/ghost image (newton off): keep it once.
        _, first = np.unique(pairs, axis=0, return_index=True)
        first = np.sort(first)
        pairs, fn, ft = pairs[first], fn[first], ft[first]
    return Packing(
        positions=atoms[["x", "y", "z"]].to_numpy(),
        radii=atoms["radius"].to_numpy(),
        box_lo=header["box_lo"],
        box_length=header["box_length"],
        ids=ids,
        contacts=pairs,
        normal_force=fn,
        tangential_force=ft,
    )


def read_text(path, what: str = "text") -> str:
    """The text of ``path`` (UTF-8, a byte-order mark dropped); ``DumpFormatError`` naming
    the file for a folder, compressed or undecodable bytes."""
    path = Path(path)
    if path.is_dir():
        raise DumpFormatError(f"{path}: is a folder, not a {what} file")
    raw = path.read_bytes()
    for magic, kind in COMPRESSED_MAGIC.items():
        if raw.startswith(magic):
            raise DumpFormatError(
                f"{path}: a {kind}-compressed file; decompress it first (a {what} file is read "
                "as plain text)"
            )
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as err:
        line = raw[: err.start].count(b"\n") + 1
        raise DumpFormatError(
            f"{path}, line {line}: byte 0x{raw[err.start]:02x} at offset {err.start} is not "
            f"UTF-8 text (a binary or corrupt file?); a {what} file is plain text"
        ) from None


#: Leading bytes of compressed files, refused by name (``read_text``).
COMPRESSED_MAGIC = {
    b"\x1f\x8b": "gzip",
    b"BZh": "bzip2",
    b"\xfd7zXZ\x00": "xz",
    b"\x28\xb5\x2f\xfd": "zstd",
    b"PK\x03\x04": "zip",
}


def read_table(path, **kwargs) -> pd.DataFrame:
    """``pd.read_csv(path, **kwargs)`` of a table the workflow wrote, verified against its
    sidecar first (``verify_file``); a table that cannot be parsed raises
    ``DumpFormatError`` naming the file, never a bare pandas error."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"table not found: {path}")
    verify_file(path)
    try:
        return pd.read_csv(path, **kwargs)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as err:
        raise DumpFormatError(
            f"{path}: not a readable CSV table ({str(err).strip()[:200]}); delete it and run "
            "the workflow again to remake it"
        ) from None


def read_json(path) -> dict[str, Any]:
    """A JSON record written by ``atomic_write_json``, 'inf'/'-inf'/'nan' strings as floats.

    Verified against its sidecar first (``verify_file``); a file that is not JSON raises
    ``DumpFormatError`` naming it and the line, never a bare ``JSONDecodeError``."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"record not found: {path}")
    verify_file(path)
    try:
        data = json.loads(read_text(path, "JSON"))
    except json.JSONDecodeError as err:
        raise DumpFormatError(
            f"{path}, line {err.lineno} column {err.colno}: not valid JSON ({err.msg}; "
            "truncated or edited?); delete it and run the workflow again to remake it"
        ) from None

    def unclean(v):
        if isinstance(v, str) and v in ("inf", "-inf", "nan"):
            return float(v)
        if isinstance(v, dict):
            return {k: unclean(x) for k, x in v.items()}
        if isinstance(v, list):
            return [unclean(x) for x in v]
        return v

    return unclean(data)


def read_summary(folder) -> dict[str, Any]:
    """The ``summary.json`` of a packing folder, with 'inf' strings mapped back to floats."""
    path = Path(folder) / "summary.json"
    if not path.is_file():
        raise FileNotFoundError(f"packing summary not found: {path}")
    return read_json(path)
