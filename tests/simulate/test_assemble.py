"""The kernel's tables (``assemble.layout``, ``assemble.pack_constants``,
``Layout.quad_layout``) against the layout the module notes and the components' docstrings
describe, built by hand.

The compiled kernel reads every slot from these tables, so a slot off by one is a wrong model:
the base model's, the decoupler's and the gas model's tables are spelt out entry by entry,
each slot by its component and name.
"""

from dataclasses import replace

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

from hydromount.components import components
from hydromount.components.spec import (
    C_HEAD,
    IC_HTAB,
    IC_NH,
    IC_NL,
    IC_S,
    N_ROWS_EXTRA,
    slot_count,
)
from hydromount.datasets import load_params
from hydromount.simulate.assemble import layout, pack_constants
from hydromount.simulate.model import system

BY_NAME = {c.name: c for c in components()}


def at(component: str, slot: str) -> int:
    return BY_NAME[component].slot(slot)


BASE = {IC_S: 3, IC_NH: 2, IC_NL: 2, ("track", "V"): 0, ("track", "q"): 1,
        ("track", "n_paths"): 2, ("track", "loss"): 0, ("rubber", "loss"): 1}  # fmt: skip
TABLES = {
    # the key: one flag per optional component (maxwell, decoupler, gas)
    # V, q_i1, q_i2; signals q_i1, q_i2; rates track, rubber
    "kim-singh-1993-N": (BASE, (1, 2), (0, 0, 0)),
    # + x_d (slot 3), v_d; signal x_d; loss decoupler
    "kim-singh-1993-N-decoupler": (
        {**BASE, IC_S: 5, IC_NH: 3, IC_NL: 3, ("decoupler", "x_d"): 3,
         ("decoupler", "loss"): 2}, (1, 2, 3), (0, 1, 0)),
    # + dn (slot 3); rates gas (a loss, place 2) and free_air (a mean, place 3)
    "kim-singh-1993-N-gas": (
        {**BASE, IC_S: 4, IC_NL: 4, ("gas", "dn"): 3, ("gas", "loss"): 2,
         ("gas", "free_air"): 3}, (1, 2), (0, 0, 1)),
}  # fmt: skip
SECTIONS = {("track", "paths"), ("chambers", "upper"), ("chambers", "lower"),
            ("decoupler", "plate"), ("gas", "air"), ("maxwell", "branches")}  # fmt: skip


def test_every_declared_slot_has_its_own_entry():
    """The slots are allocated by name, each once, right after the framework's entries."""
    entries = [c.slot(s.name) for c in components() for s in c.slots]
    assert sorted(entries) == list(range(IC_HTAB + 1, slot_count()))
    with pytest.raises(KeyError, match="component 'track' declares no slot 'x_d'"):
        BY_NAME["track"].slot("x_d")


@pytest.mark.parametrize("name", list(TABLES))
def test_integer_table_names_every_slot(name):
    """ic has the sizes and slots of each model, then the harmonic signals' slots; every
    other entry is −1 (a slot of a component the model lacks, or a section: filled by
    pack_constants)."""
    expect, harmonic_slots, key = TABLES[name]
    lay = layout(load_params(name))
    head = slot_count()
    assert lay.ic.dtype == np.int64
    assert lay.ic.shape == (head + len(harmonic_slots),)
    full = np.full(head + len(harmonic_slots), -1)
    full[IC_HTAB] = head
    for slot, v in expect.items():
        full[at(*slot) if isinstance(slot, tuple) else slot] = v
    full[head:] = harmonic_slots
    assert_array_equal(lay.ic, full)
    assert lay.key == key
    assert lay.n_rows() == lay.n_states + N_ROWS_EXTRA
    assert lay.flows == slice(1, 3)
    assert lay.has("rubber")
    assert lay.has("decoupler") == (key[1] == 1)


def test_float_table_holds_each_section_where_ic_says():
    """pack_constants: the head, then track [a_j, k_j, n_j, 1/I_j] per path, the upper and
    the lower law [n, e.., c.. (Pa), kind..] (kind = 2e for whole and half powers, −1 else),
    then the decoupler's [A_d, 1/m_d, b_d, k_d, k_s, δ] (SI), at the offsets written into ic
    (the reciprocals: the right-hand side multiplies, a division costing ~4× a product)."""
    p = load_params("kim-singh-1993-N-decoupler")
    s = system(p, 5.0)
    lay = layout(p)
    c, ic = pack_constants(p, s, lay)
    assert_array_equal(lay.ic[at("track", "paths")], -1)  # the layout's own table is kept
    track = np.array([[s.track_a[j], s.track_k[j], s.track_n[j], 1.0 / s.inertance[j]]
                      for j in range(2)])  # fmt: skip
    upper = [2, 1.0, 7 / 6, -6.4e3, 29.2e3, 2, -1]  # 7/6: not a half power
    lower = [3, 2.5, 6.0, 6.5, 5.26, -8.9e-5, 1.41e-5, 5, 12, 13]
    dec = [12e-4, 1.0 / 10e-3, 5.0, 2000.0, 5e5, 0.5e-3]
    o_track, o_up = ic[at("track", "paths")], ic[at("chambers", "upper")]
    o_lo, o_dec = ic[at("chambers", "lower")], ic[at("decoupler", "plate")]
    assert (o_track, o_up, o_lo, o_dec) == (C_HEAD, C_HEAD + 8, C_HEAD + 8 + 7,
                                            C_HEAD + 8 + 7 + 10)  # fmt: skip
    assert c.shape == (C_HEAD + 8 + 7 + 10 + 6,)
    assert c.dtype == float
    assert_allclose(c[o_track:o_up], track.ravel(), rtol=1e-15)
    assert_allclose(c[o_up:o_lo], upper, rtol=1e-12)
    assert_allclose(c[o_lo:o_dec], lower, rtol=1e-12)
    assert_allclose(c[o_dec:], dec, rtol=1e-12)
    assert_array_equal(s.c, c)
    assert_array_equal(s.ic, ic)
    gas = system(load_params("kim-singh-1993-N-gas"), 5.0)
    assert gas.ic[at("gas", "air")] == C_HEAD + 8 + 7 + 10  # the gas section follows the chambers'
    assert gas.c.size == gas.ic[at("gas", "air")] + 6
    assert gas.ic[at("decoupler", "plate")] == -1  # no decoupler: its slot stays empty


def test_quadrature_map_of_the_decoupler_model():
    """quad_layout(2) for signals q_i1, q_i2, x_d and losses track, rubber, decoupler, written
    out from its docstring: F0, Fsin (2), Fcos (2), then sin/cos per signal, work, the losses."""
    lay = layout(load_params("kim-singh-1993-N-decoupler"))
    ql = lay.quad_layout(2)
    expect = {
        "F0": 0, "Fsin": slice(1, 3), "Fcos": slice(3, 5),
        "q_i1_sin": 5, "q_i1_cos": 6, "q_i2_sin": 7, "q_i2_cos": 8, "x_d_sin": 9, "x_d_cos": 10,
        "qsin": slice(5, 9, 2), "qcos": slice(6, 10, 2),
        "work": 11, "track_rate": 12, "rubber_rate": 13, "decoupler_rate": 14, "size": 15,
    }  # fmt: skip
    assert ql == expect
    base = layout(load_params("kim-singh-1993-N")).quad_layout(5)
    assert base["Fcos"] == slice(6, 11)
    assert base["qsin"] == slice(11, 15, 2)
    assert base["qcos"] == slice(12, 16, 2)
    assert base["size"] == 18


def test_state_scales_per_lane():
    """A_p X for V, A_p X ω for the flows, A_p X / A_d and A_p X ω / A_d for the plate (the
    volume it moves matches the piston's), one row per amplitude."""
    p = load_params("kim-singh-1993-N-decoupler")
    s = system(p, 5.0)
    X = np.array([1e-4, 2e-3])
    w = 2 * np.pi * 5.0
    a_p, a_d = 5.027e-3, 12e-4
    expect = np.column_stack([a_p * X, a_p * X * w, a_p * X * w, a_p * X / a_d, a_p * X * w / a_d])
    assert_allclose(s.scales(X), expect, rtol=1e-14)
    assert_allclose(s.scales(1e-4), expect[:1], rtol=1e-14)  # a scalar is one lane
    assert_allclose(s.layout.scales([1e-4, 2e-3], w, s), expect, rtol=1e-14)


def test_any_number_of_harmonic_signals(params_n):
    """The harmonic table is as long as the model's signals: 13 paths give 13 entries."""
    lay = layout(replace(params_n, track=params_n.track[:1] * 13))
    assert lay.ic[IC_NH] == 13
    assert_array_equal(lay.ic[lay.ic[IC_HTAB] :], np.arange(1, 14))
