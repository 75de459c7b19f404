"""Design studies and tuning on top of the simulator.

- :func:`read_study` — a STUDY.toml: base set, frequency × amplitude map, variants (a full
  factorial and/or a seeded Latin hypercube over dotted names).
- :func:`run_study` — each variant's map as one task (serially, a local pool, a Dask
  LocalCluster or an existing Dask cluster); results per variant written atomically, so a rerun
  resumes; ``results.parquet``, ``results.csv``, ``study.toml`` and a figure.
- :func:`tune` — bounded least squares on design values to meet targets such as the peak loss
  frequency, with the sensitivity matrix.

Layer: on :mod:`hydromount.simulate` (like :mod:`hydromount.compare`); never imports identify.
"""

from .run import StudyResult, run_study
from .spec import StudySpec, Variant, read_study
from .targets import Target, evaluate_targets, parse_target
from .tune import TuneResult, tune
from .variants import factorial, latin_hypercube

__all__ = [
    "StudyResult",
    "StudySpec",
    "Target",
    "TuneResult",
    "Variant",
    "evaluate_targets",
    "factorial",
    "latin_hypercube",
    "parse_target",
    "read_study",
    "run_study",
    "tune",
]
