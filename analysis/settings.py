"""One config section as one frozen settings object (pure core, no I/O).

A settings class is a frozen dataclass whose fields are the keys of one section of the
validated config (workflow/schemas/config.schema.yaml: the one home of every default,
bound and description). ``ConfigSection.from_config`` builds it from the section whole;
it keeps no defaults of its own, so a missing key is an error that names the section and
the key, and keys of the section that other rules read are ignored.
"""

from __future__ import annotations

from dataclasses import asdict, fields
from typing import Any, ClassVar


class ConfigSection:
    """Base of the settings dataclasses (``EOSSettings``, ``FluctuationSettings``,
    ``ShannonSettings``, ``HistogramSettings``)."""

    #: The config section's name (error messages).
    SECTION: ClassVar[str] = ""
    #: Lists become tuples (hashable settings, as ShannonSettings needs).
    LISTS_AS_TUPLES: ClassVar[bool] = False

    @classmethod
    def from_config(cls, section):
        """From the config section ``section`` (a mapping), whole; an instance passes
        through. Raises ``KeyError`` naming the section and its missing keys."""
        if isinstance(section, cls):
            return section
        names = [f.name for f in fields(cls)]
        missing = [k for k in names if k not in section]
        if missing:
            raise KeyError(f"{cls.SECTION}: missing config keys {missing}")
        convert = (
            (lambda v: tuple(v) if isinstance(v, list) else v)
            if cls.LISTS_AS_TUPLES
            else (lambda v: v)
        )
        return cls(**{k: convert(section[k]) for k in names})

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)
