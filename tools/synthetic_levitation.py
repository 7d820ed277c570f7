"""Synthetic force-gap measurements for `maglaunch fit levitation` (the paper's raw data are not
public). Writes reference/synthetic-levitation/measurements.csv from known laws with noise:

  ZFC: F = F0 exp(-g / lambda),                          F0 = 28.42 N, lambda = 3.131 mm
  FC at d_FC = 3 mm: F = F0 [exp(-g/l) - exp(-(g + z0)/(2 l))],  z0 = 5.2 mm

gaps 1.0 to 20.0 mm (ZFC) and 1.0 to 15.0 mm (FC) every 0.25 mm, Gaussian noise sigma 0.03 N
(numpy default_rng(2883)). Run once: `python3 tools/synthetic_levitation.py`.
"""
import numpy as np

F0, LAM, Z0, SIGMA = 28.42, 3.131, 5.2, 0.03
rng = np.random.default_rng(2883)
rows = []
for g in np.arange(1.0, 20.0001, 0.25):
    rows.append((g, F0 * np.exp(-g / LAM) + rng.normal(0, SIGMA), "zfc"))
for g in np.arange(1.0, 15.0001, 0.25):
    f = F0 * (np.exp(-g / LAM) - np.exp(-(g + Z0) / (2 * LAM)))
    rows.append((g, f + rng.normal(0, SIGMA), "3.0"))
with open("reference/synthetic-levitation/measurements.csv", "w") as out:
    out.write("# SYNTHETIC data from tools/synthetic_levitation.py (known laws + noise), not measurements\n")
    out.write("gap_mm,force_n,cooling\n")
    for g, f, c in rows:
        out.write(f"{g:.2f},{f:.4f},{c}\n")
