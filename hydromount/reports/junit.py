"""The report as JUnit XML, the format CI servers read (Jenkins, GitLab, GitHub actions).

One ``<testsuite>`` named after the manifest's title, one ``<testcase>`` per case
(``classname`` the title, ``name`` the case, ``time`` its seconds): a failed case holds a
``<failure>`` listing the thresholds it failed, a case that could not run an ``<error>`` with
its message.  A passed case's scores are in its ``<system-out>``.
"""

from __future__ import annotations

import datetime as _dt
import re
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

from .. import __version__
from .render import ERROR, FAIL, written
from .scoretable import PathNames, flags, score_label

__all__ = ["check_junit_path", "junit_tree", "write_junit"]

#: Characters XML 1.0 does not allow (control characters other than tab, LF, CR).
#: What XML 1.0 cannot hold, even escaped (and lone surrogates, which no encoding writes).
_NOT_XML = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\ud800-\udfff\ufffe\uffff]")

#: The scores a test case's output lists (when the case has them).
_OUTPUT_SCORES = (
    "K_error_percent",
    "phi_error_deg",
    "F_T_fit_percent",
    "p1_fit_percent",
    "loop_area_error_percent",
    "K_error_rms_percent",
    "phi_error_rms_deg",
)


def _clean(text: str) -> str:
    return _NOT_XML.sub("?", text)


def junit_tree(result: Any) -> ET.ElementTree:
    """The JUnit XML tree of a :class:`~hydromount.reports.batch.ReportResult`."""
    manifest = result.manifest
    names = PathNames(manifest.path)
    outcomes = result.outcomes
    title = _clean(manifest.title)
    suites = ET.Element("testsuites", name=title)
    suite = ET.SubElement(
        suites,
        "testsuite",
        name=title,
        tests=str(len(outcomes)),
        failures=str(sum(o.state == FAIL for o in outcomes)),
        errors=str(sum(o.state == ERROR for o in outcomes)),
        skipped="0",
        time=f"{sum(o.seconds for o in outcomes):.3f}",
        timestamp=_dt.datetime.now(_dt.timezone.utc).replace(microsecond=0).isoformat(),
    )
    props = ET.SubElement(suite, "properties")
    ET.SubElement(props, "property", name="hydromount.version", value=__version__)
    ET.SubElement(props, "property", name="manifest", value=_clean(manifest.path.name))
    for t in manifest.thresholds.values():
        ET.SubElement(props, "property", name=f"threshold.{t.key}", value=f"{t.limit:g}")
    for o in outcomes:
        case = ET.SubElement(
            suite, "testcase", classname=title, name=_clean(o.name), time=f"{o.seconds:.3f}"
        )
        if o.state == FAIL:
            message = "; ".join(o.failures)
            node = ET.SubElement(case, "failure", message=_clean(message), type="threshold")
            node.text = _clean("\n".join(o.failures))
        elif o.state == ERROR:
            text = names.text(o.message or "unknown error")
            node = ET.SubElement(
                case, "error", message=_clean(text.split("\n")[0]), type="could-not-run"
            )
            node.text = _clean(text)
        lines = [f"measured: {names.name(o.measured)}", f"parameters: {names.name(o.params)}"]
        lines += [f"flag: {f}" for f in flags(o)]
        lines += [
            f"{score_label(k)} = {o.scores[k]:.4g}"
            for k in _OUTPUT_SCORES
            if isinstance(o.scores.get(k), float)
        ]
        ET.SubElement(case, "system-out").text = _clean("\n".join(lines))
    ET.indent(suites)
    return ET.ElementTree(suites)


def check_junit_path(path: str | Path) -> Path:
    """Make the JUnit file's folder; an :class:`InputError` naming the file if it cannot be."""
    from ..errors import InputError

    p = Path(path)
    try:
        p.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"cannot write the JUnit file: {exc.strerror or exc}", file=p) from None
    if p.is_dir():
        raise InputError("cannot write the JUnit file: it is a folder", file=p)
    return p


def write_junit(path: str | Path, result: Any) -> Path:
    """Write the JUnit XML of a report (under a temporary name, then renamed); returns the path.

    Raises
    ------
    InputError
        If the file cannot be written (its folder is made if missing).
    """
    from ..errors import InputError

    p = check_junit_path(path)
    try:
        with written(p) as tmp:
            junit_tree(result).write(tmp, encoding="utf-8", xml_declaration=True)
    except OSError as exc:
        raise InputError(f"cannot write the JUnit file: {exc.strerror or exc}", file=p) from None
    return p
