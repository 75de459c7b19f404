"""The example component of docs/simulate.md ("How to add a component"), built and run.

``contact_damping.py`` (this folder) is a component module and nothing else: registered, it
gets its own parameter section in files, its slot, its row in the generated right-hand side and
its loss rate, with no change to the framework.  The checks run in a child process, because
registering a component changes the compiled model's key and source hash for everything after
it in that process (the rest of the suite must not pay for recompiling); the child uses the
interpreted backend (the same source numba compiles; nothing to compile).

Known truth: the decoupler's own right-hand side (the built-in set without the section) plus
the term the module's docstring writes, −b_c v_d / m_d on a stop and nothing off it; the
Jacobian, the decoupler's plus that term's one entry; the loss rate b_c v_d².
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

HERE = Path(__file__).resolve().parent
B_C = 50.0  # [N s/m] the example's contact damping

_CHILD = f"""
import json, sys
sys.path.insert(0, {str(HERE)!r})
import numpy as np
import contact_damping
from hydromount.components import register
register(contact_damping)
from hydromount.datasets import builtin_params, load_params, save_params
from hydromount.errors import InputError
from hydromount.params import MountParams
from hydromount.simulate.assemble import layout
from hydromount.simulate.model import evaluate, system

base = builtin_params("kim-singh-1993-N-decoupler")
d = base.to_dict()
d["contact_damping"] = {{"damping_N_s_m": {B_C!r}}}
p = MountParams.from_dict(d)
out = {{"components": layout(p).components, "key": layout(p).key,
       "base_components": layout(base).components,
       "section": p.get("contact_damping.damping_N_s_m")}}
save_params(p, sys.argv[1])
out["round_trip"] = load_params(sys.argv[1]) == p
try:
    p.with_values({{"contact_damping.damping_N_s_m": 1e6}})
except InputError as e:
    out["implausible"] = str(e)
lay, lay0 = layout(p), layout(base)
s, s0 = system(p, 20.0), system(base, 20.0)
i = lay.slot("x_d")
gap = base.section("decoupler").gap_m
rows = []
for xp in (0.2 * gap, -0.7 * gap, 1.3 * gap, -2.0 * gap):  # inside the gap, then on a stop
    y = np.array([2e-7, 1e-5, -3e-6, xp, 0.04])
    ev = evaluate(s, y, 1e-4, 0.02, jacobian=True, backend="python")
    ev0 = evaluate(s0, y, 1e-4, 0.02, jacobian=True, backend="python")
    rows.append({{"xp": xp, "f": ev.f.tolist(), "f0": ev0.f.tolist(), "J": ev.J.tolist(),
                 "J0": ev0.J.tolist(), "loss": float(ev.losses["contact_damping"]),
                 "per_m": 1.0 / base.section("decoupler").mass_kg}})
out["rows"] = rows
print(json.dumps(out))
"""


@pytest.fixture(scope="module")
def child(tmp_path_factory):
    target = tmp_path_factory.mktemp("contact") / "mount.toml"
    run = subprocess.run([sys.executable, "-c", _CHILD, str(target)], capture_output=True,
                         text=True, timeout=300)  # fmt: skip
    assert run.returncode == 0, run.stderr[-3000:]
    return json.loads(run.stdout.strip().splitlines()[-1])


def test_the_module_joins_the_model_and_the_file(child):
    assert child["components"] == ["track", "chambers", "rubber", "decoupler", "contact_damping"]
    assert child["base_components"] == ["track", "chambers", "rubber", "decoupler"]
    assert child["key"] == [0, 1, 1, 0]  # maxwell, decoupler, contact_damping, gas: its own
    assert child["section"] == B_C
    assert child["round_trip"]  # written and read back by the parameter file's own code
    assert "key 'contact_damping.damping_N_s_m'" in child["implausible"]
    assert "glues the plate" in child["implausible"]


def test_its_row_is_the_decoupler_s_plus_the_contact_term(child):
    """Off the stops the right-hand side is the decoupler's, bit for bit; on a stop dv_d/dt
    gains −b_c v_d / m_d (computed in the same order: the same bits) and nothing else
    changes; its loss rate is b_c v_d² there and 0 off."""
    for row in child["rows"]:
        f, f0 = np.array(row["f"]), np.array(row["f0"])
        vd = 0.04
        if abs(row["xp"]) > 0.5e-3:  # beyond the built-in gap δ = 0.5 mm
            expect = f0.copy()
            expect[4] = f0[4] - B_C * vd * row["per_m"]
            assert row["loss"] == B_C * vd * vd
        else:
            expect = f0
            assert row["loss"] == 0.0
        np.testing.assert_array_equal(f, expect)


def test_its_jacobian_entry(child):
    """∂(dv_d/dt)/∂v_d gains −b_c/m_d on a stop; every other entry is the decoupler's."""
    for row in child["rows"]:
        J, J0 = np.array(row["J"]), np.array(row["J0"])
        expect = J0.copy()
        if abs(row["xp"]) > 0.5e-3:
            expect[4, 4] -= B_C * row["per_m"]
        np.testing.assert_array_equal(J, expect)
