"""The study's figures from Python: the half car on the gravel at 5, 10 and
20 m/s, passive and with the active suspension (docs/paper.md has the same
figures from the command line).

    .venv/bin/python examples/study_figures.py [OUTPUT_DIR]

Writes zc_speeds.png (z_c over the last 0.2 s at each speed, passive and
active) and zc_peaks.png (peak |z_c| against speed), and prints the table.
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only: runs without a display (CI executes this script)
import matplotlib.pyplot as plt

import gravelsim

ROOT = Path(__file__).resolve().parent.parent
out = Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "out" / "python"
out.mkdir(parents=True, exist_ok=True)

car = gravelsim.load(ROOT / "netlists" / "halfcar_active.net")
speeds = [5, 10, 20]
frame = gravelsim.sweep(car, {"active": [0, 1], "speed": speeds})
print(frame.to_string(index=False))

fig, axes = plt.subplots(len(speeds), 1, figsize=(7, 8), sharex=True)
for ax, speed in zip(axes, speeds):
    for active, label in ((0, "passive"), (1, "active")):
        r = car.run({"speed": speed, "active": active})
        tail = r.time >= r.time[-1] - 0.2
        ax.plot(r.time[tail], r["zc"][tail] * 1e3, label=label)
    ax.set_ylabel("z_c (mm)")
    ax.set_title(f"{speed} m/s (gravel at {speed / 0.25:g} Hz)")
    ax.legend(loc="upper right")
axes[-1].set_xlabel("time (s)")
fig.tight_layout()
fig.savefig(out / "zc_speeds.png", dpi=120)

fig, ax = plt.subplots(figsize=(6, 4))
for active, label in ((0, "passive"), (1, "active")):
    rows = frame[frame["active"] == active]
    ax.plot(rows["speed"], rows["zc_max"] * 1e3, "o-", label=label)
ax.set_xlabel("speed (m/s)")
ax.set_ylabel("peak |z_c| (mm)")
ax.set_yscale("log")
ax.legend()
fig.tight_layout()
fig.savefig(out / "zc_peaks.png", dpi=120)
print(f"wrote {out / 'zc_speeds.png'} and {out / 'zc_peaks.png'}")
