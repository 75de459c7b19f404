"""The model specification: what a component declares, and the bus it is coupled through.

The model is the set of components a parameter set asks for (:mod:`.components`): the chamber
laws, the inertia track, the rubber and the optional decoupler and gas model.  Each component
is a :class:`Component` that declares, in its own module,

- its **states** (name, unit, scale), the **signals** whose first harmonic the cycle
  integrates, its **rates** (dissipation rates, ``losses``, and rates whose cycle mean is an
  output, ``means``);
- its **slots**: named entries of the kernel's integer table ``ic`` (the slot of a state, the
  offset of a float section, the place of a rate, a count), which the layout fills and the
  component's kernel functions read as ``ic[SLOT]`` (module constants from
  :meth:`Component.slot`, allocated once, in the order the components are declared);
- its **phases**: the kernel functions the generated right-hand side
  (:mod:`hydromount.simulate.rhs`) calls, by the phase of the data flow they take part in
  (volumes, the chamber laws, rows, force).

The framework reads these declarations and names no component:
:func:`hydromount.simulate.assemble.layout` lays a model out, :mod:`hydromount.simulate.rhs`
writes its right-hand side, :mod:`hydromount.simulate.jit` compiles it.

The float table ``c`` starts with the quantities every component may read (``HEAD``: the
piston area, the rubber's k_r and b_r at the excitation frequency, p_atm, the static state),
followed by the components' sections.  Scratch rows of the Jacobian matrix ``J`` (shape
``(S + N_ROWS_EXTRA, S + 2)``; the columns are the states, then the inputs x and ẋ): ``R_F``
∂F_T, ``R_P1`` ∂p1, ``R_P2`` ∂p2, ``R_V1`` ∂V1, ``R_V2`` ∂V2, each counted from S.  The
signals written per evaluation (``sig``): ``SIG_P1``, ``SIG_P2``, ``SIG_V1``, ``SIG_V2``,
``SIG_F``, then the rates.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

__all__ = [
    "DOMAINS",
    "Component",
    "Output",
    "Slot",
    "State",
    "slot_count",
]

# ---- the framework's entries of the integer table ic: its sizes, then where the table of the
# harmonic signals' slots starts; the components' slots follow (allocated by name)
FRAMEWORK_SLOTS = ("states", "harmonic_signals", "rates", "harmonic_table")
IC_S, IC_NH, IC_NL, IC_HTAB = range(len(FRAMEWORK_SLOTS))

# ---- the head of the float table c: the quantities every component may read
HEAD = ("piston_area_m2", "k_r_N_m", "b_r_N_s_m", "p_atm_pa", "p_bar_pa", "V1_bar_m3",
        "V2_bar_m3", "air_m3")  # fmt: skip
C_AP, C_KR, C_BR, C_PATM, C_PBAR, C_V1B, C_V2B, C_AIR = range(len(HEAD))
C_HEAD = len(HEAD)

# ---- the signals of one evaluation, then the rates
SIGNALS = ("p1", "p2", "V1", "V2", "F_T")
SIG_P1, SIG_P2, SIG_V1, SIG_V2, SIG_F = range(len(SIGNALS))
SIG_HEAD = len(SIGNALS)

# ---- scratch rows of J, counted from S
ROWS = ("F_T", "p1", "p2", "V1", "V2")
R_F, R_P1, R_P2, R_V1, R_V2 = range(len(ROWS))
N_ROWS_EXTRA = len(ROWS)

#: Where a model is solved: the periodic solver's frequency domain, a drive's time domain.
DOMAINS = ("frequency", "time")

#: Every component slot declared so far: (component, slot) → its entry of ``ic``.
_ALLOCATED: dict[tuple[str, str], int] = {}


@dataclass(frozen=True)
class State:
    """One state of the model.

    ``scale(X, omega, system)`` gives its natural size per lane (the periodicity residual and
    the absolute tolerances are measured in it): A_p X for a volume, A_p X ω for a flow.
    """

    name: str
    unit: str
    scale: Callable


@dataclass(frozen=True)
class Slot:
    """A named entry of the integer table ``ic`` that a component's kernel functions read.

    ``kind`` says what the layout writes there:

    - ``"state"``: the slot of the state named ``ref`` (the first of several, e.g. ``q_i1``);
    - ``"section"``: the offset in ``c`` of the float section ``ref`` that ``pack`` returns;
    - ``"rate"``: the place of the rate ``ref`` among the model's rates;
    - ``"count"``: ``ref(params)``, a size (e.g. the number of track paths).
    """

    name: str
    kind: str
    ref: str | Callable

    def __post_init__(self) -> None:
        if self.kind not in ("state", "section", "rate", "count"):
            raise ValueError(f"slot {self.name!r}: unknown kind {self.kind!r}")


@dataclass(frozen=True)
class Output:
    """An output a component declares: a column of the files, a value of the results.

    ``kind`` says what it is and what ``ref`` names:

    - ``"cycle"``: a signal over the steady cycle (a time-history column, an FMU output);
      ``ref(states, system)`` gives it in SI from the sampled states by name (arrays, or
      scalars inside the FMU) and the model's :class:`~hydromount.simulate.model.System`;
    - ``"amplitude"``: the first-harmonic amplitude of the harmonic signal ``ref`` (a sweep
      column, a steady state's value);
    - ``"mean"``: the cycle mean of the rate ``ref`` (one of the component's ``means``).

    Attributes
    ----------
    name : str
        The column's name in the files (``x_d``, ``X_d``, ``gas``, ``gas_mean``).
    kind : str
    ref : str or callable
    quantity : str
        Its quantity, for the files' unit conversion (``length``, ``volume``).
    unit : str
        The unit the files write it in (``mm``, ``cc``).
    si_unit : str
        Its SI unit (``m``, ``m^3``).
    doc : str
        What it is, one line (the docs, the FMU's description).
    fmu_name : str or None
        The FMU output's name (a ``cycle`` output; None: not an FMU output).
    """

    name: str
    kind: str
    ref: str | Callable
    quantity: str
    unit: str
    si_unit: str
    doc: str
    fmu_name: str | None = None

    def __post_init__(self) -> None:
        if self.kind not in ("cycle", "amplitude", "mean"):
            raise ValueError(f"output {self.name!r}: unknown kind {self.kind!r}")


@dataclass(frozen=True)
class Component:
    """A part of the model and what it declares (its kernel functions live in its module).

    Attributes
    ----------
    name : str
    states : callable(params) -> tuple of State
        The states it adds, in order.
    signals : callable(params) -> tuple of str
        States whose first harmonic and largest magnitude the cycle integrates (q_j, x_d).
    losses : tuple of str
        Its dissipation rates [W] (integrated over the cycle: the energy balance).
    means : tuple of str
        Rates that are not losses, integrated for their cycle mean (the gas model's free air).
    slots : tuple of Slot
        Its entries of ``ic`` (read by its kernel functions through :meth:`slot`).
    pack : callable(params, system) -> dict of str to numpy.ndarray, optional
        Its float sections (SI), by the name its ``section`` slots give.
    phases : tuple of (str, callable)
        Its kernel functions by phase of the right-hand side (:mod:`hydromount.simulate.rhs`
        lists the phases and the arguments each receives).
    optional : bool
        Whether a parameter set may lack it (the compiled kernel is specialized for each
        combination of optional components).
    active : callable(params) -> bool
        Whether a parameter set has it.
    order : float
        Its place among the components (the order of the states and of each phase's calls):
        the track 10, the chambers 20, the rubber 30, the decoupler 40, the gas model 50.
    outputs : tuple of Output
        Its outputs beyond the base model's (the files' columns, the results' values).
    describes : str
        How the files' ``# model:`` line names it (``with a decoupler``), for an optional
        component.
    domains : tuple of str
        Where it takes part: ``"frequency"`` (the periodic solver, the maps) and ``"time"``
        (a drive x(t), the FMU).  The rubber's Maxwell branches are of the time domain only;
        the frequency domain keeps the rubber's table.
    head : callable(params) -> dict of str to float, optional
        Entries of the head of ``c`` (:data:`HEAD`, by name) that it sets where it is laid
        out (the Maxwell branches carry the rubber's frequency dependence: k_r is then their
        k_0 and b_r is 0).
    """

    name: str
    states: Callable = lambda params: ()
    signals: Callable = lambda params: ()
    losses: tuple[str, ...] = ()
    means: tuple[str, ...] = ()
    slots: tuple[Slot, ...] = ()
    pack: Callable | None = None
    phases: tuple[tuple[str, Callable], ...] = ()
    optional: bool = False
    active: Callable = lambda params: True
    order: float = 100.0
    outputs: tuple[Output, ...] = ()
    describes: str = ""
    domains: tuple[str, ...] = ("frequency", "time")
    head: Callable | None = None

    def __post_init__(self) -> None:
        for d in self.domains:
            if d not in DOMAINS:
                raise ValueError(f"component {self.name!r}: unknown domain {d!r} "
                                 f"(the domains are {', '.join(DOMAINS)})")  # fmt: skip
        for s in self.slots:
            _ALLOCATED.setdefault((self.name, s.name), len(FRAMEWORK_SLOTS) + len(_ALLOCATED))

    @property
    def rates(self) -> tuple[str, ...]:
        """Its integrated rates, losses first (their order among the model's rates)."""
        return (*self.losses, *self.means)

    def slot(self, name: str) -> int:
        """The entry of ``ic`` that holds the slot ``name`` (a constant for the kernel)."""
        try:
            return _ALLOCATED[(self.name, name)]
        except KeyError:
            raise KeyError(f"component {self.name!r} declares no slot {name!r}") from None


def slot_count() -> int:
    """Entries of ``ic`` before the harmonic table: the framework's and every declared slot."""
    return len(FRAMEWORK_SLOTS) + len(_ALLOCATED)
