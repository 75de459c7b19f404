"""An example component: contact damping at the decoupler's stops (docs/simulate.md, "How to add
a component").

While the plate is pressed into a stop (|x_d| > δ) the stop's rubber adds a viscous force:

    m_d dv_d/dt += −b_c v_d    for |x_d| > δ          (b_c: the stop's contact damping)

Loss rate b_c v_d² on a stop.  Its keys, in the parameter file:

    [contact_damping]
    damping_N_s_m = 50.0

It needs the decoupler (it reads the plate's slots and section) and comes after it (order 45),
so that its row adds to the plate's.  This module is all it takes: the test suite registers it
(:func:`hydromount.components.register`) and runs it; nothing of the framework knows it.
"""

from __future__ import annotations

from hydromount.components import decoupler
from hydromount.components.kernelfn import kernel_function
from hydromount.components.section import Field, ParamSection
from hydromount.components.spec import SIG_HEAD, Component, Slot

#: The ``[contact_damping]`` section.
PARAMS = ParamSection(
    path="contact_damping",
    class_name="ContactDamping",
    module=__name__,
    title="Viscous damping of the decoupler plate while it is pressed into a stop.",
    fields=(
        Field(
            key="damping_N_s_m",
            symbol="b_c",
            unit="N s/m",
            si_name="damping_N_s_m",
            si_factor=1.0,
            lo=0.0,
            plausible=(0.0, 1e4),
            why="a stop's rubber adds 1-1000 N s/m; 1e4 N s/m glues the plate to it",
            fit="non-negative",
            doc="viscous damping of the plate on either stop",
        ),
    ),
)
ContactDamping = PARAMS.values


@kernel_function
def contact_rows(dp, p1, p2, x, xd, y, c, ic, f, J, jac, sig, r_p1, r_p2, ncol):
    """Phase ``rows``: −b_c v_d / m_d added to dv_d/dt on a stop, its entry of J, and the loss
    rate b_c v_d² into ``sig``."""
    i = ic[decoupler.X_D]
    plate = ic[decoupler.SECTION]
    b_c = c[ic[SECTION]]
    xp = y[i]
    vd = y[i + 1]
    gap = c[plate + decoupler.D_GAP]
    on_stop = xp > gap or xp < -gap
    loss = 0.0
    if on_stop:
        per_m = c[plate + decoupler.D_PER_MASS]
        f[i + 1] -= b_c * vd * per_m
        loss = b_c * vd * vd
        if jac:
            J[i + 1, i + 1] -= b_c * per_m
    sig[SIG_HEAD + ic[LOSS]] = loss


def _pack(params, system):
    return {"contact": [params.section("contact_damping").damping_N_s_m]}


COMPONENT = Component(
    name="contact_damping",
    order=45,
    losses=("contact_damping",),
    slots=(
        Slot("contact", "section", "contact"),
        Slot("loss", "rate", "contact_damping"),
    ),
    pack=_pack,
    phases=(("rows", contact_rows),),
    optional=True,
    active=lambda params: (
        params.section("contact_damping") is not None and params.section("decoupler") is not None
    ),
)
SECTION, LOSS = COMPONENT.slot("contact"), COMPONENT.slot("loss")
