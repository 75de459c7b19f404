"""A record's operating conditions: the mount is run at the preload the record was taken at.

A rig record says its static load (``# preload: -800 N``); a parameter file holds one
(``[operating] preload_N``). Scoring a record against the file's preload when the record was
taken at another compares two different static states, so ``compare``, ``report`` and
``fit dynamic`` run the mount at the record's preload and say so; a record without a preload
runs at the file's, and says that too (docs/scores.md, "Operating conditions").
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

from .params import EquilibriumOverride, MountParams

__all__ = ["RunConditions", "at_record_conditions"]

#: Two preloads within this relative difference are the same (a file's digits) [-].
SAME_PRELOAD_RTOL = 1e-9


@dataclass(frozen=True)
class RunConditions:
    """Where a record was run: its preload and where that value came from.

    Attributes
    ----------
    preload_N : float
        The static load the mount was run at (negative: compressive) [N].
    source : {"record", "params"}
        ``record``: the record's ``# preload:``; ``params``: the record gives none, the
        parameter file's ``operating.preload_N``.
    params_preload_N : float
        The parameter file's own preload [N].
    note : str
        One line saying so, for a summary or a report.
    """

    preload_N: float
    source: str
    params_preload_N: float
    note: str

    def to_dict(self) -> dict[str, Any]:
        """``{preload_N, preload_from, params_preload_N, note}`` (the ``--json`` object)."""
        return {
            "preload_N": self.preload_N,
            "preload_from": self.source,
            "params_preload_N": self.params_preload_N,
            "note": self.note,
        }


def at_record_conditions(params: MountParams, record: Any) -> tuple[MountParams, RunConditions]:
    """The parameter set at a record's preload, and what was done.

    Parameters
    ----------
    params : MountParams
        The mount as the parameter file holds it.
    record : TimeHistory or any object with ``preload_n``
        The record; ``preload_n`` is its ``# preload:`` [N] or None.

    Returns
    -------
    (MountParams, RunConditions)
        ``params`` itself when the record gives no preload or the file's; else a copy at the
        record's preload (an ``[equilibrium]`` override, which holds for the file's preload
        only, dropped so that the static state is solved at the record's).

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> from hydromount.datasets import builtin_params
    >>> p, c = at_record_conditions(builtin_params("kim-singh-1993-N"),
    ...                             SimpleNamespace(preload_n=-800.0))
    >>> p.operating.preload_N, c.source
    (-800.0, 'record')
    """
    own = float(params.operating.preload_N)
    rec = getattr(record, "preload_n", None)
    if rec is None:
        note = f"the record gives no preload: run at the parameter file's {own:g} N"
        return params, RunConditions(own, "params", own, note)
    rec = float(rec)
    if math.isclose(rec, own, rel_tol=SAME_PRELOAD_RTOL, abs_tol=0.0):
        return params, RunConditions(own, "record", own, f"run at the record's preload {rec:g} N")
    moved = params.with_values({"operating.preload_N": rec})
    note = f"run at the record's preload {rec:g} N (the parameter file's is {own:g} N)"
    if params.equilibrium.to_dict():
        moved = replace(moved, equilibrium=EquilibriumOverride())
        note += "; its [equilibrium] override, set for its own preload, left out"
    return moved, RunConditions(rec, "record", own, note)
