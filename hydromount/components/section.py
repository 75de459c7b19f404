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
    lo_open : bool
        Whether ``lo`` itself is excluded.
    is_list : bool
        Whether the key holds a non-empty list of numbers (each checked against ``lo`` and
        the plausible range) rather than one number.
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
    is_list: bool = False

    def __post_init__(self) -> None:
        if self.fit not in FIT_KINDS:
            raise ValueError(f"field {self.key!r}: fit must be one of {FIT_KINDS}")

    def plausible_text(self) -> str:
        lo, hi = self.plausible
        return f"[{lo:g}, {hi:g}] {self.unit}".strip()

    def holds(self, value) -> bool:
        """Whether ``value`` (in the file's unit; every item of a list) lies in the plausible
        range."""
        lo, hi = self.plausible
        items = value if self.is_list else (value,)
        return all(math.isfinite(v) and lo <= v <= hi for v in items)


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
    within : str or None
        The table its keys are written in when that is another section's (the Maxwell
        branches' keys sit in ``[rubber]``): the section is then present when any of its keys
        is, and then needs all of them.  None: its own table at ``path``.
    check : callable(values) -> (str, str) or None, optional
        What the keys must meet together (e.g. lists of matching lengths): the key and the
        message of the first violation, or None.
    """

    path: str
    fields: tuple[Field, ...]
    title: str
    class_name: str
    module: str
    within: str | None = None
    check: Any = None

    @property
    def table(self) -> str:
        """The dotted path of the table its keys are written in."""
        return self.within or self.path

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
        s = Section(d, self.table if prefix is None else prefix, file)
        values = {f.key: _read(s, f) for f in self.fields}
        s.done()
        out = self.values(**values)
        bad = None if self.check is None else self.check(out)
        if bad is not None:
            raise s.error(*bad)
        return out

    def split(self, d: Any) -> tuple[Any, Any]:
        """A table of :attr:`within` split into its own keys and this section's: (the rest,
        this section's keys or None when the table has none of them)."""
        if not isinstance(d, dict) or not any(k in d for k in self.keys):
            return d, None
        return ({k: v for k, v in d.items() if k not in self.keys},
                {k: v for k, v in d.items() if k in self.keys})  # fmt: skip

    def implausible(self, values) -> list[tuple[Field, float]]:
        """The keys whose value lies outside its plausible range, with the value."""
        return [(f, getattr(values, f.key)) for f in self.fields
                if not f.holds(getattr(values, f.key))]  # fmt: skip

    def markdown(self) -> str:
        """The section's key table (docs/formats.md)."""
        lines = [
            f"| `[{self.table}]` key | symbol | what | plausible | why |",
            "|---|---|---|---|---|",
        ]
        for f in self.fields:
            lines.append(f"| `{f.key}` | {f.symbol} | {f.doc} | {f.plausible_text()} "
                         f"| {f.why} |")  # fmt: skip
        return "\n".join(lines)


_CLASSES: dict[tuple[str, str], type] = {}


def _read(s: Section, f: Field):
    """One key's value: a number, or a tuple of numbers for a list, each at least ``lo``."""
    if not f.is_list:
        return s.number(f.key, lo=f.lo, lo_open=f.lo_open)
    values = s.numbers(f.key)
    for i, v in enumerate(values):
        if f.lo is not None and (v < f.lo or (f.lo_open and v == f.lo)):
            rel = ">" if f.lo_open else ">="
            raise s.error(f.key, f"item {i} is {v:g}: expected {rel} {f.lo:g}")
    return tuple(values)


def _values_class(section: ParamSection) -> type:
    """A frozen dataclass with the section's keys, its SI properties and ``to_dict``."""

    def to_dict(self) -> dict:
        return {f.key: list(v) if f.is_list else v
                for f in section.fields for v in (getattr(self, f.key),)}  # fmt: skip

    def si(f: Field):
        def get(self):
            value = getattr(self, f.key)
            if f.is_list:
                return tuple(v * f.si_factor for v in value)
            return value * f.si_factor

        get.__doc__ = f"{f.symbol} in SI ({f.doc})."
        return property(get)

    namespace: dict[str, Any] = {"to_dict": to_dict, "section": section}
    for f in section.fields:
        if f.si_name != f.key:
            namespace[f.si_name] = si(f)
    cls = make_dataclass(section.class_name,
                         [(f.key, tuple if f.is_list else float) for f in section.fields],
                         frozen=True, namespace=namespace)  # fmt: skip
    cls.__doc__ = (
        section.title
        + "\n\nAttributes\n----------\n"
        + "\n".join(
            f"{f.key} : {'tuple of float' if f.is_list else 'float'}\n    {f.symbol}, {f.doc} "
            f"[{f.unit or '-'}]."
            for f in section.fields
        )
    )
    cls.__module__ = section.module  # pickled by reference: the module's name for the class
    cls.__qualname__ = section.class_name
    return cls
