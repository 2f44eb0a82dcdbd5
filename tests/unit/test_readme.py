"""The README holds what it promises: at most 8,000 characters, a quick start of two
commands, and a paper-to-code map whose every function, deck and rule exists."""

import importlib
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
README = (ROOT / "README.md").read_text()


def section(title: str) -> str:
    start = README.index(f"## {title}")
    end = README.find("\n## ", start + 3)
    return README[start : end if end > 0 else None]


def rules() -> set[str]:
    text = "".join(p.read_text() for p in [ROOT / "Snakefile", *ROOT.glob("workflow/rules/*.smk")])
    return set(re.findall(r"^(?:local)?rule (\w+):", text, flags=re.M))


def resolve(dotted: str):
    """The object a dotted name ``analysis.module.name[.attr]`` names (ImportError or
    AttributeError if none)."""
    parts = dotted.split(".")
    for cut in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:cut]))
        except ModuleNotFoundError:
            continue
        for attr in parts[cut:]:
            obj = getattr(obj, attr)
        return obj
    raise ImportError(dotted)


def test_the_readme_is_at_most_8000_characters():
    assert len(README) <= 8000, len(README)


def test_the_quick_start_is_two_commands():
    block = re.search(r"```bash\n(.*?)```", section("Quick start"), flags=re.S).group(1)
    commands = [line for line in block.splitlines() if line.strip()]
    assert len(commands) == 2, commands
    assert "snakemake" in commands[0] and "pytest" in commands[1]


def test_every_function_deck_and_rule_of_the_paper_map_exists():
    table = [
        row for row in section("From the paper to the code").splitlines() if row.startswith("| ")
    ]
    rows = [row.split(" | ") for row in table[1:]]  # after the header
    known_rules = rules()
    names = 0
    for cells in rows:
        code, rule = cells[-2], cells[-1]
        for ticked in re.findall(r"`([^`]+)`", code):
            names += 1
            if ticked.startswith("analysis."):
                assert resolve(ticked) is not None, ticked
            elif ticked.startswith("lammps_inputs/"):
                assert (ROOT / ticked).is_file(), ticked
            else:  # a name inside a parenthesis: an attribute of the row's first object
                first = re.search(r"`(analysis\.[^`]+)`", code).group(1)
                owner = resolve(first.rsplit(".", 1)[0])
                assert hasattr(resolve(first), ticked) or hasattr(owner, ticked), ticked
        for name in re.findall(r"`(\w+)`", rule):
            assert name in known_rules, f"rule {name} of the README's map is not in the workflow"
    assert names >= len(rows)  # every row names its code
