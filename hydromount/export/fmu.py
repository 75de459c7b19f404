"""Build the FMI 2.0 co-simulation FMU of a parameter set (pythonfmu, then a checked description).

:func:`write_fmu` writes a script that subclasses :class:`~hydromount.export.slave.MountSlave`
and the parameter file into the FMU's ``resources/``, lets pythonfmu package them with its
binaries (shipped in its wheel: ``linux64`` and ``win64``), and then completes pythonfmu's
``modelDescription.xml``: units of ``x`` and of the outputs (``F_T``, ``p1``, and ``x_d``, ``n``
where the model has them: :func:`~hydromount.export.stepper.outputs_of`) with their unit
definitions, the outputs' dependence on ``x`` (F_T and p1 directly; x_d and n are states, with
no direct dependence), and the ``ModelStructure/InitialUnknowns`` that FMI 2.0 requires for
outputs computed at initialization (pythonfmu writes none, which
``fmpy.validation.validate_fmu`` reports).

A rubber given as a frequency table is its Maxwell branches in the FMU, as in any time-domain
run (:mod:`hydromount.components.maxwell`): the file's, or fitted to the table when the FMU
starts; :func:`rubber_branches_note` says which and how closely, and ``hydromount export``
prints it.
"""

from __future__ import annotations

import tempfile
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path
from xml.dom.minidom import parseString

import numpy as np

from .. import __version__
from ..datasets.atomic import atomic_path
from ..datasets.paramfile import save_params
from ..params import MountParams
from .slave import PARAMS_FILE, fmi_name
from .stepper import outputs_of

__all__ = ["MODEL_IDENTIFIER", "rubber_branches_note", "write_fmu"]

#: The FMU's model identifier (the class in its script, the name of its binaries).
MODEL_IDENTIFIER = "HydroMount"

_SCRIPT = f'''"""A hydromount {__version__} FMU: the slave is hydromount.export.slave."""

import atexit
import ctypes
import gc

from hydromount.export.slave import MountSlave

# In a host that is not Python, pythonfmu starts Python and finalizes it in a thread of its own
# when the FMU is unloaded; the garbage collection of that finalization crashed (heap
# corruption, measured with scipy.optimize imported, also in an FMU that only imports it).
# Freezing the collector at exit leaves those objects to the process.
atexit.register(gc.freeze)

# pythonfmu's loader (findClass) releases a reference to this module's namespace that it does
# not own (a borrowed PyModule_GetDict) at every instantiation: a second FMU instance in one
# process found the namespace freed, and a host that finalizes Python at exit crashed.  These
# references keep it alive for 100 000 instantiations, and are themselves never released.
_PINS = [globals()] * 100_000
ctypes.pythonapi.Py_IncRef(ctypes.py_object(_PINS))


class {MODEL_IDENTIFIER}(MountSlave):
    """The hydraulic engine mount of resources/{PARAMS_FILE}."""
'''

#: The interface's units: FMI unit name -> SI base-unit exponents.
_BASE_UNITS = {
    "m": {"m": "1"},
    "N": {"kg": "1", "m": "1", "s": "-2"},
    "Pa": {"kg": "1", "m": "-1", "s": "-2"},
    "m3": {"m": "3"},
    "Hz": {"s": "-1"},
}
#: Units of the variables that are not outputs (those come with :func:`outputs_of`).
_UNITS = {"x": "m", "rubber_frequency_Hz": "Hz"}


def write_fmu(params: MountParams, path: str | Path, *, source: str | None = None) -> Path:
    """Write the co-simulation FMU of a parameter set.

    Parameters
    ----------
    params : MountParams
        The parameter set; its values become the FMU's parameters (start values).
    path : str or path
        The ``.fmu`` to write (written to a temporary name, then renamed).
    source : str, optional
        Where the parameters came from (file or built-in name), for the FMU's description.

    Returns
    -------
    pathlib.Path

    Notes
    -----
    A rubber table is its Maxwell branches in the FMU: :func:`rubber_branches_note`.
    """
    from pythonfmu import FmuBuilder

    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="hydromount-fmu-") as tmp:
        work = Path(tmp)
        script = work / "hydromount_mount.py"
        script.write_text(_SCRIPT, encoding="utf-8")
        save_params(params, work / PARAMS_FILE)
        raw = FmuBuilder.build_FMU(
            script, dest=work / "raw" / f"{MODEL_IDENTIFIER}.fmu",
            project_files=[work / PARAMS_FILE],
        )  # fmt: skip
        name = params.name or source or "parameter set"
        starts = {fmi_name(p): params.get(p) for p in params.numeric_paths()}
        what = f"{name} (from {source})" if source else name
        with atomic_path(out) as partial:  # complete or not at all
            _complete(Path(raw), partial, what, starts, outputs_of(params))
    return out


def rubber_branches_note(params: MountParams) -> str | None:
    """What the FMU's rubber is, for a parameter set whose rubber is a frequency table (else
    None): its Maxwell branches, the file's or fitted to the table, and how closely they
    follow the table over its band.

    Examples
    --------
    >>> from hydromount.datasets import load_params
    >>> rubber_branches_note(load_params("kim-singh-1993-N")) is None  # constant k_r, b_r
    True
    """
    from ..components.maxwell import PARAMS, branches, maxwell_modulus

    r = params.rubber
    if not r.frequency_Hz:
        return None
    br = branches(params)
    f = np.asarray(r.frequency_Hz, float)
    want = np.asarray(r.stiffness_N_m) + 1j * 2 * np.pi * f * np.asarray(r.damping_N_s_m)
    got = maxwell_modulus(f, br.stiffness_N_m, br.time_s)
    mag = 100 * float(np.max(np.abs(np.abs(got) / np.abs(want) - 1)))
    phase = float(np.degrees(np.max(np.abs(np.angle(got / want)))))
    whose = ("the file's" if params.section(PARAMS.path) is not None
             else "fitted to the table (`fit rubber` writes them into the file)")  # fmt: skip
    return (
        f"the rubber is a frequency table ({f[0]:g}-{f[-1]:g} Hz): in the FMU it is its "
        f"{len(br.time_s)} Maxwell branches, {whose}; at the table's frequencies they are "
        f"within {mag:.2g} % in |K*| and {phase:.2g} deg (docs/time-domain.md)"
    )


def _complete(raw: Path, out: Path, what: str, starts: dict[str, float], outputs) -> None:
    """Copy the FMU, completing its modelDescription.xml (module notes)."""
    with zipfile.ZipFile(raw) as zin, zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as zout:
        for item in zin.infolist():
            data = zin.read(item.filename)
            if item.filename == "modelDescription.xml":
                data = _description(data, what, starts, outputs)
            elif "__pycache__" in item.filename:
                continue
            zout.writestr(item, data)


def _description(xml: bytes, what: str, starts: dict[str, float], outputs) -> bytes:
    root = ET.fromstring(xml)
    root.set("description", f"{root.get('description', '')}. Parameters: {what}.")
    root.set("generationTool", f"hydromount {__version__} with {root.get('generationTool')}")
    variables = root.find("ModelVariables")
    index = {sv.get("name"): i + 1 for i, sv in enumerate(variables)}
    units = {**_UNITS, **{o.name: o.unit for o in outputs}}
    for sv in variables:
        if sv.get("name") in units:
            sv[0].set("unit", units[sv.get("name")])
        if sv.get("name") in starts:  # pythonfmu writes 16 digits; a double needs 17
            sv[0].set("start", repr(starts[sv.get("name")]))
    definitions = ET.Element("UnitDefinitions")
    for unit in dict.fromkeys(units.values()):
        ET.SubElement(ET.SubElement(definitions, "Unit", name=unit), "BaseUnit", _BASE_UNITS[unit])
    # UnitDefinitions come before LogCategories and ModelVariables (FMI 2.0 schema order)
    root.insert(list(root).index(root.find("CoSimulation")) + 1, definitions)
    structure = root.find("ModelStructure")
    for child in list(structure):
        structure.remove(child)
    out_el = ET.SubElement(structure, "Outputs")
    initial = ET.SubElement(structure, "InitialUnknowns")
    for o in outputs:
        # F_T, p1 depend on x directly (and on the state); x_d, n on the state only (an empty
        # list: none of the inputs)
        deps = (
            {"dependencies": str(index["x"]), "dependenciesKind": "dependent"}
            if o.direct
            else {"dependencies": "", "dependenciesKind": ""}
        )
        ET.SubElement(out_el, "Unknown", index=str(index[o.name]), **deps)
        ET.SubElement(initial, "Unknown", index=str(index[o.name]))
    return parseString(ET.tostring(root, "utf-8")).toprettyxml(indent="  ", encoding="UTF-8")
