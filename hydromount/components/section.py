"""A component's parameter section, declared once: its keys with unit, SI factor, bounds,
plausible range and reason, fit bounds and doc line.

A component module declares its section as a :class:`ParamSection` of :class:`Field` s.  From
that one declaration come

- the section's value class (:attr:`ParamSection.values`: a frozen dataclass with one
  attribute per key in the file's unit, and one property per key in SI named by
  :attr:`Field.si_name`), its reader (:meth:`ParamSection.read`: every error names the dotted
  key and the file) and ``to_dict``;
- the plausibility check of a parameter file (:meth:`ParamSection.implausible`, which
  :func:`hydromount.plausibility.check_params` runs for every declared section);
- the default bounds of ``fit dynamic`` (:attr:`Field.fit`, read by
  :func:`hydromount.identify.dynamic.names.default_bounds`);
- the key table of docs/formats.md (:meth:`ParamSection.markdown`; a test holds the document
  to it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, make_dataclass
from typing import Any

from .._tables import Section

__all__ = ["FIT_KINDS", "Field", "ParamSection"]

#: What a dynamic fit may do with a key by default: ``positive`` (down to a fraction of its
#: start value), ``non-negative`` (down to 0), ``free`` (unbounded).
FIT_KINDS = ("positive", "non-negative", "free")


@dataclass(frozen=True)
class Field:
    """One key of a parameter section.

    Attributes
    ----------
    key : str
        The key in the file, its unit as its suffix (``area_cm2``).
    symbol : str
        The quantity's symbol in the docs (``A_d``).
    unit : str
        The unit the file holds it in (``cm^2``; ``""`` for a pure number).
    si_name : str
        The name of its SI value on the section's values (``area_m2``; the key itself for a
        key already in SI).
    si_factor : float
        SI value = file value × ``si_factor``.
    lo : float or None
        The bound a file must meet (an error below it), in the file's unit; ``lo_open``
        excludes ``lo`` itself.
    plausible : (float, float)
        The range a real mount's value lies in, in the file's unit (outside it the file is
        refused as implausible, naming the key and ``why``).
    why : str
        The reason for the plausible range.
    fit : str
        The default bounds of a dynamic fit (:data:`FIT_KINDS`).
    doc : str
        What the key is, one line (the values class's docstring, the docs).
    """

    key: str
    symbol: str
    unit: str
    si_name: str
    si_factor: float
    lo: float | None
    plausible: tuple[float, float]
    why: str
    fit: str
    doc: str
    lo_open: bool = False

    def __post_init__(self) -> None:
        if self.fit not in FIT_KINDS:
            raise ValueError(f"field {self.key!r}: fit must be one of {FIT_KINDS}")

    def plausible_text(self) -> str:
        lo, hi = self.plausible
        return f"[{lo:g}, {hi:g}] {self.unit}".strip()

    def holds(self, value: float) -> bool:
        """Whether ``value`` (in the file's unit) lies in the plausible range."""
        lo, hi = self.plausible
        return math.isfinite(value) and lo <= value <= hi


@dataclass(frozen=True)
class ParamSection:
    """A parameter section: its dotted path in the file and its keys (all required).

    Attributes
    ----------
    path : str
        The section's dotted path (``decoupler``, ``upper_chamber.gas``).
    fields : tuple of Field
    title : str
        What the section describes (the values class's docstring).
    class_name : str
        The name of the values class.
    module : str
        The module that declares it (the values class is importable from there, so that it
        pickles: a study's workers receive parameter sets).
    """

    path: str
    fields: tuple[Field, ...]
    title: str
    class_name: str
    module: str

    @property
    def keys(self) -> tuple[str, ...]:
        return tuple(f.key for f in self.fields)

    def field(self, key: str) -> Field:
        for f in self.fields:
            if f.key == key:
                return f
        raise KeyError(f"[{self.path}] has no key {key!r}; its keys are {', '.join(self.keys)}")

    @property
    def values(self) -> type:
        """The section's frozen value class (made once)."""
        cls = _CLASSES.get((self.module, self.class_name))
        if cls is None:
            cls = _CLASSES[(self.module, self.class_name)] = _values_class(self)
        return cls

    def read(self, d: Any, file: str | None = None, prefix: str | None = None):
        """The section's values from a TOML table; every key required, none unknown.

        Raises
        ------
        InputError
            Naming the file and the dotted key: missing, unknown, not a finite number, below
            its bound.
        """
        s = Section(d, self.path if prefix is None else prefix, file)
        values = {f.key: s.number(f.key, lo=f.lo, lo_open=f.lo_open) for f in self.fields}
        s.done()
        return self.values(**values)

    def implausible(self, values) -> list[tuple[Field, float]]:
        """The keys whose value lies outside its plausible range, with the value."""
        return [(f, getattr(values, f.key)) for f in self.fields
                if not f.holds(getattr(values, f.key))]  # fmt: skip

    def markdown(self) -> str:
        """The section's key table (docs/formats.md)."""
        lines = [
            f"| `[{self.path}]` key | symbol | what | plausible | why |",
            "|---|---|---|---|---|",
        ]
        for f in self.fields:
            lines.append(f"| `{f.key}` | {f.symbol} | {f.doc} | {f.plausible_text()} "
                         f"| {f.why} |")  # fmt: skip
        return "\n".join(lines)


_CLASSES: dict[tuple[str, str], type] = {}


def _values_class(section: ParamSection) -> type:
    """A frozen dataclass with the section's keys, its SI properties and ``to_dict``."""

    def to_dict(self) -> dict:
        return {f.key: getattr(self, f.key) for f in section.fields}

    def si(f: Field):
        def get(self) -> float:
            return getattr(self, f.key) * f.si_factor

        get.__doc__ = f"{f.symbol} in SI ({f.doc})."
        return property(get)

    namespace: dict[str, Any] = {"to_dict": to_dict, "section": section}
    for f in section.fields:
        if f.si_name != f.key:
            namespace[f.si_name] = si(f)
    cls = make_dataclass(section.class_name, [(f.key, float) for f in section.fields],
                         frozen=True, namespace=namespace)  # fmt: skip
    cls.__doc__ = (
        section.title
        + "\n\nAttributes\n----------\n"
        + "\n".join(
            f"{f.key} : float\n    {f.symbol}, {f.doc} [{f.unit or '-'}]." for f in section.fields
        )
    )
    cls.__module__ = section.module  # pickled by reference: the module's name for the class
    cls.__qualname__ = section.class_name
    return cls
