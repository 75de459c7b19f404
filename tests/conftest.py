"""Test-wide set-up: no display for matplotlib; pytester for testing the pytest plugin."""

import os

os.environ.setdefault("MPLBACKEND", "Agg")

pytest_plugins = ["pytester"]
