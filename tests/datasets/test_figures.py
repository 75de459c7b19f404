"""Figures are written through one function: folders made, bad targets a clear error."""

import io

import pytest
from matplotlib.figure import Figure

from hydromount.cli import main
from hydromount.datasets.figures import save_figure
from hydromount.errors import InputError


def test_save_to_path_and_file_like(tmp_path):
    fig = Figure()
    fig.add_subplot().plot([0, 1], [1, 0])
    assert save_figure(fig, tmp_path / "a" / "b.png").read_bytes().startswith(b"\x89PNG")
    buf = save_figure(fig, io.BytesIO())
    assert buf.getvalue().startswith(b"\x89PNG")


@pytest.mark.parametrize("name", ["fig.xyz", "a_folder.png"])
def test_bad_target_is_an_input_error(tmp_path, name):
    (tmp_path / "a_folder.png").mkdir()  # a folder where the file would go
    with pytest.raises(InputError, match="cannot write the figure"):
        save_figure(Figure(), tmp_path / name)


def test_cli_plot_to_unwritable_place_exits_2(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("")  # a file where a folder would have to be
    code = main(
        [
            "simulate",
            "kim-singh-1993-N",
            "--frequency",
            "5",
            "--amplitude",
            "0.2",
            "--plot",
            str(blocker / "fig.png"),
        ]
    )
    assert code == 2
    assert "cannot write the figure" in capsys.readouterr().err
