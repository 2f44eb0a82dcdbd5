"""Studies of finished campaigns: the markdown and figures of docs/ from a campaign's tables.

Each module is one study and one rule of ``workflow/rules/studies.smk`` (rule
``study_<module>``): it reads a campaign's ``tables/`` (or, where it says so, its per-packing
outputs under ``results_dir``), and writes one markdown page (and a figure where it has one),
whole or not at all. The studies read the numerical core (``analysis.eos``,
``analysis.packing``, ...) and the I/O helpers (``analysis.io``); they never import the step
layer. The equation of state is ``analysis.equation_of_state`` (``equation_of_state_frame``
runs it on a campaign's tables as rule equation_of_state does); phi_RLP is
``analysis.rlp.rlp_table``, s(phi_RCP) ``analysis.s_rcp.s_rcp_from_tables`` and the
comparison with the paper ``analysis.comparison.compare_with_paper``.

``snakemake studies --configfile config/paper_scale.yaml --config results_dir=DIR``
rebuilds docs/paper_scale from the finished campaign in DIR (docs/studies.md).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from analysis.equation_of_state import EOSSettings, EquationOfState
from analysis.io import atomic_output


def mu_label(mu: float) -> str:
    """mu as the tables print it: %g, or inf."""
    return "inf" if np.isinf(mu) else f"{mu:g}"


def measured_line(eos: pd.DataFrame, mu: float) -> pd.DataFrame:
    """The rows of one Z(mu) line of equation_of_state.csv inside its packings' phi range
    with a finite X."""
    return eos[(eos.mu == mu) & ~eos.extrapolated.astype(bool) & np.isfinite(eos.X)]


def equation_of_state_frame(fluctuation_density, s_rcp, rlp=None, /, **config):
    """The equation of state of rule equation_of_state (``analysis.equation_of_state``) on a
    campaign's tables: config holds the ``equation_of_state`` keys (the section, or the
    ``config`` of a table's provenance). Returns (the table as a DataFrame, provenance)."""
    # No packings table is passed, so no packing is judged and the homogeneity rule has no
    # effect; records older than the rule lack its key.
    config = {"heterogeneous": "keep", **config}
    result = EquationOfState(EOSSettings.from_config(config)).compute(
        fluctuation_density, s_rcp, rlp
    )
    return pd.DataFrame(result.table), result.provenance


def write_markdown(text: str, path) -> None:
    """Write ``text`` (ending in one newline) to ``path``, whole or not at all."""
    with atomic_output(Path(path)) as tmp:
        Path(tmp).write_text(text.rstrip("\n") + "\n")


def read_table(tables, name: str) -> pd.DataFrame:
    """``tables/<name>`` (or its ``.xz``-compressed copy) as a DataFrame, mu as float; a
    clear error naming the file."""
    path = Path(tables) / name
    if not path.is_file() and Path(f"{path}.xz").is_file():
        path = Path(f"{path}.xz")
    if not path.is_file():
        raise FileNotFoundError(f"{path}: table missing (is the campaign finished?)")
    df = pd.read_csv(path)
    if "mu" in df.columns:
        df["mu"] = df["mu"].astype(float)
    return df
