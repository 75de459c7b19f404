"""Fuzzing every reader and the parameter file through the command line: zero tracebacks.

Hypothesis mutates the shipped samples — one cell, one metadata value or one line replaced,
deleted, duplicated or inserted, with values from the awkward ends (1e308, -0, nan, inf, huge
integers, empty, text, control characters, a long cell) — and runs the command that reads the
file, in process.  Every run must end in exit code 0, 1 or 2 with no traceback and no
"internal error"; and a finite value far beyond anything physical (|v| ≥ 1e30) put into a data
cell the command uses must not be accepted silently: exit 2, or the row reported left out.

``HYDROMOUNT_FUZZ_EXAMPLES`` (default 25 per reader, then the same examples every run) sets the
examples per test and draws new ones; the tally of inputs and exit codes is printed at the end
of the module with ``pytest -s``.
"""

from __future__ import annotations

import math
import os
import tempfile
from collections import Counter
from pathlib import Path

import pytest
import tomli_w
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hydromount.cli import main
from hydromount.datasets.paramfile import read_toml
from hydromount.plausibility import RANGES

ROOT = Path(__file__).parents[2]
SAMPLES = ROOT / "hydromount/datasets/data/samples"
PARAMS = ROOT / "hydromount/datasets/data/kim-singh-1993-N.toml"
EXAMPLES = int(os.environ.get("HYDROMOUNT_FUZZ_EXAMPLES", "25"))
FUZZ = settings(
    max_examples=EXAMPLES,
    deadline=None,
    database=None,
    # the suite's run is the same every time (a CI failure reproduces); a longer search with
    # HYDROMOUNT_FUZZ_EXAMPLES=N draws new examples each run
    derandomize="HYDROMOUNT_FUZZ_EXAMPLES" not in os.environ,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)

TALLY: Counter = Counter()

#: sample file, header prefix, command (FILE replaced), columns the command needs (by index)
READERS = {
    "compliance": ("compliance-upper.csv", "p_gauge", ["fit", "compliance", "FILE"], (0, 1)),
    "track": ("track-N1.csv", "q [", ["fit", "track", "FILE"], (0, 1)),
    "rubber": ("rubber.csv", "frequency", ["fit", "rubber", "FILE"], (0, 1, 2)),
    "timehistory": ("measured/N_10Hz_0.5mm.csv", "t [s]",
                    ["compare", "FILE", str(SAMPLES / "measured/N_10Hz_0.5mm.csv")], (0, 1, 2, 3)),
    "sweep": ("measured/N_spectrum_1mm.csv", "frequency",
              ["compare", "FILE", str(SAMPLES / "measured/N_spectrum_1mm.csv")], (0, 1, 2, 3)),
}  # fmt: skip

ABSURD = st.sampled_from([1e30, -1e30, 1e308, -1e308, 1.7976931348623157e308, 9.9e99])
NUMBER = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(min_value=-(10**400), max_value=10**400).map(str),
    st.sampled_from(["", " ", "-0", "0", "nan", "inf", "-inf", "1e-308", "5e-324", "1,5", "0x10",
                     "1_000", "１２", "1e", "--1", "+", "\u00a0", "\x00", "é", '"', "'", "#",
                     "#N/A", "#DIV/0!", "1_0", "١٢", "\u2028", "$\\x$"]),  # (issue 31)
    st.text(max_size=12),
    st.integers(min_value=1, max_value=200_000).map(lambda n: "9" * n),
)  # fmt: skip


@pytest.fixture(scope="module", autouse=True)
def _tally():
    yield
    if TALLY:
        print("\nfuzz tally:", dict(sorted(TALLY.items())))


def _run(argv: list[str], capsys) -> tuple[int, str]:
    code = main(argv)
    out = capsys.readouterr()
    return code, out.out + out.err


def _check(kind: str, code: int, text: str) -> None:
    TALLY[f"{kind}: inputs"] += 1
    TALLY[f"{kind}: exit {code}"] += 1
    assert code in (0, 1, 2), text[-2000:]
    assert "Traceback" not in text
    assert "internal error" not in text


def _lines(kind: str) -> tuple[list[str], int]:
    name, header, _cmd, _used = READERS[kind]
    lines = (SAMPLES / name).read_text(encoding="utf-8").splitlines()
    return lines, next(i for i, line in enumerate(lines) if line.startswith(header))


@st.composite
def mutation(draw, kind: str):
    """One edit of a sample: ``(what, line index, column, text)`` (small, so that a failing
    example prints readably); :func:`_apply` makes the file's lines from it."""
    lines, h = _lines(kind)
    used = READERS[kind][3]
    what = draw(st.sampled_from(["cell", "absurd", "meta", "delete", "duplicate", "insert"]))
    if what in ("cell", "absurd"):
        row = draw(st.integers(h + 1, len(lines) - 1))
        n_cells = len(lines[row].split(","))
        if what == "absurd":
            return what, row, draw(st.sampled_from(used)), repr(draw(ABSURD))
        return what, row, draw(st.integers(0, n_cells - 1)), draw(NUMBER)
    if what == "meta":
        unit = draw(st.sampled_from(["", "cm", "kPa", "m", "zz"]))
        return what, draw(st.integers(1, h - 1)), 0, f"{draw(NUMBER)} {unit}"
    if what == "insert":
        text = draw(st.text(max_size=40).map(lambda s: s.replace("\n", " ")))
        return what, draw(st.integers(0, len(lines))), 0, text
    return what, draw(st.integers(0, len(lines) - 1)), 0, ""


def _apply(kind: str, edit) -> tuple[list[str], tuple[int, int] | None]:
    """The sample's lines with the edit made; the (1-based line, column) of an absurd value."""
    lines, _h = _lines(kind)
    what, row, col, text = edit
    if what in ("cell", "absurd"):
        cells = lines[row].split(",")
        cells[col] = text
        lines[row] = ",".join(cells)
    elif what == "meta":
        lines[row] = f"{lines[row].split(':', 1)[0]}: {text}"
    elif what == "delete":
        del lines[row]
    elif what == "duplicate":
        lines.insert(row, lines[row])
    else:
        lines.insert(row, text)
    return lines, ((row + 1, col) if what == "absurd" else None)


def _fuzz(kind: str, edit, capsys) -> None:
    lines, absurd = _apply(kind, edit)
    _name, _h, cmd, _used = READERS[kind]
    with tempfile.TemporaryDirectory() as tmp:
        f = Path(tmp) / f"fuzz-{kind}.csv"
        f.write_text("\n".join(lines) + "\n", encoding="utf-8", errors="surrogatepass")
        code, text = _run([str(f) if a == "FILE" else a for a in cmd], capsys)
    _check(kind, code, text)
    if absurd is not None:
        row, _col = absurd
        reported = code == 2 or f"{f.name}:{row}" in text or f"line {row}" in text
        TALLY[f"{kind}: absurd values"] += 1
        TALLY[f"{kind}: absurd accepted"] += 0 if reported else 1
        assert reported, f"an absurd value on line {row} was accepted:\n{text[-1500:]}"


@FUZZ
@given(data=mutation("compliance"))
def test_fuzz_compliance(data, capsys):
    _fuzz("compliance", data, capsys)


@FUZZ
@given(data=mutation("track"))
def test_fuzz_track(data, capsys):
    _fuzz("track", data, capsys)


@FUZZ
@given(data=mutation("rubber"))
def test_fuzz_rubber(data, capsys):
    _fuzz("rubber", data, capsys)


@pytest.mark.slow
@FUZZ
@given(data=mutation("timehistory"))
def test_fuzz_timehistory(data, capsys):
    _fuzz("timehistory", data, capsys)


@FUZZ
@given(data=mutation("sweep"))
def test_fuzz_sweep(data, capsys):
    _fuzz("sweep", data, capsys)


# --------------------------------------------------------------------------- parameter file
BASE = read_toml(PARAMS)


def _numeric_keys(node, prefix=""):
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _numeric_keys(v, f"{prefix}{k}.")
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _numeric_keys(v, f"{prefix}{i}.")
    elif isinstance(node, (int, float)) and not isinstance(node, bool):
        yield prefix[:-1]


KEYS = sorted(_numeric_keys(BASE))
#: key suffix -> the plausibility range it must be refused outside of
RANGE_OF = {
    "density_kg_m3": "density", "length_cm": "track_length", "area_cm2": "track_area",
    "piston_area_m2": "piston_area", "discharge_coefficient": "discharge_coefficient",
    "stiffness_N_m": "rubber_stiffness", "damping_N_s_m": "rubber_damping",
    "trapped_air_cc": "trapped_air", "preload_N": "preload", "p_atm_kPa": "p_atm",
}  # fmt: skip
VALUE = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(min_value=-(2**63), max_value=2**63 - 1),
    st.sampled_from([1e308, -1e308, 0.0, -0.0, 1e-300, 2.0, -1.0]),
    st.text(max_size=8), st.booleans(), st.lists(st.floats(), max_size=3),
    st.dictionaries(st.text(max_size=3), st.integers(), max_size=2),
)  # fmt: skip


def _set(d, dotted, value):
    parts = dotted.split(".")
    node = d
    for p in parts[:-1]:
        node = node[int(p)] if isinstance(node, list) else node[p]
    last = parts[-1]
    if value is _DELETE:
        if isinstance(node, list):
            del node[int(last)]
        else:
            del node[last]
    elif isinstance(node, list):
        node[int(last)] = value
    else:
        node[last] = value


_DELETE = object()


@FUZZ
@given(key=st.sampled_from(KEYS), value=st.one_of(VALUE, st.just(_DELETE)),
       extra=st.booleans())  # fmt: skip
def test_fuzz_parameter_file(key, value, extra, capsys):
    import copy

    d = copy.deepcopy(BASE)
    _set(d, key, value)
    if extra:
        d.setdefault("fluid", {})["viscosity_fuzz"] = 1.0
    with tempfile.TemporaryDirectory() as tmp:
        f = Path(tmp) / "fuzz.toml"
        f.write_bytes(tomli_w.dumps(d).encode())
        code, text = _run(["equilibrium", str(f)], capsys)
    _check("parameter file", code, text)
    assert code in (0, 2)
    suffix = key.rsplit(".", 1)[-1]
    if suffix in RANGE_OF and isinstance(value, float | int) and not isinstance(value, bool):
        r = RANGES[RANGE_OF[suffix]]
        if not r.holds(float(value)) or not math.isfinite(float(value)):
            TALLY["parameter file: implausible values"] += 1
            TALLY["parameter file: implausible accepted"] += 0 if code == 2 else 1
            assert code == 2, f"{key} = {value!r} was accepted:\n{text[-1500:]}"


# --------------------------------------------------------------------------- fragments, manifest
@pytest.fixture(scope="module")
def fragments(tmp_path_factory):
    """The fragments of the shipped bench samples, as `fit ... -o` writes them."""
    d = tmp_path_factory.mktemp("fragments")
    runs = {
        "upper": ["fit", "compliance", str(SAMPLES / "compliance-upper.csv")],
        "lower": ["fit", "compliance", str(SAMPLES / "compliance-lower.csv")],
        "track": ["fit", "track", *map(str, sorted(SAMPLES.glob("track-N*.csv")))],
        "rubber": ["fit", "rubber", str(SAMPLES / "rubber.csv")],
    }
    for name, argv in runs.items():
        assert main([*argv, "-o", str(d / f"{name}.toml")]) == 0
    return {name: read_toml(d / f"{name}.toml") for name in runs}


@FUZZ
@given(part=st.sampled_from(["upper", "lower", "track", "rubber"]), data=st.data())
def test_fuzz_fragments_through_build(fragments, part, data, capsys):
    import copy

    frags = copy.deepcopy(fragments)
    keys = sorted(_numeric_keys(frags[part]))
    key = data.draw(st.sampled_from(keys))
    _set(frags[part], key, data.draw(st.one_of(VALUE, st.just(_DELETE))))
    with tempfile.TemporaryDirectory() as tmp:
        paths = {}
        for name, d in frags.items():
            paths[name] = Path(tmp) / f"{name}.toml"
            paths[name].write_bytes(tomli_w.dumps(d).encode())
        argv = ["build", *(a for n, p in paths.items() for a in (f"--{n}", str(p))),
                "-o", str(Path(tmp) / "mount.toml")]  # fmt: skip
        code, text = _run(argv, capsys)
    _check("fragment", code, text)
    assert code in (0, 2)


MANIFEST = {
    "title": "fuzz",
    "thresholds": {"max_abs_K_error_percent": 5.0, "min_F_T_fit_percent": 70.0},
    "cases": [
        {"name": "a", "measured": "N_10Hz_0.5mm.csv", "params": "kim-singh-1993-N"},
        {"name": "b", "measured": "N_spectrum_1mm.csv", "params": "kim-singh-1993-N",
         "thresholds": {"max_abs_phi_error_deg": 3.0}},
    ],
}  # fmt: skip


MANIFEST_KEYS = [*sorted(_numeric_keys(MANIFEST)), "title", "cases.0.name", "cases.0.measured",
                 "cases.1.params", "cases.0", "thresholds", "cases"]  # fmt: skip


@FUZZ
@given(key=st.sampled_from(MANIFEST_KEYS), value=st.one_of(VALUE, st.just(_DELETE)))
def test_fuzz_manifest_reader(key, value):
    """read_manifest of a mutated manifest: a Manifest or an InputError, nothing else."""
    import copy

    from hydromount.datasets.manifest import read_manifest
    from hydromount.errors import InputError

    d = copy.deepcopy(MANIFEST)
    _set(d, key, value)
    with tempfile.TemporaryDirectory() as tmp:
        f = Path(tmp) / "manifest.toml"
        try:
            f.write_bytes(tomli_w.dumps(d).encode())
        except (TypeError, ValueError):  # tomli_w cannot write it: not a manifest anyone has
            return
        for name in ("N_10Hz_0.5mm.csv", "N_spectrum_1mm.csv"):
            (Path(tmp) / name).write_bytes((SAMPLES / "measured" / name).read_bytes())
        TALLY["manifest: inputs"] += 1
        try:
            read_manifest(f)
            TALLY["manifest: read"] += 1
        except InputError:
            TALLY["manifest: InputError"] += 1
