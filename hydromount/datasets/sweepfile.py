"""The ``sweep`` format: K, φ_K and the track flows over frequency and amplitude.

The simulator writes every column; a measured spectrum needs only ``frequency [Hz]``,
``amplitude [mm]``, ``K [N/mm]`` and ``phi_K [deg]`` (any pint unit of the right kind is read).
Inside, values are SI: frequency [Hz], amplitude [m], K [N/m], angles [rad], F_T0 [N],
Q_i1, Q_i2 = |q̂_i| / |ẋ̂| [m^2] (Eqs. 35–36), p1_min, p1_max absolute [Pa], and for a mount
with a decoupler X_d, the plate's first-harmonic amplitude [m], and for the gas model gas_mean,
the cycle's mean free air (normal volume) [m^3].
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import InputError, LeftOutRow
from ..plausibility import check_sweep
from .atomic import atomic_write
from .table import read_table
from .text import metadata_value
from .units import to_si

__all__ = ["SweepData", "read_sweep", "sweep_columns", "write_sweep"]

#: The base model's columns: (name, unit written, quantity), in the order of docs/formats.md
#: ("sweep").
_BASE_COLUMNS = (
    ("frequency", "Hz", "frequency"),
    ("amplitude", "mm", "length"),
    ("K", "N/mm", "stiffness"),
    ("phi_K", "deg", "angle"),
    ("F_T0", "N", "force"),
    ("Q_i1", "cm^2", "area"),
    ("phi_qi1", "deg", "angle"),
    ("Q_i2", "cm^2", "area"),
    ("phi_qi2", "deg", "angle"),
    ("p1_min", "kPa", "pressure"),
    ("p1_max", "kPa", "pressure"),
)


def sweep_columns() -> tuple[tuple[str, str, str, float], ...]:
    """Every sweep column: (name, unit written, quantity, scale from SI to the written unit).

    The base model's, then each component's declared sweep outputs (a first-harmonic amplitude
    or a cycle mean: the decoupler's ``X_d``, the gas model's ``gas_mean``) in the components'
    order; a file has the components' columns only where its model has them.
    """
    from ..components import components

    declared = [(o.name, o.unit, o.quantity) for c in components() for o in c.outputs
                if o.kind in ("amplitude", "mean")]  # fmt: skip
    return tuple((name, unit, quantity, 1.0 / to_si(1.0, unit, quantity))
                 for name, unit, quantity in (*_BASE_COLUMNS, *declared))  # fmt: skip


_REQUIRED = ("frequency", "amplitude", "K", "phi_K")


@dataclass
class SweepData:
    """A sweep table in SI: ``values[name]`` arrays for the names of :func:`sweep_columns`
    present."""

    values: dict[str, np.ndarray]
    metadata: dict[str, str] = field(default_factory=dict)
    path: str | None = None
    rows_left_out: list[LeftOutRow] = field(default_factory=list)

    def __len__(self) -> int:
        return len(self.values["frequency"])


def read_sweep(path: str | Path) -> SweepData:
    """Read a ``sweep`` CSV; rows with a bad cell in a present column are left out and reported."""
    table = read_table(path, "sweep")
    spec = {}
    for name, _unit, quantity, _scale in sweep_columns():
        col = table.require(name) if name in _REQUIRED else table.find(name)
        if col is not None:
            spec[name] = (col, quantity)
    values, lines, left = table.numeric(spec)
    for name in ("frequency", "amplitude"):  # a test point has f > 0 and X > 0
        bad = np.flatnonzero(~(values[name] > 0))
        if bad.size:
            i = int(bad[0])
            raise InputError(
                f"{values[name][i] * (1e3 if name == 'amplitude' else 1.0):g} "
                f"{'mm' if name == 'amplitude' else 'Hz'} is not positive ({bad.size} such rows)",
                file=table.path,
                row=int(lines[i]),
                column=spec[name][0].text,
            )
    check_sweep(values, lines, str(table.path))  # f, X, |K| a mount test can have
    status = table.text_column(table.find("status"))
    left = [  # a point the simulator flagged 'failed: …' has no K: say so, not "empty"
        LeftOutRow(r.row, f"status {status[r.row]}")
        if status.get(r.row, "").startswith("failed")
        else r
        for r in left
    ]
    if len(values["frequency"]) == 0:
        raise InputError(f"no usable rows ({len(left)} left out)", file=table.path)
    return SweepData(values, dict(table.metadata), table.path, left)


def write_sweep(
    path: str | Path,
    values: Mapping[str, np.ndarray],
    metadata: Mapping[str, str] | None = None,
    extra: Sequence[tuple[str, str, float, np.ndarray]] = (),
    status: Sequence[str] | None = None,
) -> Path:
    """Write SI sweep values (names of :func:`sweep_columns`; missing ones are left out) as CSV.

    ``extra`` appends more columns after DESIGN's, each ``(name, unit, SI → unit scale,
    SI values)``, e.g. the uncertainty band ``K_std [N/mm]``; read_sweep ignores them.
    ``status`` (one per row: ``ok``, ``not-converged``, ``failed: …``) is the last column; a
    NaN value (a failed point) is written as an empty cell.  A metadata value is written as
    one line (:func:`~hydromount.datasets.text.metadata_value`: a line break or another control
    character escaped, a value over 900 characters cut), so that the file reads back.  The
    file appears complete or not at all
    (:func:`~hydromount.datasets.atomic.atomic_write`).
    """
    p = Path(path)
    cols = [(n, u, s) for n, u, _q, s in sweep_columns() if n in values]
    arrays = [np.asarray(values[n], dtype=float) * s for n, _u, s in cols]
    for name, unit, scale, v in extra:
        cols.append((name, unit, scale))
        arrays.append(np.asarray(v, dtype=float) * scale)
    data = np.column_stack(arrays)
    header = [f"{n} [{u}]" for n, u, _s in cols]
    if status is not None:
        if len(status) != len(data):
            raise ValueError(f"{len(status)} status entries for {len(data)} rows")
        header.append("status")
    # never a file that read_sweep refuses: one line each, control characters escaped
    meta_lines = [
        f"# {metadata_value(k)}: {metadata_value(v)}" for k, v in (metadata or {}).items()
    ]
    with atomic_write(p) as fh:
        fh.write("# hydromount: sweep\n")
        for line in meta_lines:
            fh.write(line + "\n")
        fh.write(",".join(header) + "\n")
        for r, row in enumerate(data):
            cells = ["" if not np.isfinite(v) else f"{v:.10g}" for v in row]
            if status is not None:
                cells.append(_text_cell(str(status[r])))
            fh.write(",".join(cells) + "\n")
    return p


def _text_cell(text: str) -> str:
    """One CSV text cell: quoted when it holds a comma or a quote (csv module rules)."""
    text = " ".join(text.split())
    if any(c in text for c in ',"'):
        return '"' + text.replace('"', '""') + '"'
    return text
