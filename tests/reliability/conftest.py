"""The hostile-input corpora's tally (tests/reliability/hostile.py), printed once at the end
of the session with ``pytest -s``."""

import pytest
from hostile import print_tally


@pytest.fixture(scope="session", autouse=True)
def _hostile_tally():
    yield
    print_tally()
