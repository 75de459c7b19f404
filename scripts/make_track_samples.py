"""Write the sample track CSVs that ship with the package (synthetic, Table 1's four paths).

Run from the repository root:  ``python scripts/make_track_samples.py``.  The files go to
``hydromount/datasets/data/samples/`` and are marked ``# synthetic: true`` with their true law.
"""

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from hydromount.datasets.synthetic.track import write_paper_track_samples  # noqa: E402

if __name__ == "__main__":
    for p in write_paper_track_samples(ROOT / "hydromount" / "datasets" / "data" / "samples"):
        print(p.relative_to(ROOT))
