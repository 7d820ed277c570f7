"""Reference solutions from SciPy's DOP853 for the integrator's cross-validation tests.

Writes crates/maglaunch-ode/tests/data/scipy_dop853_vdp.csv: the Van der Pol oscillator
    x' = v,  v' = mu (1 - x^2) v - x,   mu = 2,  x(0) = 2, v(0) = 0,
sampled at t = 0, 0.5, ..., 20 by solve_ivp(method="DOP853", rtol=1e-12, atol=1e-12,
dense_output=False, t_eval=...). Run once with `python3 tools/scipy_reference.py`; the CSV
is committed and the tests never run Python.
"""
import numpy as np
import scipy
from scipy.integrate import solve_ivp

MU = 2.0

def vdp(t, y):
    return [y[1], MU * (1.0 - y[0] ** 2) * y[1] - y[0]]

t_eval = np.linspace(0.0, 20.0, 41)
sol = solve_ivp(vdp, (0.0, 20.0), [2.0, 0.0], method="DOP853", rtol=1e-12, atol=1e-12, t_eval=t_eval)
assert sol.success
with open("crates/maglaunch-ode/tests/data/scipy_dop853_vdp.csv", "w") as f:
    f.write(f"# scipy {scipy.__version__} solve_ivp DOP853 rtol=1e-12 atol=1e-12, Van der Pol mu=2, y0=(2,0); nfev={sol.nfev}\n")
    f.write("t_s,x,v\n")
    for t, x, v in zip(sol.t, sol.y[0], sol.y[1]):
        f.write(f"{float(t)!r},{float(x)!r},{float(v)!r}\n")
print("nfev", sol.nfev)
