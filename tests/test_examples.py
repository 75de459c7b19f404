"""The examples run (so the README's notebook session cannot rot)."""

import os
import runpy
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


@pytest.mark.slow
def test_notebook_example_runs(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)  # the figure is written here
    ns = runpy.run_path(str(EXAMPLES / "notebook.py"), run_name="example")
    table = ns["table"]
    assert list(table.columns[:4]) == [
        "frequency [Hz]",
        "amplitude [mm]",
        "K [N/mm]",
        "phi_K [deg]",
    ]
    assert len(table) == 10  # 5 frequencies x 2 amplitudes
    assert (table["K [N/mm]"] > 0).all()
    assert os.path.getsize(tmp_path / "sweep.png") > 0
    assert "ComplianceFit(chamber='upper'" in capsys.readouterr().out
