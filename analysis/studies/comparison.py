"""The comparison page of a campaign: paper_comparison.csv as tests and non-tests.

Rule study_comparison (``comparison.md`` of the campaign's docs). Reads
``paper_comparison.csv`` (rule paper_comparison, ``analysis.comparison``) and writes

1. the count "A of M tests agree" (``analysis.comparison.agreement_count``: rows of kind
   ``test`` with a value), and how many rows hold by construction;
2. the tests: paper +- paper_err, ours +- ours_err (+- ours_sys), the deviation in combined
   errors, whether it agrees (abs(deviation_sigma) <= 2; the collapse row by its verdict);
3. the rows that hold by construction, with the note that says why they cannot fail,
   listed and not counted.

Every number on the page is the table's; nothing is computed here but the formatting.
"""

from __future__ import annotations

import math

import pandas as pd

from analysis.comparison import KINDS, agreement_count
from analysis.studies import read_table, write_markdown


def _pm(value, err=math.nan, sys=math.nan) -> str:
    """``value +- err +- sys`` with the finite, non-zero errors only (4 significant digits;
    ``-`` for a missing value)."""
    if math.isnan(value):
        return "-"
    out = f"{value:.4g}"
    for e in (err, sys):
        if math.isfinite(e) and e > 0:
            out += f" +- {e:.2g}"
    return out


def tests_table(df: pd.DataFrame) -> pd.DataFrame:
    """The test rows as printed: quantity, paper, ours, deviation, agrees."""
    tests = df[df["kind"] == KINDS[0]]
    return pd.DataFrame(
        {
            "test": tests["quantity"],
            "paper": [_pm(p, e) for p, e in zip(tests["paper"], tests["paper_err"], strict=True)],
            "ours": [
                _pm(*v)
                for v in zip(tests["ours"], tests["ours_err"], tests["ours_sys"], strict=True)
            ],
            "deviation": [
                f"{d:+.1f} sigma" if math.isfinite(d) else "" for d in tests["deviation_sigma"]
            ],
            "agrees": [
                ("yes" if a else "no") if math.isfinite(o) else "no value"
                for a, o in zip(tests["agrees"].astype(bool), tests["ours"], strict=True)
            ],
        }
    )


def render(tables, name: str) -> str:
    """The comparison page (markdown) of the campaign whose tables are in ``tables``."""
    df = read_table(tables, "paper_comparison.csv")
    if "kind" not in df.columns:
        raise ValueError(
            f"{tables}/paper_comparison.csv has no column kind (a table made before the "
            "comparison said which rows are tests): make it again with rule paper_comparison"
        )
    agree, tests = agreement_count(df)
    built = df[df["kind"] == KINDS[1]]
    lines = [
        f"# The comparison with the paper: {name}",
        "",
        "Made by rule `study_comparison` from `paper_comparison.csv` (rule `paper_comparison`,",
        "`analysis.comparison`; how each row is made and why a row is or is not a test:",
        "docs/comparison.md). Errors: statistical, then systematic; a test agrees when",
        "|ours - paper| is at most 2 combined errors.",
        "",
        f"**{agree} of {tests} tests agree** with the paper within the stated errors; "
        f"{len(built)} rows hold by construction and are not counted.",
        "",
        "## Tests",
        "",
        tests_table(df).to_markdown(index=False),
        "",
        "## Rows that hold by construction (not counted)",
        "",
    ]
    for row in built.itertuples():
        lines.append(f"- {row.quantity}: {_pm(row.ours, row.ours_err, row.ours_sys)}; {row.note}")
    return "\n".join(lines)


def study_comparison(tables, name: str, output) -> None:
    """Write the comparison page of ``tables`` to ``output``."""
    write_markdown(render(tables, name), output)
