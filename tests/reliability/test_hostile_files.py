"""Malformed, endless, huge and ambiguous input files (issue 31): each is exit 2 with one line
naming the file (and the line, column or key where there is one), never exit 3, never a hang,
never a silently accepted file."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest
from hostile import refused, run, tally

from hydromount.datasets.compliance import read_compliance

ROOT = Path(__file__).parents[2]
SAMPLES = ROOT / "hydromount/datasets/data/samples"
UPPER = SAMPLES / "compliance-upper.csv"
N10 = SAMPLES / "measured/N_10Hz_0.5mm.csv"
SHEET = "xl/worksheets/sheet1.xml"


def _edit(tmp_path, name, old, new, src=UPPER):
    text = src.read_text(encoding="utf-8")
    assert old in text
    f = tmp_path / name
    f.write_text(text.replace(old, new, 1), encoding="utf-8")
    return f


# --------------------------------------------------------------------------- malformed CSV
def test_a_header_split_by_semicolons_over_rows_split_by_commas(tmp_path, capsys):
    """pandas' ParserError: every row has one ';'-cell, the header two; all are left out."""
    f = tmp_path / "semi.csv"
    f.write_text("# hydromount: compliance\n# chamber: upper\n# tube_diameter: 1 cm\n"
                 "p_gauge [kPa];level_drop [mm]\n1,2,3,4\n3,4,5,6\n5,6\n")  # fmt: skip
    line = refused("malformed", ["fit", "compliance", f], capsys, str(f))
    assert line.endswith(
        "all 3 data rows were left out; first: line 5: has 1 cells, the header has 2"
    )


@pytest.mark.parametrize("where", ["cell", "header"])
def test_a_quoted_field_over_the_csv_module_limit(tmp_path, capsys, where):
    head = "# hydromount: compliance\n# chamber: upper\n# tube_diameter: 1 cm\n"
    big = '"' + "1" * 200_000 + '"'
    f = tmp_path / f"field-{where}.csv"
    if where == "cell":
        f.write_text(head + f"p_gauge [kPa],level_drop [mm]\n1,2\n{big},2\n")
        line = refused("malformed", ["fit", "compliance", f], capsys, f"{f}:6:")
    else:
        f.write_text(head + f"{big},level_drop [mm]\n1,2\n")
        line = refused("malformed", ["fit", "compliance", f], capsys, f"{f}:4: the header row")
    assert "a cell holds at most 1000 characters" in line


@pytest.mark.parametrize("nesting", ["[", "{b = "])
def test_deeply_nested_toml(tmp_path, capsys, nesting):
    closing = "]" if nesting == "[" else "}"
    f = tmp_path / "deep.toml"
    f.write_text("a = " + nesting * 5000 + ("1" if closing == "}" else "") + closing * 5000 + "\n")
    line = refused("malformed", ["equilibrium", f], capsys, str(f))
    assert "nested too deeply" in line


# --------------------------------------------------------------------------- broken workbooks
def _workbook(path: Path) -> Path:
    import openpyxl

    wb = openpyxl.Workbook()
    ws = wb.active
    for text in UPPER.read_text().splitlines():
        if text.startswith("#"):
            ws.append([text])
            continue
        cells = []
        for c in text.split(","):
            try:
                cells.append(float(c))
            except ValueError:
                cells.append(c)
        ws.append(cells)
    wb.save(path)
    return path


def _rewrite(src: Path, dst: Path, member: str, edit, *, stream=None) -> Path:
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(dst, "w", zipfile.ZIP_DEFLATED) as zout:
        for it in zin.infolist():
            data = zin.read(it.filename)
            if it.filename == member and stream is not None:
                with zout.open(it.filename, "w", force_zip64=True) as fh:
                    stream(fh, data)
                continue
            zout.writestr(it.filename, edit(data) if it.filename == member else data)
    return dst


def _flag(src: Path, dst: Path, *, method: int | None = None, encrypt: bool = False) -> Path:
    """Patch every local and central header: a compression method, or the encryption bit."""
    b = bytearray(src.read_bytes())
    for sig, flag_at, method_at in ((b"PK\x03\x04", 6, 8), (b"PK\x01\x02", 8, 10)):
        for m in re.finditer(re.escape(sig), b):
            i = m.start()
            if encrypt:
                b[i + flag_at] |= 1
            if method is not None:
                b[i + method_at : i + method_at + 2] = method.to_bytes(2, "little")
    dst.write_bytes(bytes(b))
    return dst


_LOL = b"".join(
    b'<!ENTITY lol%d "%s">' % (k, b"".join(b"&lol%d;" % (k - 1) for _ in range(10)))
    for k in range(1, 10)
)
BOMB = b'<?xml version="1.0"?><!DOCTYPE lolz [<!ENTITY lol0 "lol">' + _LOL + b"]>"


def _inflating(fh, data):
    head, rest = data.split(b"<sheetData>", 1)
    fh.write(head + b"<sheetData>")
    for _ in range(1100):  # 1.1 GB of white space between two rows: 1 MB deflated
        fh.write(b" " * (1 << 20))
    fh.write(rest)


def _shared_string_past_the_table(d):
    return d.replace(
        b'<c r="A1" t="inlineStr"><is><t># hydromount: compliance</t></is></c>',
        b'<c r="A1" t="s"><v>99999</v></c>',
    )


def _with_shared_strings(src: Path, dst: Path) -> Path:
    types = (
        b'<Override PartName="/xl/sharedStrings.xml" ContentType="application/'
        b'vnd.openxmlformats-officedocument.spreadsheetml.sharedStrings+xml"/></Types>'
    )
    rel = (
        b'<Relationship Id="rId99" Type="http://schemas.openxmlformats.org/officeDocument/'
        b'2006/relationships/sharedStrings" Target="sharedStrings.xml"/></Relationships>'
    )
    edits = {
        SHEET: _shared_string_past_the_table,
        "[Content_Types].xml": lambda d: d.replace(b"</Types>", types),
        "xl/_rels/workbook.xml.rels": lambda d: d.replace(b"</Relationships>", rel),
    }
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(dst, "w", zipfile.ZIP_DEFLATED) as zout:
        for it in zin.infolist():
            zout.writestr(it.filename, edits.get(it.filename, bytes)(zin.read(it.filename)))
        zout.writestr(
            "xl/sharedStrings.xml",
            b'<sst xmlns="http://schemas.openxmlformats.org/'
            b'spreadsheetml/2006/main" count="1" uniqueCount="1"><si><t>x</t></si></sst>',
        )
    return dst  # fmt: skip


def _chart_sheet(src: Path, dst: Path) -> Path:
    import openpyxl

    wb = openpyxl.load_workbook(src)
    wb.create_chartsheet("metadata")
    wb.save(dst)
    return dst


BROKEN = {
    "sheet-cut-in-half": (lambda s, d: _rewrite(s, d, SHEET, lambda x: x[: len(x) // 2]),
                          "broken xlsx workbook"),
    "workbook-cut-in-half": (lambda s, d: _rewrite(s, d, "xl/workbook.xml",
                                                   lambda x: x[: len(x) // 2]),
                             "broken xlsx workbook"),
    "number-cell-abc": (lambda s, d: _rewrite(s, d, SHEET, lambda x: re.sub(
        rb"<v>5\.0[0-9]*</v>", b"<v>abc</v>", x, count=1)), "broken xlsx workbook"),
    "reference-ZZZZ99999999": (lambda s, d: _rewrite(s, d, SHEET, lambda x: x.replace(
        b'r="B12"', b'r="ZZZZ99999999"', 1)), "broken xlsx workbook"),
    "shared-string-past-the-table": (_with_shared_strings, "broken xlsx workbook"),
    "chart-sheet-named-metadata": (_chart_sheet, "broken xlsx workbook"),
    "deflate64": (lambda s, d: _flag(s, d, method=9), "uses compression method 9"),
    "encrypted": (lambda s, d: _flag(s, d, encrypt=True), "is encrypted"),
    "entity-expansion-bomb": (lambda s, d: _rewrite(s, d, SHEET, lambda x: BOMB + x.replace(
        b"<t># specimen", b"<t>&lol9;# specimen", 1)), "declares a DTD or entities"),
    "inflates-to-1.1-GB": (lambda s, d: _rewrite(s, d, SHEET, None, stream=_inflating),
                           "inflates to 1100 MiB: more than the 256 MiB"),
}  # fmt: skip


@pytest.fixture(scope="module")
def good_workbook(tmp_path_factory):
    return _workbook(tmp_path_factory.mktemp("xlsx") / "good.xlsx")


def test_the_good_workbook_is_read_as_its_csv(good_workbook):
    # the known truth: the workbook holds the sample's cells, so the readings are the same
    a, b = read_compliance(good_workbook), read_compliance(UPPER)
    assert a.volume_m3.tolist() == b.volume_m3.tolist()
    assert a.gauge_pa.tolist() == b.gauge_pa.tolist()


@pytest.mark.parametrize("case", sorted(BROKEN), ids=sorted(BROKEN))
def test_a_broken_workbook_names_the_file(good_workbook, tmp_path, capsys, case):
    make, why = BROKEN[case]
    f = make(good_workbook, tmp_path / f"{case}.xlsx")
    assert f.stat().st_size < 2e6  # (the 1.1 GB one is 1 MB on disk)
    line = refused("malformed", ["fit", "compliance", f], capsys, str(f))
    assert why in line


def test_a_dimension_of_A1_XFD1048576_is_not_believed(good_workbook, tmp_path):
    claim = b'<dimension ref="A1:XFD1048576"'
    f = _rewrite(good_workbook, tmp_path / "dim.xlsx", SHEET,
                 lambda x: re.sub(rb'<dimension ref="[^"]*"', claim, x))  # fmt: skip
    assert read_compliance(f).volume_m3.tolist() == read_compliance(UPPER).volume_m3.tolist()


# --------------------------------------------------------------------------- endless inputs
def test_devices_and_a_sparse_file_are_refused(tmp_path, capsys):
    sparse = tmp_path / "sparse.csv"
    with sparse.open("wb") as fh:
        fh.truncate(2 * 2**30)  # 2 GiB of holes: no disk used
    link = tmp_path / "zero.csv"
    link.symlink_to("/dev/zero")
    device = "is a character device"
    cases = {"/dev/zero": device, "/dev/urandom": device, str(link): device,
             str(sparse): "is 2 GiB: larger than the 256 MiB"}  # fmt: skip
    for path, why in cases.items():
        line = refused("endless", ["fit", "compliance", path], capsys, f"{path}: {why}")
        assert path in line
    for argv in (["compare", "/dev/zero", "kim-singh-1993-N"], ["compare", N10, "/dev/zero"],
                 ["equilibrium", "/dev/zero"], ["fit", "track", "/dev/urandom"]):  # fmt: skip
        refused("endless", argv, capsys, "/dev/")
    # a 2 GiB file without a line break as the prediction: its first 64 kB tell it is no CSV,
    # and its size refuses it as a parameter file (it used to be read whole: 4 GB, 20 s)
    blob = sparse.rename(tmp_path / "sparse.bin")
    refused("endless", ["compare", N10, blob], capsys, f"{blob}: is 2 GiB: larger than the 16 MiB")


#: The child runs the command line, then prints its own peak resident memory (VmHWM: the high
#: water mark of its address space since exec, not the forked parent's, which ru_maxrss keeps).
_CHILD = """import sys
from hydromount.cli import main
code = main(sys.argv[1:])
hwm = [l for l in open("/proc/self/status") if l.startswith("VmHWM:")][0].split()[1]
print("peak-kB", hwm, file=sys.stderr)
sys.exit(code)
"""


def _child(argv: list[str], timeout: float = 120.0) -> tuple[int, str, float]:
    """Run the command line in a child; (exit code, stderr, its peak resident memory [MB]).

    The timeout guards against a hang, the old behaviour; it is no timed assertion.
    """
    p = subprocess.run([sys.executable, "-c", _CHILD, *map(str, argv)], capture_output=True,
                       text=True, timeout=timeout)  # fmt: skip
    lines = p.stderr.splitlines()
    peak_kb = float(lines[-1].split()[1])
    return p.returncode, "\n".join(lines[:-1]), peak_kb / 1024


def test_dev_zero_as_a_csv_is_refused_in_little_memory():
    """/dev/zero used to grow to gigabytes: now its type is read, not its bytes (200 MB is the
    issue's budget; the interpreter with numpy takes about 40 MB)."""
    code, err, peak_mb = _child(["fit", "compliance", "/dev/zero"])
    tally("endless", code, err)
    assert code == 2
    assert err.strip() == ("hydromount: error: /dev/zero: is a character device, not a regular "
                           "file: hydromount reads a CSV file that ends (save the data to a file "
                           "first)")  # fmt: skip
    assert peak_mb < 200


def test_a_fifo_nobody_writes_to_is_refused_not_waited_on(tmp_path):
    fifo = tmp_path / "fifo.csv"
    os.mkfifo(fifo)
    for argv, what in ((["fit", "compliance", fifo], "CSV"), (["equilibrium", fifo], "TOML"),
                       (["compare", N10, fifo], "CSV")):  # fmt: skip
        code, err, _mb = _child(argv)
        tally("endless", code, err)
        assert code == 2, err
        assert (
            f"{fifo}: is a named pipe (FIFO), not a regular file: hydromount reads a {what}" in err
        )


def test_a_file_of_more_lines_than_the_budget(tmp_path, capsys, monkeypatch):
    from hydromount.datasets import source

    monkeypatch.setattr(source, "MAX_INPUT_LINES", 50)  # the sample has 108 lines
    line = refused("endless", ["fit", "compliance", UPPER], capsys, str(UPPER))
    assert line.endswith("has 108 lines: more than the 50 a CSV file may have")


# --------------------------------------------------------------------------- ambiguous files
def test_the_kind_line_twice(tmp_path, capsys):
    f = _edit(tmp_path, "kind2.csv", "# chamber: upper", "# hydromount: track\n# chamber: upper")
    line = refused("ambiguous", ["fit", "compliance", f], capsys, f"{f}:2:")
    assert "the kind line is given twice (line 1: 'compliance', here: 'track')" in line


@pytest.mark.parametrize(
    "header",
    [
        "p_gauge [kPa],level_drop [mm],level_drop [cm]",
        "p_gauge [kPa],level_drop [mm],p_gauge [bar]",
    ],
)
def test_the_same_column_twice(tmp_path, capsys, header):
    f = _edit(tmp_path, "twice.csv", "p_gauge [kPa],level_drop [mm],run", header)
    line = refused("ambiguous", ["fit", "compliance", f], capsys, f"{f}:10:")
    assert "is given twice (cells " in line


def test_the_same_file_twice_to_one_fit(tmp_path, capsys):
    n1 = SAMPLES / "track-N1.csv"
    copy = tmp_path / "copy.csv"
    shutil.copy(n1, copy)
    line = refused("ambiguous", ["fit", "track", n1, SAMPLES / "track-N2.csv", n1], capsys, str(n1))
    assert "given twice to one fit: this is the same file as" in line
    line = refused("ambiguous", ["fit", "track", n1, copy], capsys, str(copy))
    assert f"a copy (the same bytes) of {n1}" in line
    other = SAMPLES / "compliance-upper.csv"
    again = SAMPLES / ".." / "samples" / "compliance-upper.csv"
    refused("ambiguous", ["fit", "compliance", other, again], capsys, "the same file as")


@pytest.mark.parametrize(("value", "kpa"), [("101325", "101325"), ("0.001 kPa", "0.001")])
def test_an_implausible_barometer(tmp_path, capsys, value, kpa):
    f = _edit(tmp_path, "patm.csv", "# chamber: upper", f"# chamber: upper\n# p_atm: {value}")
    line = refused("ambiguous", ["fit", "compliance", f], capsys, f"{f}:3:")
    assert f"metadata 'p_atm' is {kpa} kPa, outside the plausible [30, 120] kPa" in line


def test_a_barometer_in_pa_with_its_unit_is_read(tmp_path, capsys):
    f = _edit(tmp_path, "patm.csv", "# chamber: upper", "# chamber: upper\n# p_atm: 101325 Pa")
    code, _out, err = run(["fit", "compliance", f, "--json"], capsys)
    assert code == 0, err
