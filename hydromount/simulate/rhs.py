"""The model's right-hand side, generated from the components' phases.

:func:`make_rhs` returns, for one combination of components (the layout's key), the scalar
function

    status = rhs(x, xd, y, c, ic, f, J, jac, sig)

that writes dy/dt into ``f``, the signals of :mod:`.spec` (p1, p2, V1, V2, F_T, the rates)
into ``sig`` and, when ``jac`` is true, the Jacobian into ``J``: rows 0..S−1 are ∂f/∂(y, x, ẋ),
the scratch rows below them ∂F_T, ∂p1, ∂p2, ∂V1, ∂V2.  ``status`` is 0, or 1 when V2 ≤ 0 (the
lower chamber law's domain).  The cycle integrator calls it at every stage; :mod:`.model`,
:mod:`.linear` and the tests wrap it.

Its body is straight-line code written from the components' declared phases (each
component's kernel functions, in the order of :func:`hydromount.components.components`), in
the order of the data flow.  The phases and the arguments each kernel function receives
(the shared bus):

``volumes``
    ``V1, V2 = fn(V1, V2, x, y, c, ic, J, jac, r_v1, r_v2, col_x)``: each component adds its
    volumes (and their gradients into rows ``r_v1``, ``r_v2``); the first starts from 0.
``upper_law``, ``lower_law``
    ``p1 = fn(V1, y, c, ic, J, jac, r_p1, r_v1, ncol)`` (and p2 from V2, rows ``r_p2``,
    ``r_v2``): the chamber laws and their gradients.  One component's law each; a later
    component's replaces an earlier one's (the gas model's p1).
``rows``
    ``fn(dp, p1, p2, x, xd, y, c, ic, f, J, jac, sig, r_p1, r_p2, ncol)``: a component's
    derivatives, their rows of J and its rates (dp = p2 − p1).
``force``
    ``F = fn(F, x, xd, p1, y, c, ic, J, jac, sig, r_f, r_p1, ncol)``: each component adds to
    F_T (and its gradient into row ``r_f``); the first starts from 0.

The generated source is compiled with this file's name, so that numba's cache finds it (its
cache key holds the kernel sources' hash, :func:`~.jit.source_hash`).
"""

from __future__ import annotations

from ..components import components
from .assemble import optional_components

__all__ = ["PHASES", "make_rhs", "rhs_source"]

#: The phases of the right-hand side, in the order of the data flow.
PHASES = ("volumes", "upper_law", "lower_law", "rows", "force")

_CALLS = {
    "volumes": "V1, V2 = {fn}(V1, V2, x, y, c, ic, J, jac, r_v1, r_v2, S)",
    "upper_law": "p1 = {fn}(V1, y, c, ic, J, jac, r_p1, r_v1, ncol)",
    "lower_law": "p2 = {fn}(V2, y, c, ic, J, jac, r_p2, r_v2, ncol)",
    "rows": "{fn}(dp, p1, p2, x, xd, y, c, ic, f, J, jac, sig, r_p1, r_p2, ncol)",
    "force": "F = {fn}(F, x, xd, p1, y, c, ic, J, jac, sig, r_f, r_p1, ncol)",
}

_TEMPLATE = """\
def _make(KEY, FIXED, JAC, CONST, ICT):
    def rhs(x, xd, y, c, ic, f, J, jac, sig):
        _ = KEY  # part of the compiled function's cache key
        if FIXED:
            jac = JAC
        if CONST:
            ic = ICT
        S = ic[IC_S]
        ncol = S + 2
        r_f, r_p1, r_p2, r_v1, r_v2 = S + R_F, S + R_P1, S + R_P2, S + R_V1, S + R_V2
        if jac:
            for r in range(S + N_ROWS_EXTRA):
                for col in range(ncol):
                    J[r, col] = 0.0
        V1 = 0.0
        V2 = 0.0
{volumes}
        sig[SIG_V1] = V1
        sig[SIG_V2] = V2
        if not V2 > 0.0:
            return 1
{lower_law}
{upper_law}
        sig[SIG_P1] = p1
        sig[SIG_P2] = p2
        dp = p2 - p1
{rows}
        F = 0.0
{force}
        sig[SIG_F] = F
        return 0

    return rhs
"""


def _chosen(key: tuple) -> list:
    """The components of a key (one flag per optional component; the others always)."""
    optional = optional_components()
    on = {name for name, flag in zip(optional, key[: len(optional)], strict=True) if flag}
    return [c for c in components() if not c.optional or c.name in on]


def rhs_source(key: tuple) -> tuple[str, dict]:
    """The generated source of the right-hand side for a key, and the kernel functions it
    calls by name."""
    calls: dict[str, list[str]] = {p: [] for p in PHASES}
    used: dict = {}
    for comp in _chosen(key):
        for phase, fn in comp.phases:
            if phase not in calls:
                raise ValueError(f"component {comp.name!r}: unknown phase {phase!r} "
                                 f"(the phases are {', '.join(PHASES)})")  # fmt: skip
            line = " " * 8 + _CALLS[phase].format(fn=fn.__name__)
            if phase in ("upper_law", "lower_law"):
                calls[phase] = [line]  # a later component's law replaces an earlier one's
            else:
                calls[phase].append(line)
            used[fn.__name__] = fn
    for phase in ("upper_law", "lower_law"):
        if not calls[phase]:
            raise ValueError(f"no component gives the phase {phase!r}")
    body = {p: "\n".join(lines) if lines else " " * 8 + "pass" for p, lines in calls.items()}
    return _TEMPLATE.format(**body), used


def make_rhs(key: tuple, with_jacobian: bool | None = None, ic_const: tuple | None = None):
    """The right-hand side for a layout key ``(flag per optional component, …, source hash)``.

    ``with_jacobian`` fixes the ``jac`` argument (the cycle integrator calls a copy without
    and a copy with the Jacobian, each straight-line code); None leaves it to the caller.
    ``ic_const`` fixes the integer table (every slot a constant for the compiler; the ``ic``
    argument is then ignored).
    """
    from ..components import spec

    source, used = rhs_source(key)
    namespace = {name: getattr(spec, name) for name in dir(spec) if name.isupper()}
    namespace.update(used)
    namespace["__name__"] = __name__  # the functions' module (numba's cache imports it on load)
    exec(compile(source, __file__, "exec"), namespace)
    fixed = with_jacobian is not None
    const = ic_const is not None
    ict = tuple(int(i) for i in ic_const) if const else (0,)
    return namespace["_make"]((key, ic_const), fixed, bool(with_jacobian), const, ict)
