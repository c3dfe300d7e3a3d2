"""Sweep the drop height for the stiff and the b-SEA BioBiped robots and plot each robot's
peak gearbox torque against height, with the gearbox's 12 N m short-term limit.

    python3 drop_sweep.py [OUT.png]
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import sprung  # noqa: E402

heights = np.linspace(0.02, 0.30, 8)
fig, ax = plt.subplots(figsize=(3.5, 2.6))
for variant in ("stiff", "bsea"):
    peaks = [max(v for v in sprung.biobiped.drop(variant=variant, height=h, t_max=1.0)["peak_gearbox"].values()
                 if v is not None) for h in heights]
    ax.plot(100 * heights, peaks, "o-", label=variant)
    print(variant, " ".join("%.1f" % p for p in peaks))
ax.axhline(12.0, color="k", ls="--", lw=0.8, label="12 N m limit")
ax.set_xlabel("drop height [cm]")
ax.set_ylabel("peak gearbox torque [N m]")
ax.legend(frameon=False)
fig.tight_layout()
out = sys.argv[1] if len(sys.argv) > 1 else "drop_sweep.png"
fig.savefig(out, dpi=150)
print("wrote", out)
