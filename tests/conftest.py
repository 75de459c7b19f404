"""Test-wide set-up: no display for matplotlib; pytester for testing the pytest plugin."""

import os

os.environ.setdefault("MPLBACKEND", "Agg")

pytest_plugins = ["pytester"]

# The example component of docs/simulate.md is registered and run in a child process only
# (tests/components/test_contact_damping.py says why): imported by the doctest collection, it
# would allocate its slots in this process.
collect_ignore = ["components/contact_damping.py"]
