"""The campaign contract: config validation, the sweep, state-point names and parameters.

``validate_config`` checks a config against ``workflow/schemas/config.schema.yaml`` (JSON
schema, draft 2020-12), fills in every default, and raises ``ConfigError`` with one line per
problem naming the key and the rule it breaks, before any job runs.

The sweep is the cartesian product mu x Gamma x phi_i x seeds at one N. Each state point has
an id that states its parameters, e.g. ``mu0.5_Gamma1e-05_phii0.4_N400_seed1`` (mu = inf is
written ``muinf``), used as the folder name of everything made from it.
"""

from __future__ import annotations

import copy
import itertools
import math
import os
import re
import shlex
import shutil
import sys
from pathlib import Path
from typing import Any

import jsonschema
import yaml

from analysis.io import write_stamp

#: LAMMPS' largest accepted friction coefficient (pair gran/*: xmu between 0 and 1e4).
LAMMPS_XMU_MAX = 1.0e4

SCHEMA_PATH = Path(__file__).resolve().parent.parent / "workflow" / "schemas" / "config.schema.yaml"


class ConfigError(ValueError):
    """The campaign config breaks the schema or a cross-key rule."""


#: Most values (leaves) a config may hold once YAML aliases are expanded: far above any
#: campaign (a sweep of 10^4 state points lists a few hundred values), far below what
#: exhausts memory. A 1 KB "alias bomb" expands to 10^8 values.
MAX_CONFIG_VALUES = 100_000
#: Most YAML aliases (``*name``) a config file may use.
MAX_YAML_ALIASES = 1_000
#: Most characters of a value that an error message quotes.
MAX_QUOTED = 200
#: Snakemake evaluates a config file that sets this key as a YTE template (Python code)
#: when it loads it; the workflow refuses such configs.
YTE_KEY = "__use_yte__"


def short_repr(value, limit: int = MAX_QUOTED) -> str:
    """``repr(value)`` cut to ``limit`` characters (for error messages); a huge nested
    value is never expanded in full (``reprlib``)."""
    import reprlib

    r = reprlib.Repr()
    r.maxstring = r.maxother = limit
    r.maxlist = r.maxtuple = r.maxdict = 10
    r.maxlevel = 4
    text = r.repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _count_values(obj, limit: int) -> int:
    """Number of leaves of ``obj`` with lists and mappings expanded, counted up to
    ``limit + 1`` (the walk stops there, so a value shared a million times costs nothing)."""
    count = 0
    stack = [obj]
    while stack:
        node = stack.pop()
        if isinstance(node, dict):
            stack.extend(node.values())
            count += 1
        elif isinstance(node, list | tuple):
            stack.extend(node)
            count += 1
        else:
            count += 1
        if count > limit:
            return count
    return count


#: A list longer than this must hold numbers only: the schema's uniqueItems check
#: compares a list of mixed types pair by pair (quadratic: hours for 10^5 values).
LONG_LIST = 1_000


def _long_mixed_lists(obj, path=""):
    """Key paths of the lists longer than ``LONG_LIST`` that hold anything but numbers."""
    if isinstance(obj, dict):
        for k, v in obj.items():
            yield from _long_mixed_lists(v, f"{path}.{k}" if path else str(k))
    elif isinstance(obj, list):
        if len(obj) > LONG_LIST:
            if not all(isinstance(v, int | float) and not isinstance(v, bool) for v in obj):
                yield path or "<top level>"
        else:
            for k, v in enumerate(obj):
                yield from _long_mixed_lists(v, f"{path}[{k}]")


def check_config_size(config, where: str = "the config") -> None:
    """Refuse a config of more than ``MAX_CONFIG_VALUES`` values once expanded, or with a
    list of more than ``LONG_LIST`` values that are not all numbers (before anything
    copies, validates or prints it)."""
    if _count_values(config, MAX_CONFIG_VALUES) > MAX_CONFIG_VALUES:
        raise ConfigError(
            f"{where}: more than {MAX_CONFIG_VALUES} values once YAML aliases are expanded "
            "(an alias bomb?); refused before validation"
        )
    for key in _long_mixed_lists(config):
        raise ConfigError(
            f"invalid campaign config:\n  config key '{key}': a list of more than {LONG_LIST} "
            "values that are not all numbers (rule: long lists hold numbers)"
        )


class _CheckedLoader(yaml.SafeLoader):
    """``yaml.SafeLoader`` that refuses duplicate keys (naming both lines) and more than
    ``MAX_YAML_ALIASES`` aliases."""

    def __init__(self, stream, path):
        super().__init__(stream)
        self._path = path
        self._aliases = 0

    def compose_node(self, parent, index):
        if self.check_event(yaml.events.AliasEvent):
            self._aliases += 1
            if self._aliases > MAX_YAML_ALIASES:
                mark = self.peek_event().start_mark
                raise ConfigError(
                    f"{self._path}:{mark.line + 1}:{mark.column + 1}: more than "
                    f"{MAX_YAML_ALIASES} YAML aliases; refused (an alias bomb?)"
                )
        return super().compose_node(parent, index)

    def construct_mapping(self, node, deep=False):
        seen = {}
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=True)
            line = key_node.start_mark.line + 1
            try:
                hash(key)
            except TypeError:
                continue  # the base class raises its own error
            if key in seen:
                raise ConfigError(
                    f"{self._path}:{line}: key {short_repr(key)} given twice (lines "
                    f"{seen[key]} and {line}); YAML would keep only the last"
                )
            seen[key] = line
        return super().construct_mapping(node, deep=deep)


def load_config_file(path) -> dict:
    """A YAML campaign file as a dict; ``ConfigError`` naming the file (and the line and
    column where there is one) for: a syntax error (Snakemake's own message names
    neither), a duplicate key (both lines), more than ``MAX_YAML_ALIASES`` aliases or
    ``MAX_CONFIG_VALUES`` values, ``__use_yte__`` (a template Snakemake would run), a
    file that is not a mapping, a missing or unreadable file. An empty file is an empty
    config (every key at its default)."""
    path = Path(path)
    try:
        if path.is_dir():
            raise ConfigError(f"{path}: is a folder, not a config file")
        text = path.read_bytes().decode("utf-8-sig")
    except OSError as err:
        raise ConfigError(f"{path}: cannot read the config file ({err.strerror})") from None
    except UnicodeDecodeError as err:
        raise ConfigError(f"{path}: not UTF-8 text (byte offset {err.start})") from None
    loader = _CheckedLoader(text, path)
    try:
        data = loader.get_single_data()
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None) or getattr(err, "context_mark", None)
        where = f"{path}:{mark.line + 1}:{mark.column + 1}" if mark else str(path)
        problem = getattr(err, "problem", None) or str(err)
        raise ConfigError(f"{where}: not valid YAML: {problem}") from None
    finally:
        loader.dispose()
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ConfigError(
            f"{path}: a campaign config must be a mapping of sections, not "
            f"{type(data).__name__} {short_repr(data, 60)}"
        )
    if YTE_KEY in data:
        raise ConfigError(
            f"{path}: sets {YTE_KEY}, which makes Snakemake evaluate the file as a YTE "
            "template (Python code); this workflow refuses templated configs. A config file "
            "is trusted input: Snakemake evaluates a --configfile before the workflow can "
            "check it"
        )
    check_config_size(data, str(path))
    return data


def check_config_files(default, extra=()) -> dict:
    """Check the config files the Snakefile sees with ``load_config_file``: ``default``
    (config.yaml, when present) and the ``--configfile`` files ``extra``; return the
    content of ``default`` ({} when absent or empty: the defaults)."""
    for path in extra or ():
        load_config_file(path)
    return load_config_file(default) if Path(default).is_file() else {}


def load_schema(path=SCHEMA_PATH) -> dict:
    with open(path) as fh:
        return yaml.safe_load(fh)


def _with_defaults(validator_class):
    """Extend a jsonschema validator so that it fills ``default`` values in place."""
    validate_properties = validator_class.VALIDATORS["properties"]

    def set_defaults(validator, properties, instance, schema):
        if isinstance(instance, dict):
            for name, sub in properties.items():
                if "default" in sub and name not in instance:
                    instance[name] = copy.deepcopy(sub["default"])
        yield from validate_properties(validator, properties, instance, schema)

    return jsonschema.validators.extend(validator_class, {"properties": set_defaults})


def _error_text(error) -> str:
    """jsonschema's message, with the offending value quoted by ``short_repr`` (its own
    message quotes the whole value)."""
    text = error.message
    full = repr(error.instance)
    if len(full) > MAX_QUOTED and full in text:
        text = text.replace(full, short_repr(error.instance))
    return text if len(text) <= 2 * MAX_QUOTED else text[: 2 * MAX_QUOTED - 3] + "..."


def _sweep_size_errors(config: dict, schema: dict) -> list[str]:
    """The sweep's size (mu x Gamma x phi_i x seeds, plus each ``sweep.extra`` product) must
    not exceed ``sweep.max_state_points``: checked before the schema, from list lengths
    alone, so that a huge sweep is refused before anything expands it."""
    sweep = config.get("sweep") if isinstance(config, dict) else None
    if not isinstance(sweep, dict):
        return []
    props = schema["properties"]["sweep"]["properties"]
    cap = sweep.get("max_state_points", props["max_state_points"]["default"])
    if not isinstance(cap, int) or isinstance(cap, bool):
        return []  # the schema names it
    total = 0
    extras = sweep.get("extra", [])
    for part in [sweep, *(extras if isinstance(extras, list) else [])]:
        if not isinstance(part, dict):
            continue
        size = 1
        for key in ("mu", "Gamma", "phi_i", "seeds"):
            values = part.get(key, props[key].get("default", [None]))
            size *= len(values) if isinstance(values, list) else 1
        total += size
    if total > cap:
        return [
            f"config key 'sweep': {total} state points, above sweep.max_state_points = {cap} "
            "(rule: sweep size; raise sweep.max_state_points to run a larger sweep)"
        ]
    return []


#: Characters refused in paths: ASCII control characters (a newline, a tab, NUL...).
_CONTROL = re.compile(r"[\x00-\x1f\x7f]")


def _rule_printable_paths(config: dict) -> list[str]:
    """results_dir, the programs and the external packing paths hold no control
    characters (a newline in results_dir made folders no shell command can name)."""
    paths = {
        "results_dir": config["results_dir"],
        "lammps.executable": config["lammps"]["executable"],
        "lammps.mpiexec": config["lammps"]["mpiexec"],
    }
    for k, entry in enumerate(config.get("external_packings", [])):
        paths[f"external_packings[{k}].path"] = entry.get("path", "")
    out = []
    for k, entry in enumerate(config.get("external_packings", [])):
        if Path(entry.get("path", "")).is_dir():
            out.append(
                f"config key 'external_packings[{k}].path': {short_repr(entry['path'], 80)} is "
                "a folder (rule: the path of a packing file)"
            )
    for key, value in paths.items():
        m = _CONTROL.search(value)
        if m:
            out.append(
                f"config key '{key}': {short_repr(value, 80)} holds the control character "
                f"{m.group()!r} at position {m.start()} (rule: no control characters in paths)"
            )
    return out


def _key_path(error) -> str:
    parts = []
    for p in error.absolute_path:
        parts.append(f"[{p}]" if isinstance(p, int) else (("." if parts else "") + str(p)))
    return "".join(parts) or "<top level>"


def _below(config: dict, section: str, lo: str, hi: str, rule: str) -> list[str]:
    """Error line unless config[section][lo] < config[section][hi]."""
    sec = config[section]
    if sec[lo] >= sec[hi]:
        return [
            f"config key '{section}.{lo}': {sec[lo]} must be below {section}.{hi} "
            f"= {sec[hi]} (rule: {rule})"
        ]
    return []


def _rule_p_window(config: dict) -> list[str]:
    return _below(config, "jamming", "p_min", "p_max", "p_min < p_max")


def _rule_meso_X_window(config: dict) -> list[str]:
    return _below(config, "meso", "X_min", "X_max", "X_min < X_max")


def _walk(obj, path=""):
    """(key path, value) of every leaf of a nested config."""
    if isinstance(obj, dict):
        for k, v in obj.items():
            yield from _walk(v, f"{path}.{k}" if path else str(k))
    elif isinstance(obj, list):
        for k, v in enumerate(obj):
            yield from _walk(v, f"{path}[{k}]")
    else:
        yield path, obj


def _may_be_infinite(path: str) -> bool:
    """Only friction may be infinite: sweep.mu[k], sweep.extra[j].mu[k] and
    external_packings[k].mu."""
    return re.match(r"sweep\.(extra\[\d+\]\.)?mu\[", path) is not None or (
        path.startswith("external_packings[") and path.endswith("].mu")
    )


def _rule_finite(config: dict) -> list[str]:
    """NaN passes every JSON-schema bound (comparisons with NaN are false): refuse it, and
    refuse infinity everywhere but in a friction coefficient."""
    out = []
    for path, value in _walk(config):
        if isinstance(value, float) and not math.isfinite(value):
            if math.isnan(value) or not (value > 0 and _may_be_infinite(path)):
                out.append(
                    f"config key '{path}': {value} is not a finite number (rule: finite; "
                    "only a friction mu may be .inf)"
                )
    return out


def _rule_shannon_n_window(config: dict) -> list[str]:
    sh, n = config["shannon"], config["sweep"]["N"]
    out = []
    if not sh["n_min"] < sh["n_max"] <= n:
        out.append(
            f"config key 'shannon.n_min': n_min = {sh['n_min']}, n_max = {sh['n_max']}, "
            f"sweep.N = {n} (rule: n_min < n_max <= N)"
        )
    if not sh["n_min"] <= sh["window_n_min"] < sh["n_max"]:
        out.append(
            f"config key 'shannon.window_n_min': {sh['window_n_min']} outside "
            f"[n_min, n_max) = [{sh['n_min']}, {sh['n_max']}) (rule: n_min <= window_n_min "
            "< n_max)"
        )
    if not sh["window_n_min"] < sh["s_n"] <= sh["n_max"]:
        out.append(
            f"config key 'shannon.s_n': {sh['s_n']} outside (window_n_min, n_max] = "
            f"({sh['window_n_min']}, {sh['n_max']}] (rule: window_n_min < s_n <= n_max)"
        )
    a, b = sh["s_window"]
    if not sh["window_n_min"] < a <= b <= sh["n_max"]:
        out.append(
            f"config key 'shannon.s_window': [{a}, {b}] outside (window_n_min, n_max] = "
            f"({sh['window_n_min']}, {sh['n_max']}] (rule: window_n_min < a <= b <= n_max)"
        )
    return out


def _rule_unique_state_points(config: dict) -> list[str]:
    """Two sweep values that print alike would share one state-point folder."""
    sw = config["sweep"]
    ids: dict[str, tuple] = {}
    combos = itertools.chain.from_iterable(
        itertools.product(p["mu"], p["Gamma"], p["phi_i"], p["seeds"]) for p in [sw, *sw["extra"]]
    )
    for raw in combos:
        combo = (float(raw[0]), float(raw[1]), float(raw[2]), int(raw[3]))
        sp_id = state_point_id(*combo[:3], 1, combo[3])
        if sp_id in ids and ids[sp_id] != combo:
            return [
                f"config key 'sweep': {ids[sp_id]} and {combo} (mu, Gamma, phi_i, seed) give "
                f"the same state-point id {sp_id!r} (rule: unique state points)"
            ]
        ids[sp_id] = combo
    return []


def resolve_program(command: str) -> list[str]:
    """``command`` split into words; a bare program name (``lmp``, ``mpiexec``) is taken from
    the folder of this Python's console scripts when it is there (the lammps and mpich wheels
    install them beside ``python``), so a virtual environment need not be activated."""
    words = shlex.split(command)
    if words:
        beside = Path(sys.executable).parent / words[0]
        if len(words[0].split("/")) == 1 and beside.is_file():
            words[0] = str(beside)
    return words


def _program_error(key: str, command: str) -> list[str]:
    try:
        words = resolve_program(command)
    except ValueError as err:
        return [f"config key '{key}': cannot split {command!r} ({err}) (rule: program)"]
    if not words:
        return [f"config key '{key}': empty command (rule: program)"]
    exe = words[0]
    found = shutil.which(exe) if "/" not in exe else (exe if os.access(exe, os.X_OK) else None)
    if found is None or not os.path.isfile(found):
        return [
            f"config key '{key}': program {exe!r} not found or not executable (on PATH or "
            f"beside {sys.executable}) (rule: program)"
        ]
    return []


def check_programs(config: dict) -> dict:
    """lammps.executable (and lammps.mpiexec when mpi_ranks > 1) exist and are executable;
    ``ConfigError`` naming the key otherwise. Run where the jobs start, before the first one
    (the ``onstart`` of workflow/rules/packings.smk), not in a dry run: a cluster campaign's
    ``srun`` need not exist where its plan is checked."""
    lmp = config["lammps"]
    lines = _program_error("lammps.executable", lmp["executable"])
    if lmp["mpi_ranks"] > 1:
        lines += _program_error("lammps.mpiexec", lmp["mpiexec"])
    if lines:
        raise ConfigError("invalid campaign config:\n  " + "\n  ".join(lines))
    return config


#: The densest gas at rest that ``jam.in`` can free of overlaps (it fails at 0.62).
PHI_I_MAX_REST = 0.6


def _rule_rest_gas_phi_i(config: dict) -> list[str]:
    """The gas at rest (random points freed of overlaps) is built up to phi_i = 0.6 only."""
    if config["protocol"]["gas"] != "rest":
        return []
    phi_i = {sp["phi_i"] for sp in state_points(config).values()}
    too_dense = sorted(p for p in phi_i if p > PHI_I_MAX_REST)
    if too_dense:
        return [
            f"config key 'sweep.phi_i': {', '.join(f'{p:g}' for p in too_dense)} above "
            f"{PHI_I_MAX_REST} with protocol.gas = rest, whose random points cannot be freed "
            f"of overlaps there (rule: phi_i <= {PHI_I_MAX_REST:g} for the gas at rest)"
        ]
    return []


def _rule_results_dir_writable(config: dict) -> list[str]:
    """results_dir (or the nearest folder above it that exists) must be writable."""
    path = Path(config["results_dir"]).absolute()
    probe = path
    while not probe.exists() and probe != probe.parent:
        probe = probe.parent
    if not (probe.is_dir() and os.access(probe, os.W_OK | os.X_OK)):
        return [
            f"config key 'results_dir': {str(probe)!r} is not a writable folder (rule: writable)"
        ]
    return []


def _rule_fluctuation_window(config: dict) -> list[str]:
    fl, n = config["fluctuations"], config["sweep"]["N"]
    n_max = int(fl["n_max_fraction"] * n)
    if n_max < fl["n_lo"] + 2:
        return [
            f"config key 'fluctuations.n_lo': {fl['n_lo']} leaves no fit window below "
            f"n_max = floor(n_max_fraction N) = {n_max} (rule: n_lo + 2 <= n_max)"
        ]
    return []


def same_Gamma(a: float, b: float) -> bool:
    """Two compression rates are one (an entry of ``protocol.timestep_by_Gamma``, a measured
    unit cost) when equal to 1e-12 relative."""
    return math.isclose(a, b, rel_tol=1e-12)


def _rule_timestep_by_Gamma(config: dict) -> list[str]:
    keys = [(e["Gamma"], e["mu_min"]) for e in config["protocol"]["timestep_by_Gamma"]]
    dup = sorted({(g, m) for g, m in keys if sum(same_Gamma(g, h) and m == n for h, n in keys) > 1})
    if dup:
        given = ", ".join(f"Gamma {g:g} with mu_min {m:g}" for g, m in dup)
        return [
            f"config key 'protocol.timestep_by_Gamma': {given} given more than once "
            "(rule: one timestep per Gamma and mu_min)"
        ]
    return []


#: Cross-key rules the JSON schema cannot express. Each takes the defaulted, schema-valid
#: config and returns error lines ``config key 'a.b': ... (rule: ...)`` (empty when fine).
#: This list is the one place such rules live; the steps never re-check a key.
CROSS_KEY_RULES = [
    _rule_printable_paths,
    _rule_p_window,
    _rule_fluctuation_window,
    _rule_meso_X_window,
    _rule_timestep_by_Gamma,
    _rule_finite,
    _rule_shannon_n_window,
    _rule_unique_state_points,
    _rule_results_dir_writable,
    _rule_rest_gas_phi_i,
]


def validate_config(config: dict, schema: dict | None = None) -> dict:
    """Validate ``config`` (modified in place: defaults filled) and return it.

    Raises ``ConfigError`` listing every violation as ``key: message (rule: keyword)``.
    """
    schema = load_schema() if schema is None else schema
    check_config_size(config)
    lines = _sweep_size_errors(config, schema)
    if lines:
        raise ConfigError("invalid campaign config:\n  " + "\n  ".join(lines))
    validator = _with_defaults(jsonschema.Draft202012Validator)(schema)
    errors = sorted(validator.iter_errors(config), key=lambda e: list(e.absolute_path))
    for err in errors:
        if err.validator == "additionalProperties":
            lines.append(f"config key '{_key_path(err)}': {_error_text(err)} (rule: unknown key)")
        else:
            value = short_repr(err.validator_value, 80)
            lines.append(
                f"config key '{_key_path(err)}': {_error_text(err)} (rule: {err.validator}"
                f"{' ' + value if err.validator != 'type' else ''}"
                f"{' = ' + value if err.validator == 'type' else ''})"
            )
    if not lines:
        for rule in CROSS_KEY_RULES:
            lines.extend(rule(config))
    if lines:
        raise ConfigError("invalid campaign config:\n  " + "\n  ".join(lines))
    return config


def _fmt(value: float) -> str:
    """``%g`` when it round-trips (the usual short ids), else the shortest exact repr, so
    that two different values never share an id (``1`` and ``1.0000001``)."""
    if math.isinf(value):
        return "inf"
    short = f"{value:g}"
    return short if float(short) == value else repr(float(value))


def state_point_id(mu: float, Gamma: float, phi_i: float, N: int, seed: int) -> str:
    """Folder name that states the parameters of a state point."""
    return f"mu{_fmt(mu)}_Gamma{_fmt(Gamma)}_phii{_fmt(phi_i)}_N{int(N)}_seed{int(seed)}"


def state_points(config: dict) -> dict[str, dict[str, Any]]:
    """All state points of the sweep, ``{id: {mu, Gamma, phi_i, N, seed}}``, in sweep order.

    The product mu x Gamma x phi_i x seeds, then each product of ``sweep.extra`` (same N);
    a state point that two products share appears once.
    """
    sw = config["sweep"]
    out = {}
    for part in [sw, *sw.get("extra", [])]:
        for mu, gamma, phi_i, seed in itertools.product(
            part["mu"], part["Gamma"], part["phi_i"], part["seeds"]
        ):
            sp = {"mu": float(mu), "Gamma": float(gamma), "phi_i": float(phi_i)}
            sp |= {"N": int(sw["N"]), "seed": int(seed)}
            out.setdefault(state_point_id(**sp), sp)
    return out


def state_points_stamp(results_dir, ids) -> Path:
    """``{results_dir}/campaign/state_points.txt``: the campaign's state-point ids, sorted, one
    per line; an input of every rule that tabulates all state points (packings_table,
    fluctuation_tables, kgamma, shannon_tables).

    Snakemake learns that the set of a finished job's inputs changed only from its metadata,
    kept in ``.snakemake/`` of the checkout. A fresh checkout has none, so after an edit of
    the sweep it would find those tables up to date and never make the new packings
    (Snakemake's rule since 7.7: a missing input alone does not rerun a job whose outputs
    exist; docs/reliability.md cites the upstream reports). The stamp is rewritten only when the set
    changes, and then dated now, so those rules rerun by date and their missing inputs are
    made; written the first time, it is dated ``STAMP_EPOCH`` (there is nothing to compare
    with). Called when the workflow is parsed, dry runs included.
    """
    stamp = Path(results_dir) / "campaign" / "state_points.txt"
    text = "".join(f"{sp}\n" for sp in sorted(ids))
    replaces_a_list = stamp.is_file()
    write_stamp(stamp, text, lambda: replaces_a_list)
    return stamp


def lammps_xmu(mu: float) -> float:
    """Friction handed to LAMMPS: mu itself, or LAMMPS' cap 1e4 for mu = inf."""
    if mu < 0 or math.isnan(mu):
        raise ConfigError(f"sweep.mu: friction must be >= 0, got {mu}")
    return LAMMPS_XMU_MAX if mu > LAMMPS_XMU_MAX else float(mu)


def timestep(protocol: dict, Gamma: float, mu: float) -> float:
    """MD timestep in t0 of a packing at rate Gamma and friction mu: of the
    ``protocol.timestep_by_Gamma`` entries for that Gamma (``same_Gamma``) with
    ``mu >= mu_min``, the one with the largest ``mu_min``; else ``protocol.timestep``."""
    match = [
        e
        for e in protocol["timestep_by_Gamma"]
        if same_Gamma(e["Gamma"], Gamma) and mu >= e["mu_min"]
    ]
    if not match:
        return float(protocol["timestep"])
    return float(max(match, key=lambda e: e["mu_min"])["timestep"])


def fluid_times(protocol: dict, phi_i: float) -> dict[str, float]:
    """The fluid gas's times at phi_i, as the deck's ``-var`` values (units of d / fluid_speed).

    At or below ``fluid_phi_start`` the fluid is made at phi_i and sampled over
    ``fluid_sample_time``; there is no compression, so ``fluid_compress_time`` is not
    passed. Above it (the same test as ``lammps_inputs/gas_fluid.in``), the deck's
    compression lasts ``fluid_compress_time`` and its stretch at phi_i
    ``fluid_dense_sample_time``, passed as ``fluid_sample_time``.
    """
    if phi_i > protocol["fluid_phi_start"]:
        return {
            "fluid_compress_time": protocol["fluid_compress_time"],
            "fluid_sample_time": protocol["fluid_dense_sample_time"],
        }
    return {"fluid_sample_time": protocol["fluid_sample_time"]}


def packing_params(config: dict, sp: dict[str, Any]) -> dict[str, Any]:
    """Everything that determines one packing: the ``params:`` of the ``packing`` rule.

    Keys are the index variables of ``lammps_inputs/jam.in``, so a change to any of them
    reruns exactly the packings it affects.
    """
    mat, proto, jam = config["material"], config["protocol"], config["jamming"]
    deck = {
        "N": sp["N"],
        "phi_i": sp["phi_i"],
        "seed": sp["seed"],
        "mu": lammps_xmu(sp["mu"]),
        "Gamma": sp["Gamma"],
        "gas_speed": proto["gas_speed"],
        "d": mat["diameter"],
        "G": mat["shear_modulus"],
        "nu": mat["poisson_ratio"],
        "rho": mat["density"],
        "e_rest": mat["restitution"],
        "dt_t0": timestep(proto, sp["Gamma"], sp["mu"]),
        "skin_d": proto["neighbor_skin"],
        "gas_dt_t0": proto["gas_timestep"],
        "gas_skin_d": proto["gas_neighbor_skin"],
        "strain_step": proto["strain_step"],
        "relax_steps": proto["relax_steps"],
        "relax_damp": proto["relax_damping_time"],
        "check_every": proto["check_every"],
        "check_strain": proto["check_strain"],
        "checkpoint_every": proto["checkpoint_every"],
        "p_min": jam["p_min"],
        "p_max": jam["p_max"],
        "p_dyn": jam["p_dynamic"],
        "ke_tol": jam["ke_tol"],
        "f_tol": jam["f_tol"],
        "max_refine": jam["max_refinements"],
        "max_steps": jam["max_steps"],
    }
    # The gas (lammps_inputs/gas_*.in) is always passed: the deck's own index default is
    # the schema's (fluid), so leaving it out for gas = rest ran the fluid. The fluid keys
    # go only to the packings they act on.
    deck["gas"] = proto["gas"]
    if proto["gas"] != "rest":
        for key in ("fluid_speed", "fluid_time", "fluid_phi_start", "gas_snapshots"):
            deck[key] = proto[key]
        deck |= fluid_times(proto, sp["phi_i"])
    if proto["gas"] == "agitated":
        deck["agitate_speed"] = proto["agitate_speed"]
        deck["agitate_damp"] = proto["agitate_damping_time"]
    # The loose-end knobs of the compression (config section compression) go only to the
    # packings they act on: off (0), the command line is the one without them.
    knobs = config.get("compression", {})
    for key, var in (
        ("drag_collision_times", "compress_drag"),
        ("ke_cap", "ke_cap"),
        ("friction_phi", "friction_phi"),
    ):
        if knobs.get(key, 0):
            deck[var] = knobs[key]
    # The contact and rattler criteria are not here: rule characterise applies them, so
    # that changing them never reruns LAMMPS.
    return {"state_point": dict(sp), "deck": deck}


#: The -var keys of lammps_inputs/gas.in among packing_params' deck: what makes the gas.
GAS_KEYS = (
    *("N", "phi_i", "seed", "gas", "gas_speed", "d", "G", "nu", "rho", "gas_dt_t0"),
    *("gas_skin_d", "fluid_speed", "fluid_time", "fluid_phi_start", "gas_snapshots"),
    *("fluid_compress_time", "fluid_sample_time"),
)


def gas_params(config: dict, sp: dict[str, Any]) -> dict[str, Any]:
    """What makes the initial gas of a state point: the ``params:`` of the ``gas`` rule.

    The subset ``GAS_KEYS`` of ``packing_params``' deck (N, phi_i, seed, the gas keys, the
    material, the gas's own timestep and skin), with ``gas = agitated`` written ``fluid``
    (the agitated protocol starts from the fluid; its thermostat acts in the compression),
    so that every (mu, Gamma) of one (N, phi_i, seed) shares one gas.
    """
    deck = packing_params(config, sp)["deck"]
    out = {k: deck[k] for k in GAS_KEYS if k in deck}
    if out["gas"] == "agitated":
        out["gas"] = "fluid"
    return {"gas": out}


def gas_id(config: dict, sp: dict[str, Any]) -> str:
    """Folder name of a state point's gas, e.g. ``fluid_phii0.4_N2000_seed1``."""
    gas = gas_params(config, sp)["gas"]
    return f"{gas['gas']}_phii{_fmt(sp['phi_i'])}_N{int(sp['N'])}_seed{int(sp['seed'])}"
