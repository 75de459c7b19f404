"""The README's notebook block runs as written (so the quick reference cannot rot)."""

import re
from pathlib import Path

import matplotlib
import pytest

README = Path(__file__).resolve().parents[1] / "README.md"


def _notebook_block() -> str:
    text = README.read_text(encoding="utf-8")
    section = text.split("## In a notebook", 1)[1]
    return re.search(r"```python\n(.*?)```", section, re.S).group(1)


@pytest.mark.slow
def test_readme_notebook_block_runs(tmp_path, monkeypatch):
    matplotlib.use("Agg")  # the block's plt.savefig needs no display
    monkeypatch.chdir(tmp_path)
    ns: dict = {}
    exec(compile(_notebook_block(), str(README), "exec"), ns)
    k = ns["k"]
    # 5 frequencies x 2 amplitudes, in the units the block's column names promise
    assert k.shape == (5, 2)
    assert list(k.columns) == [0.5, 1.0]
    # the fitted mount is code N's (synthetic samples): K between 100 and 2000 N/mm at 5-30 Hz
    assert ((k.to_numpy() > 100) & (k.to_numpy() < 2000)).all()
    assert (tmp_path / "K.png").stat().st_size > 0
    ns["plt"].close("all")
