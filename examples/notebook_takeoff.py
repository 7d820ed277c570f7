# %% [markdown]
# # The calm takeoff from Python
#
# Runs the paper's calm takeoff (section 5.1), plots the separation, then a 200-run Monte
# Carlo over UAV mass, thrust, cart CoM and a steady head- or tailwind, and the histogram of the separation airspeed's
# margin over the stall speed. Runs as a plain script (figures into the directory given as
# its argument, default `out/notebook`) or cell by cell in a notebook (`# %%` cells).
#
#     pip install target/wheels/maglaunch-*.whl matplotlib   # or: maturin develop
#     python examples/notebook_takeoff.py out/notebook

# %%
import sys
from pathlib import Path

import matplotlib

if "ipykernel" not in sys.modules:
    matplotlib.use("Agg")  # a plain script: files, no window
import matplotlib.pyplot as plt
import numpy as np

import maglaunch

out = Path(sys.argv[1] if len(sys.argv) > 1 and not sys.argv[1].startswith("-") else "out/notebook")
out.mkdir(parents=True, exist_ok=True)

# %% The calm takeoff
run = maglaunch.run("paper-takeoff-calm")
sep = run.summary["separation"]
print(f"separation ({sep['reason']}) at {sep['t_s']:.4f} s: {sep['airspeed_m_s']:.2f} m/s airspeed, "
      f"{sep['distance_m']:.2f} m along the track, peak {sep['peak_accel_g']:.3f} g")

ts = run.timeseries
t = ts["t_s"]
fig, (ax_h, ax_v) = plt.subplots(2, 1, sharex=True, figsize=(7, 5.5))
ax_h.plot(t, ts["uav_h_m"], label="UAV")
ax_h.plot(t, ts["cart_h_m"], label="cart")
ax_h.set_ylabel("height above the track [m]")
ax_v.plot(t, ts["uav_airspeed_m_s"], label="UAV airspeed")
ax_v.plot(t, ts["cart_vx_m_s"], label="cart speed")
ax_v.set_ylabel("speed [m/s]")
ax_v.set_xlabel("t [s]")
for ax in (ax_h, ax_v):
    ax.axvline(sep["t_s"], color="k", lw=0.8, ls="--")
    ax.legend(loc="upper left")
ax_h.annotate(f"separation {sep['t_s']:.3f} s", (sep["t_s"], 0), xytext=(8, 20),
              textcoords="offset points")
fig.suptitle("paper-takeoff-calm")
fig.tight_layout()
fig.savefig(out / "takeoff.png", dpi=120)

# %% A 200-run Monte Carlo
dispersions = [
    {"path": "uav.mass_kg", "normal": {"sd": 0.0127, "lo": 1.2319, "hi": 1.3081}},
    {"path": "motor.thrust_profile.0.thrust_n", "normal": {"sd": 0.8333, "lo": 47.5, "hi": 52.5}},
    {"path": "cart.com.x_m", "uniform": {"lo": -0.005, "hi": 0.005}},
    {"path": "wind.constant_m_s.0", "uniform": {"lo": -5.0, "hi": 5.0}},  # head- to tailwind
]
runs, stats = maglaunch.mc("paper-takeoff-calm", runs=200, seed=2023, dispersions=dispersions)
margin = np.asarray(runs["sep_airspeed_over_stall"], dtype=float)
m = stats["metrics"]["sep_airspeed_over_stall"]
print(f"{stats['completed']} of {stats['runs']} runs completed; airspeed / stall speed: "
      f"mean {m['mean']:.4f}, sd {m['sd']:.4f}, p1 {m['percentiles']['p1']:.4f}")
for name, rho in sorted(stats["sensitivity"].get("sep_airspeed_over_stall", {}).items(),
                        key=lambda kv: -abs(kv[1] or 0)):
    print(f"  Spearman rank correlation with {name}: {rho:+.3f}")

fig, ax = plt.subplots(figsize=(7, 4))
finite = margin[np.isfinite(margin)]
ax.hist(finite, bins=25, color="tab:blue", alpha=0.8)
ax.set_xlabel("separation airspeed / stall speed")
ax.set_ylabel("runs")
below = int((finite < 1.3).sum())
ax.set_title(f"paper-takeoff-calm, 200 runs: mass, thrust, CoM, wind scattered\n"
             f"{below} runs below 1.3 x stall speed (lowest {finite.min():.3f})", fontsize=10)
fig.tight_layout()
fig.savefig(out / "margin_histogram.png", dpi=120)
print(f"wrote {out / 'takeoff.png'} and {out / 'margin_histogram.png'}")
