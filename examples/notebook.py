"""A notebook session with hydromount: fit the bench tests, build the mount, sweep it, plot.

Run it as a script (``python examples/notebook.py``) or paste the cells into a notebook; the
test suite runs it (tests/test_examples.py), so it cannot rot.  The bench files are the
package's synthetic samples; a lab's own CSV or xlsx exports go in their place.
"""

# %% fit the four bench tests (CSV or xlsx paths, one file or a list)
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # no display needed; drop this line in a notebook
import matplotlib.pyplot as plt

import hydromount
from hydromount import build_params, fit_compliance, fit_rubber, fit_track, sweep

samples = Path(hydromount.__file__).parent / "datasets" / "data" / "samples"
upper = fit_compliance(samples / "compliance-upper.csv")
lower = fit_compliance(samples / "compliance-lower.csv")
track = fit_track([samples / "track-N1.csv", samples / "track-N2.csv"])
rubber = fit_rubber(samples / "rubber.csv")
print(upper)  # ComplianceFit(chamber='upper', law='p − p_atm [kPa] = ...', rows_used=98, ...)
print(upper.to_pandas().head())  # volume [cc], p_gauge [kPa], residual [kPa], run

# %% build the mount from the fit results (fragment files or tables work too)
mount = build_params(upper, lower, track, rubber, preload_N=-1200.0, name="my mount")
print(mount.provenance["metadata"]["upper"]["specimen"])  # the test files' metadata travel

# %% sweep: frequencies [Hz] x amplitudes [mm], as on the command line
result = sweep(mount, [5, 10, 15, 20, 30], [0.5, 1.0])
table = result.to_pandas()  # the sweep CSV's columns: frequency [Hz], amplitude [mm], K [N/mm]
print(table[["frequency [Hz]", "amplitude [mm]", "K [N/mm]", "phi_K [deg]"]])

# %% plot K and phi_K against frequency, one line per amplitude
fig, (ax_k, ax_phi) = plt.subplots(2, 1, sharex=True)
for amplitude, group in table.groupby("amplitude [mm]"):
    ax_k.plot(group["frequency [Hz]"], group["K [N/mm]"], marker="o", label=f"X = {amplitude} mm")
    ax_phi.plot(group["frequency [Hz]"], group["phi_K [deg]"], marker="o")
ax_k.set_ylabel("K [N/mm]")
ax_phi.set_ylabel("phi_K [deg]")
ax_phi.set_xlabel("frequency [Hz]")
ax_k.legend()
fig.savefig(Path(__file__).with_suffix(".png") if __name__ == "__main__" else "sweep.png")
