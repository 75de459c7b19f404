"""Join parameter fragments (chambers, track, rubber) into one validated parameter set.

What the bench tests cannot give — the trapped air V̄_air, the piston area A_p, the rubber's
k_r and b_r when there is no rubber test, the static load F̄ and the barometer p_atm — comes from
an option when one is given, else from the fragment when it holds it, else from the paper's
parameter set ``kim-singh-1993-N``; every such default is recorded in ``[provenance.defaults]``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ..datasets.paramfile import builtin_params, read_toml
from ..datasets.provenance import file_record, now_iso
from ..errors import InputError
from ..params import SCHEMA, Chamber, Fluid, MountParams, Rubber, TrackPath, split_within

__all__ = ["DEFAULTS_SET", "build_params"]

#: The built-in set whose values fill in what the bench cannot give.
DEFAULTS_SET = "kim-singh-1993-N"

Fragment = str | Path | Mapping[str, Any]
_SECTION = {
    "upper": "upper_chamber",
    "lower": "lower_chamber",
    "track": "track",
    "rubber": "rubber",
}

_ROLE = {
    "upper": ("an upper-chamber", "fit compliance"),
    "lower": ("a lower-chamber", "fit compliance"),
    "track": ("a track", "fit track"),
    "rubber": ("a rubber", "fit rubber"),
}


def _as_fragment(obj: Any, role: str) -> Fragment:
    """A fit result as the fragment its ``fit ... -o`` would write; files and tables as given."""
    from .fragments import rubber_fragment, track_fragment
    from .rubber import RubberFit
    from .track import TrackFit

    if isinstance(obj, (str, Path, Mapping)):
        return obj
    if hasattr(obj, "to_fragment"):  # ComplianceFit
        return obj.to_fragment()
    if isinstance(obj, RubberFit):
        return rubber_fragment(obj)
    if isinstance(obj, TrackFit):
        return track_fragment([obj])
    if isinstance(obj, (list, tuple)) and obj and all(isinstance(o, TrackFit) for o in obj):
        return track_fragment(list(obj))
    what, fit = _ROLE[role]
    raise InputError(
        f"{role}: expected {what} fragment (a file written by '{fit} -o', its table, or the "
        f"result of {fit.replace(' ', '_')}()), got {type(obj).__name__}"
    )


def _load(fragment: Fragment, role: str) -> tuple[dict[str, Any], str, dict[str, Any]]:
    """(data, name for errors, provenance record) of one fragment; checks its section."""
    if isinstance(fragment, Mapping):
        data, name, record = dict(fragment), f"<{role} fragment>", {}
    else:
        name = str(fragment)
        data = read_toml(fragment)
        record = file_record(fragment)
    schema = data.get("schema", SCHEMA)
    if schema != SCHEMA:
        raise InputError(f"schema {schema!r} is not supported: expected {SCHEMA!r}", file=name)
    section = _SECTION[role]
    if section not in data:
        have = ", ".join(f"[{k}]" for k, v in data.items() if isinstance(v, Mapping)) or "none"
        what, fit = _ROLE[role]
        raise InputError(
            f"not {what} fragment: it has no [{section}] section (its sections: {have}); "
            f"pass the file that '{fit}' wrote for it",
            file=name,
        )
    prov = data.get("provenance", {})
    if not isinstance(prov, Mapping):
        raise InputError("expected a table", file=name, key="provenance")
    return data, name, {**record, "provenance": dict(prov)}


def build_params(
    upper: Fragment | Any,
    lower: Fragment | Any,
    track: Fragment | Any,
    rubber: Fragment | Any | None = None,
    *,
    preload_N: float | None = None,
    p_atm_kPa: float | None = None,
    trapped_air_cc: float | None = None,
    piston_area_m2: float | None = None,
    name: str | None = None,
) -> MountParams:
    """One parameter set from the fragments of the bench fits.

    Parameters
    ----------
    upper, lower, track : path, mapping or fit result
        The fragments (files as written by ``fit compliance -o`` / ``fit track -o``, their
        tables as read by :func:`hydromount.datasets.read_toml`), or the fit results
        themselves (a ``ComplianceFit``; the list of ``TrackFit`` that ``fit_track`` returns).
    rubber : path, mapping or RubberFit, optional
        The ``fit rubber -o`` fragment; without it k_r and b_r are the paper's constants.
    preload_N : float, optional
        Static load F̄ (negative: compressive) [N].
    p_atm_kPa : float, optional
        Barometer [kPa].
    trapped_air_cc : float, optional
        Trapped air V̄_air of Eq. (26b) [cc].
    piston_area_m2 : float, optional
        Effective piston area A_p [m^2].
    name : str, optional
        The set's name.

    Returns
    -------
    MountParams
        Validated, with ``provenance`` joining each fragment's provenance (and the fragment
        files' own hashes) and listing every default used.

    Raises
    ------
    InputError
        A wrong fragment (e.g. a track fragment as ``upper``: naming the file and the missing
        section), an invalid entry (naming file and dotted key), or fragments whose fluid
        densities disagree.
    """
    paper = builtin_params(DEFAULTS_SET)
    frags = {"upper": upper, "lower": lower, "track": track}
    if rubber is not None:
        frags["rubber"] = rubber
    loaded = {role: _load(_as_fragment(f, role), role) for role, f in frags.items()}
    defaults: dict[str, Any] = {}
    options: dict[str, float] = {}

    def choose(key: str, option: float | None, from_fragment: float | None, paper_value: float):
        if option is not None:
            options[key] = float(option)
            return float(option)
        if from_fragment is not None:
            if isinstance(from_fragment, bool) or not isinstance(from_fragment, (int, float)):
                raise InputError(f"expected a number, got {from_fragment!r}", file=file, key=key)
            return float(from_fragment)
        defaults[key] = {"value": float(paper_value), "source": f"built-in {DEFAULTS_SET}"}
        return float(paper_value)

    data, file, _ = loaded["upper"]
    up = Chamber.from_dict(data["upper_chamber"], file, "upper_chamber")
    air = choose(
        "upper_chamber.trapped_air_cc",
        trapped_air_cc,
        up.trapped_air_cc,
        paper.upper_chamber.trapped_air_cc,
    )
    if not air > 0:
        raise InputError(
            f"trapped air {air} cc must be positive", key="upper_chamber.trapped_air_cc"
        )
    up_d = {**up.to_dict(), "trapped_air_cc": air}

    data, file, _ = loaded["lower"]
    low = Chamber.from_dict(data["lower_chamber"], file, "lower_chamber")

    data, file, _ = loaded["track"]
    tsec = data["track"]
    paths_raw = tsec.get("paths") if isinstance(tsec, Mapping) else None
    if not isinstance(paths_raw, list) or not paths_raw:
        raise InputError(
            "expected at least one [[track.paths]] entry", file=file, key="track.paths"
        )
    paths = [TrackPath.from_dict(p, file, f"track.paths.{i}") for i, p in enumerate(paths_raw)]

    density = _density(loaded, defaults, paper.fluid.density_kg_m3)

    if "rubber" in loaded:
        data, file, _ = loaded["rubber"]
        rsec, within = split_within(dict(data["rubber"]), "rubber")  # (the branches' keys)
        area = choose(
            "rubber.piston_area_m2",
            piston_area_m2,
            rsec.get("piston_area_m2"),
            paper.rubber.piston_area_m2,
        )
        rub = Rubber.from_dict({**rsec, "piston_area_m2": area}, file)
        rubber_d = {**rub.to_dict(), **{k: v for keys in within.values() for k, v in keys.items()}}
    else:
        area = choose("rubber.piston_area_m2", piston_area_m2, None, paper.rubber.piston_area_m2)
        for key in ("stiffness_N_m", "damping_N_s_m"):
            defaults[f"rubber.{key}"] = {
                "value": _plain(getattr(paper.rubber, key)),
                "source": f"built-in {DEFAULTS_SET} (no rubber fragment given)",
            }
        rub = Rubber(area, paper.rubber.stiffness_N_m, paper.rubber.damping_N_s_m)
        rubber_d = rub.to_dict()

    preload = choose("operating.preload_N", preload_N, None, paper.operating.preload_N)
    p_atm = choose("operating.p_atm_kPa", p_atm_kPa, None, paper.operating.p_atm_kPa)

    provenance: dict[str, Any] = {
        "built": now_iso(),
        "fragments": {role: rec for role, (_d, _f, rec) in loaded.items()},
        "defaults_from": DEFAULTS_SET,
        "defaults": defaults,
    }
    if options:
        provenance["options"] = options
    metadata = _test_metadata(loaded)
    if metadata:
        provenance["metadata"] = metadata
    d: dict[str, Any] = {
        "schema": SCHEMA,
        "fluid": {"density_kg_m3": density},
        "upper_chamber": up_d,
        "lower_chamber": low.to_dict(),
        "track": {"paths": [p.to_dict() for p in paths]},
        "rubber": rubber_d,
        "operating": {"preload_N": preload, "p_atm_kPa": p_atm},
        "provenance": provenance,
    }
    if name is not None:
        d["name"] = name
    return MountParams.from_dict(d)


def _test_metadata(loaded: dict) -> dict[str, Any]:
    """The test files' metadata of each fragment (specimen, operator, ...), by fragment role."""
    out: dict[str, Any] = {}
    for role, (_data, _file, rec) in loaded.items():
        prov = rec.get("provenance", {})
        for section in (prov, *(v for v in prov.values() if isinstance(v, Mapping))):
            md = section.get("metadata") if isinstance(section, Mapping) else None
            if isinstance(md, Mapping) and md:
                out[role] = dict(md)
                break
    return out


def _plain(v: Any) -> Any:
    return list(v) if isinstance(v, tuple) else float(v)


def _density(loaded: dict, defaults: dict, paper_value: float) -> float:
    """The fluid density: the fragments' (they must agree), else the paper's."""
    found: list[tuple[float, str]] = []
    for _role, (data, file, _rec) in loaded.items():
        if "fluid" in data:
            found.append((Fluid.from_dict(data["fluid"], file).density_kg_m3, file))
    for rho, file in found[1:]:
        if not math.isclose(rho, found[0][0], rel_tol=1e-9):
            raise InputError(
                f"density {rho:g} kg/m³ disagrees with {found[0][0]:g} kg/m³ in {found[0][1]}",
                file=file,
                key="fluid.density_kg_m3",
            )
    if found:
        return found[0][0]
    defaults["fluid.density_kg_m3"] = {"value": paper_value, "source": f"built-in {DEFAULTS_SET}"}
    return paper_value
