"""Export a parameter set to a vehicle model: K(ω, X) tables and an FMI co-simulation unit.

- :func:`stiffness_table` — K, φ_K, K′, K″ on a frequency × amplitude grid, a ``sweep`` CSV
  that ``hydromount compare`` reads back as a spectrum (:mod:`.table`);
- :func:`write_fmu` — an FMI 2.0 co-simulation FMU of the nonlinear time-domain model, input
  ``x`` [m], outputs ``F_T`` [N] and ``p1`` [Pa] (:mod:`.fmu`, :mod:`.slave`);
- :class:`TimeStepper` — the time-domain model for an arbitrary stroke x(t), the FMU's one
  seam to :mod:`hydromount.simulate` (:mod:`.stepper`).

See ``docs/export.md``.
"""

from .stepper import TimeStepper
from .table import DEFINITIONS, TableResult, stiffness_table

__all__ = ["DEFINITIONS", "TableResult", "TimeStepper", "stiffness_table", "write_fmu"]


def write_fmu(*args, **kwargs):
    """Write the co-simulation FMU of a parameter set (:func:`hydromount.export.fmu.write_fmu`)."""
    from .fmu import write_fmu as _write_fmu

    return _write_fmu(*args, **kwargs)
