"""The FMU in a host that is not Python: a minimal FMI 2.0 master in C (tests/export/data).

This is how Dymola, Simulink or a multibody code load the FMU on Linux: the host dlopens the
FMU's binary, which starts Python (LD_PRELOAD of libpython, see docs/export.md) and finalizes it
when the FMU is unloaded.
"""

import os
import shutil
import site
import subprocess
import sys
import sysconfig
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import numpy as np
import pytest

import hydromount
from hydromount.datasets import load_params
from hydromount.export import write_fmu
from hydromount.simulate import steady_state

fmpy = pytest.importorskip("fmpy", reason="fmpy (test extra) ships the FMI 2.0 C headers")

HOST = Path(__file__).parent / "data" / "fmi2_host.c"
LIBPYTHON = Path(sysconfig.get_config_var("LIBDIR") or "") / (
    sysconfig.get_config_var("LDLIBRARY") or ""
)


@pytest.mark.slow
@pytest.mark.skipif(sys.platform != "linux", reason="the C host uses dlopen (Linux)")
@pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler")
@pytest.mark.skipif(
    not sysconfig.get_config_var("Py_ENABLE_SHARED") or not LIBPYTHON.is_file(),
    reason="this Python has no shared libpython to preload",
)
def test_fmu_runs_in_a_c_host(tmp_path):
    headers = Path(fmpy.__file__).parent / "c-code"
    exe = tmp_path / "host"
    subprocess.run(["cc", "-O1", f"-I{headers}", str(HOST), "-o", str(exe), "-ldl", "-lm"],
                   check=True)  # fmt: skip
    fmu = write_fmu(load_params("kim-singh-1993-N"), tmp_path / "mount.fmu")
    unpacked = tmp_path / "mount"
    zipfile.ZipFile(fmu).extractall(unpacked)
    guid = ET.parse(unpacked / "modelDescription.xml").getroot().get("guid")
    f, X, n, cycles = 15.0, 1e-3, 250, 5
    paths = [str(Path(hydromount.__file__).parent.parent), *site.getsitepackages()]
    env = {**os.environ, "LD_PRELOAD": str(LIBPYTHON), "PYTHONHOME": sys.base_prefix,
           "PYTHONPATH": os.pathsep.join(paths)}  # fmt: skip
    run = subprocess.run(
        [str(exe), str(unpacked / "binaries" / "linux64" / "HydroMount.so"),
         (unpacked / "resources").as_uri(), guid, str(f), str(X), str(n), str(cycles)],
        env=env, capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    # exit code 0: the host also survived Python's finalization when the FMU was unloaded
    assert run.returncode == 0, run.stderr[-2000:]
    out = np.loadtxt(run.stdout.splitlines(), delimiter=",")
    assert out.shape == (n * cycles, 3)
    ss = steady_state(load_params("kim-singh-1993-N"), f, X, samples_per_cycle=n)
    # the same criterion as for fmpy: 0.5 % of F_T's range over the last cycle (0.003 % measured)
    assert np.max(np.abs(out[-n:, 1] - ss.F_T[1:])) <= 5e-3 * np.ptp(ss.F_T)
