"""The FMI 2.0 co-simulation slave that runs inside a hydromount FMU (pythonfmu).

The FMU's ``resources/`` hold a two-line script that subclasses :class:`MountSlave` and the
parameter file ``params.toml``; the FMU's binary (pythonfmu's) starts Python, imports that
script and calls the slave.  So the importing tool needs a Python with hydromount installed
(see ``docs/export.md``).

Interface: input ``x`` [m] (stroke from the static equilibrium, up positive); outputs ``F_T``
[N] (Eq. 14, the dynamic force on the base about the preload) and ``p1`` [Pa] (absolute, Eq. 26),
and where the model has them the decoupler plate's travel ``x_d`` [m] and the gas model's free
air ``n`` [m^3] (:func:`~hydromount.export.stepper.outputs_of`);
every numeric entry of the parameter file as a parameter, named by its dotted path with list
indices in brackets (``track.paths[0].length_cm``, ``upper_chamber.covariance_kPa2[0,1]``: FMI
2.0 structured names, :func:`fmi_name`); ``rubber_frequency_Hz`` (kept for the FMUs that set
it; no effect: a rubber table is its Maxwell branches in the time domain) and
``input_extrapolation`` (order of the polynomial through the last inputs that carries x over a
step: 0 hold, 1 linear, 2 quadratic).
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real
from pythonfmu.enums import Fmi2Status

from .. import __version__
from ..datasets.paramfile import read_toml
from ..errors import DomainError
from ..params import MountParams
from .stepper import DEFAULT_RTOL, TimeStepper, outputs_of

__all__ = ["DEFAULT_EXTRAPOLATION", "PARAMS_FILE", "MountSlave", "fmi_name"]

#: The parameter file inside the FMU's resources.
PARAMS_FILE = "params.toml"
#: Order of the input extrapolation over a communication step (quadratic).
DEFAULT_EXTRAPOLATION = 2
#: A run of list indices in a dotted path (``.0.1`` of ``covariance_kPa2.0.1``).
_INDICES = re.compile(r"(?:\.\d+)+(?=\.|$)")


def fmi_name(dotted: str) -> str:
    """A parameter's FMI name: list indices of the dotted path in brackets (structured names).

    FMI 2.0's structured naming convention writes an element of a nested list with one pair
    of brackets and its indices separated by commas (``name[i,j]``; ``name[i][j]`` is not in
    the grammar, and ``fmpy.validation`` refuses it).  Indices count from 0, as in the dotted
    path.

    >>> fmi_name("track.paths.0.length_cm"), fmi_name("upper_chamber.coefficients_kPa.1")
    ('track.paths[0].length_cm', 'upper_chamber.coefficients_kPa[1]')
    >>> fmi_name("upper_chamber.covariance_kPa2.0.1")
    'upper_chamber.covariance_kPa2[0,1]'
    """
    return _INDICES.sub(lambda m: "[" + m.group(0)[1:].replace(".", ",") + "]", dotted)


def _poly_through(points: list[tuple[float, float]], t_ref: float) -> list[float]:
    """Coefficients (lowest first) in s = t − t_ref of the polynomial through 1–3 ``points``."""
    (t0, x0), rest = points[-1], points[:-1]
    s0 = t0 - t_ref
    if not rest:
        return [x0]
    x1, s1 = rest[-1][1], rest[-1][0] - t_ref
    d01 = (x0 - x1) / (s0 - s1)
    if len(rest) == 1:
        return [x0 - d01 * s0, d01]
    x2, s2 = rest[-2][1], rest[-2][0] - t_ref
    c2 = (d01 - (x1 - x2) / (s1 - s2)) / (s0 - s2)  # Newton's divided differences
    c1 = d01 - c2 * (s0 + s1)
    return [x0 - c1 * s0 - c2 * s0 * s0, c1, c2]


class MountSlave(Fmi2Slave):
    """The hydraulic mount as an FMI 2.0 co-simulation slave (subclassed in the FMU's script)."""

    author = "hydromount"
    description = (
        "Hydraulic engine mount with an inertia track (Kim & Singh's nonlinear lumped model, "
        "hydromount): input x [m] from the static equilibrium, up positive; outputs F_T [N] "
        "(dynamic transmitted force about the preload, Eq. 14) and p1 [Pa] (absolute); with a "
        "decoupler also x_d [m], with the gas model n [m^3]"
    )

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        resources = Path(self.resources) if self.resources else Path(".")
        self._base = MountParams.from_dict(read_toml(resources / PARAMS_FILE), file=PARAMS_FILE)
        self._paths = self._base.numeric_paths()
        self._values = {path: self._base.get(path) for path in self._paths}
        freqs = self._base.rubber.frequency_Hz
        self.rubber_frequency_Hz = float(freqs[0]) if freqs else 1.0
        self.input_extrapolation = DEFAULT_EXTRAPOLATION
        self.x = 0.0
        self._register()
        self._check_interface(resources)
        self._start(self._base, 0.0)

    # ---- the interface
    def _register(self) -> None:
        reg = self.register_variable
        reg(Real("x", causality=Fmi2Causality.input, variability=Fmi2Variability.continuous,
                 start=0.0, description="stroke from the static equilibrium, up positive [m]",
                 getter=lambda: self.x, setter=self._set_x))  # fmt: skip
        for out in outputs_of(self._base):  # F_T, p1, and x_d, n where the model has them
            reg(Real(out.name, causality=Fmi2Causality.output,
                     variability=Fmi2Variability.continuous, description=out.description,
                     getter=lambda name=out.name: self._outputs()[name]))  # fmt: skip
        for path in self._paths:
            reg(Real(fmi_name(path), causality=Fmi2Causality.parameter,
                     variability=Fmi2Variability.fixed, start=self._values[path],
                     description=f"parameter file entry {path}",
                     getter=lambda p=path: self._values[p],
                     setter=lambda v, p=path: self._values.__setitem__(p, float(v))))  # fmt: skip
        reg(Real("rubber_frequency_Hz", causality=Fmi2Causality.parameter,
                 variability=Fmi2Variability.fixed, start=self.rubber_frequency_Hz,
                 description="no effect (kept for FMUs that set it): a rubber table is its "
                 "Maxwell branches in the time domain [Hz]"))  # fmt: skip
        reg(Integer("input_extrapolation", causality=Fmi2Causality.parameter,
                    variability=Fmi2Variability.fixed, start=self.input_extrapolation,
                    description="order of the polynomial through the last inputs that carries "
                    "x over a step: 0 hold, 1 linear, 2 quadratic"))  # fmt: skip

    def _check_interface(self, resources: Path) -> None:
        """Inside an unpacked FMU: the variables must match its modelDescription.xml."""
        md = resources.parent / "modelDescription.xml"
        if not md.is_file():
            return  # at build time: there is no model description yet
        found = [sv.get("name") for sv in ET.parse(md).getroot().iter("ScalarVariable")]
        mine = [v.name for v in self.vars.values()]
        if found != mine:
            raise RuntimeError(
                f"this FMU was built by another hydromount version: its variables do not match "
                f"the ones hydromount {__version__} registers; rebuild it with "
                "'hydromount export PARAMS --format fmu'"
            )

    # ---- the model
    def _start(self, params: MountParams, t0: float, rtol: float = DEFAULT_RTOL) -> None:
        self._stepper = TimeStepper(params, rubber_frequency_hz=self.rubber_frequency_Hz, rtol=rtol)
        self._t = t0
        self._history: list[tuple[float, float]] = []  # (t, x) at past communication points
        self._x_out, self._xdot_out = self.x, 0.0
        self._cache: tuple | None = None  # (t, x, xdot) and the outputs there

    def setup_experiment(self, start_time, stop_time=None, tolerance=None):
        self._t0 = float(start_time)
        self._rtol = float(tolerance) if tolerance and 0 < tolerance < 1e-2 else DEFAULT_RTOL

    def exit_initialization_mode(self):
        if not 0 <= int(self.input_extrapolation) <= 2:
            raise ValueError(
                f"input_extrapolation must be 0, 1 or 2, got {self.input_extrapolation}"
            )
        changed = {p: v for p, v in self._values.items() if v != self._base.get(p)}
        params = self._base.with_values(changed) if changed else self._base
        self._start(params, getattr(self, "_t0", 0.0), getattr(self, "_rtol", DEFAULT_RTOL))
        self._set_x(self.x)

    def _set_x(self, value: float) -> None:
        self.x = float(value)
        self._x_out = self.x
        past = [p for p in self._history if p[0] < self._t]
        pts = past[-int(self.input_extrapolation) :] if self.input_extrapolation else []
        poly = _poly_through([*pts, (self._t, self.x)], self._t)
        self._xdot_out = float(poly[1]) if len(poly) > 1 else 0.0

    def do_step(self, current_time: float, step_size: float) -> bool:
        t, h = float(current_time), float(step_size)
        if self._history and t <= self._history[-1][0]:
            self._history.pop()  # the step was redone from the same time
        self._history.append((t, self.x))
        order = int(self.input_extrapolation)
        poly = _poly_through(self._history[-(order + 1) :], t)
        del self._history[:-2]
        try:
            self._stepper.step(h, poly)
        except DomainError as exc:  # the master is told why (fmi2Discard, the log says it)
            self.log(f"hydromount: {exc}", Fmi2Status.error)
            return False
        self._t = t + h
        self._x_out = sum(c * h**k for k, c in enumerate(poly))
        self._xdot_out = sum(k * c * h ** (k - 1) for k, c in enumerate(poly) if k)
        return True

    def _outputs(self) -> dict[str, float]:
        """The outputs at the current state, input and velocity estimate (once per point)."""
        key = (self._stepper.t, self._x_out, self._xdot_out)
        if self._cache is None or self._cache[0] != key:
            values = self._stepper.values(self._x_out, self._xdot_out)
            if not all(math.isfinite(v) for v in values.values()):
                values = dict.fromkeys(values, math.nan)
            self._cache = (key, values)
        return self._cache[1]
