#!/usr/bin/env python3
"""The JSBSim side of issue 26's cross-check: the Bullit under maglaunch's autopilot, flown in
JSBSim (the PyPI package) from the same scenario files, written as reference CSVs.

    python3 tools/jsbsim_autopilot.py [--maglaunch target/release/maglaunch]
                                      [--cases reference/jsbsim-autopilot]

For each `*.toml` free-flight scenario in the cases folder it
1. resolves the scenario with maglaunch (`maglaunch run` writes the scenario with every default
   filled in: the Bullit's coefficients, inertia, actuators and gains are read from there, so
   nothing is transcribed by hand; maglaunch's own trajectory is not read);
2. writes a JSBSim aircraft of the same UAV:
   - mass and inertia (`negated_crossproduct_inertia="false"`: ixz = int x z dm, as ours);
   - the aerodynamic model of `models/uav_aero.rs`, term by term, as JSBSim functions of
     `aero/alpha-rad`, `aero/beta-rad`, `aero/qbar-psf`, the body components of the air's
     velocity and the body rates, with forces on the body X, Y, Z axes and moments about the
     aerodynamic reference point, put at the CG;
   - the propeller law of `models/uav_thrust.rs` as a body-X force through the CG;
   - the autopilot of `models/autopilot.rs` and the actuators of `models/actuators.rs` in the
     flight control system: each loop a JSBSim `pid` for the proportional and rate terms (the
     rate fed through `pvdot`: derivative on the measurement), a `pid` as the integrator of
     `ki e + (u_s - u) / T_t` (back-calculation anti-windup) and a `summer` with `clipto` for the
     saturated output; each surface and the throttle a JSBSim `actuator` with `lag` 1/tau, its
     `rate_limit` and `clipto`;
   - a planet on which the flat, non-rotating Earth of maglaunch is the limit: spherical, not
     rotating, of 1e8 m radius, GM set so that gravity at the surface is the scenario's g;
3. flies it from the scenario's initial state for `t_end_s` at 2 kHz (Adams-Bashforth 4 for
   every state), and again at 1 kHz to show the time step does not matter;
4. writes `NAME.csv` beside the scenario: `t_s, pitch_rad, airspeed_m_s, h_m, q_rad_s,
   alpha_rad, elevator_rad, throttle` at the scenario's output rate, under comment lines
   that give the provenance.

Differences that remain by design (the cases keep clear of them; the test checks that they
do): JSBSim's actuator rate-limits the lag's output (ours limits the lag's rate) and clips the
output (ours clamps the command); its sensed values are one frame old.
"""

import argparse
import hashlib
import math
import pathlib
import subprocess
import sys
import tempfile
import tomllib

import jsbsim

FT = 0.3048  # m per ft
LBF = 4.4482216152605  # N per lbf
DT_S = 1.0 / 2000.0
PLANET_RADIUS_M = 1.0e8


def prop(name, sign=1.0):
    return f"<property>{'-' if sign < 0 else ''}{name}</property>"


def product(*terms):
    return "<product>" + "".join(terms) + "</product>"


def value(x):
    return f"<value>{x!r}</value>"


def aerodynamics(a, density_note):
    """The coefficient model of models/uav_aero.rs as JSBSim functions."""
    m, a0 = a["stall_blend_per_rad"], a["stall_alpha_rad"]
    alpha, beta = prop("aero/alpha-rad"), prop("aero/beta-rad")
    p_hat = product(prop("velocities/p-aero-rad_sec"), prop("aero/bi2vel"))
    q_hat = product(prop("velocities/q-aero-rad_sec"), prop("aero/ci2vel"))
    r_hat = product(prop("velocities/r-aero-rad_sec"), prop("aero/bi2vel"))
    de, da, dr = prop("fcs/elevator-pos-rad"), prop("fcs/aileron-pos-rad"), prop("fcs/rudder-pos-rad")
    qs = prop("aero/qbar-psf") + prop("metrics/Sw-sqft")

    def fn(name, body):
        return f'<function name="{name}"><description>{name}</description>{body}</function>\n'

    e1 = f"<exp>{product(value(-m), f'<difference>{alpha}{value(a0)}</difference>')}</exp>"
    e2 = f"<exp>{product(value(m), f'<sum>{alpha}{value(a0)}</sum>')}</exp>"
    sigma = (
        f"<quotient><sum>{value(1.0)}{e1}{e2}</sum>"
        f"{product(f'<sum>{value(1.0)}{e1}</sum>', f'<sum>{value(1.0)}{e2}</sum>')}</quotient>"
    )
    linear = (
        f"<sum>{value(a['cl0'])}{product(value(a['cl_alpha']), alpha)}"
        f"{product(value(a['cl_q']), q_hat)}{product(value(a['cl_de']), de)}</sum>"
    )
    sin_a, cos_a = f"<sin>{alpha}</sin>", f"<cos>{alpha}</cos>"
    plate = product(value(2.0), f"<sign>{alpha}</sign>", sin_a, sin_a, cos_a)
    sig = prop("aero/ml/sigma")
    cl = f"<sum>{product(f'<difference>{value(1.0)}{sig}</difference>', linear)}{product(sig, plate)}</sum>"
    cl_p = prop("aero/ml/cl")
    cd = (
        f"<sum>{value(a['cd0'])}{product(value(a['k_induced']), cl_p, cl_p)}"
        f"{product(value(a['cd_de2']), de, de)}</sum>"
    )
    cy = f"<sum>{product(value(a['cy_beta']), beta)}{product(value(a['cy_dr']), dr)}</sum>"
    cm = (
        f"<sum>{value(a['cm0'])}{product(value(a['cm_alpha']), alpha)}"
        f"{product(value(a['cm_q']), q_hat)}{product(value(a['cm_de']), de)}</sum>"
    )
    croll = (
        f"<sum>{product(value(a['cl_beta']), beta)}{product(value(a['cl_p']), p_hat)}"
        f"{product(value(a['cl_r']), r_hat)}{product(value(a['cl_da']), da)}"
        f"{product(value(a['cl_dr']), dr)}</sum>"
    )
    cn = (
        f"<sum>{product(value(a['cn_beta']), beta)}{product(value(a['cn_p']), p_hat)}"
        f"{product(value(a['cn_r']), r_hat)}{product(value(a['cn_da']), da)}"
        f"{product(value(a['cn_dr']), dr)}</sum>"
    )
    vt = prop("velocities/vt-fps")
    unit = {c: f"<quotient>{prop(f'velocities/{c}-aero-fps')}{vt}</quotient>" for c in "uvw"}
    cd_p, cy_p = prop("aero/ml/cd"), prop("aero/ml/cy")
    # F = qbar S (-CD V^ + CL (sin a, 0, -cos a) + CY y^), lbf on the body axes.
    fx = product(qs, f"<sum>{product(value(-1.0), cd_p, unit['u'])}{product(cl_p, sin_a)}</sum>")
    fy = product(qs, f"<sum>{product(value(-1.0), cd_p, unit['v'])}{cy_p}</sum>")
    fz = product(qs, f"<sum>{product(value(-1.0), cd_p, unit['w'])}{product(value(-1.0), cl_p, cos_a)}</sum>")
    # T = T_s max(0, dt^2 - (u_a / V_p)^2), u_a = max(0, V cos a cos b) = max(0, u), in lbf.
    ua = f"<max>{value(0.0)}{product(prop('velocities/u-aero-fps'), value(FT))}</max>"
    ratio = f"<quotient>{ua}{value(a['_pitch_speed_m_s'])}</quotient>"
    thrust = product(
        value(a["_static_thrust_n"] / LBF),
        f"<max>{value(0.0)}<difference>{product(prop('fcs/throttle-pos'), prop('fcs/throttle-pos'))}"
        f"{product(ratio, ratio)}</difference></max>",
    )
    bw, cw = prop("metrics/bw-ft"), prop("metrics/cbarw-ft")
    return (
        f"<aerodynamics>\n<!-- {density_note} -->\n"
        + fn("aero/ml/sigma", sigma)
        + fn("aero/ml/cl", cl)
        + fn("aero/ml/cd", cd)
        + fn("aero/ml/cy", cy)
        + fn("aero/ml/cm", cm)
        + fn("aero/ml/croll", croll)
        + fn("aero/ml/cn", cn)
        + fn("aero/ml/thrust-lbf", thrust)
        + '<axis name="X">'
        + fn("aero/force/X_aero", fx)
        + fn("aero/force/X_thrust", prop("aero/ml/thrust-lbf"))
        + "</axis>\n"
        + f'<axis name="Y">{fn("aero/force/Y_aero", fy)}</axis>\n'
        + f'<axis name="Z">{fn("aero/force/Z_aero", fz)}</axis>\n'
        + f'<axis name="ROLL">{fn("aero/moment/l_aero", product(qs, bw, prop("aero/ml/croll")))}</axis>\n'
        + f'<axis name="PITCH">{fn("aero/moment/m_aero", product(qs, cw, prop("aero/ml/cm")))}</axis>\n'
        + f'<axis name="YAW">{fn("aero/moment/n_aero", product(qs, bw, prop("aero/ml/cn")))}</axis>\n'
        + "</aerodynamics>\n"
    )


def pid_loop(name, error, rate, gains, limits, anti_windup):
    """One loop of models/autopilot.rs: u = kp e + I - kd y', u_s = clamp(u),
    dI/dt = ki e + (u_s - u) / T_t; the output property ap/NAME-u (saturated)."""
    kp, ki, kd = gains["kp"], gains["ki"], gains["kd"]
    tracking = gains.get("tracking_s") or (kp / ki if kp > 0 and ki > 0 else 1.0)
    lo, hi = limits
    pd_rate = f"<pvdot>{rate}</pvdot>" if rate else ""
    # The integral's rate uses the integral of the frame before (explicit Euler's order).
    unsat = f"<sum>{prop(f'ap/{name}-pd')}{prop(f'ap/{name}-int')}</sum>"
    back = (
        product(value(1.0 / tracking), f"<difference><min>{value(hi)}<max>{value(lo)}{unsat}</max></min>{unsat}</difference>")
        if anti_windup
        else value(0.0)
    )
    return f"""
  <pid name="ap/{name}-pd"><input>{error}</input><kp>{kp!r}</kp><kd>{-kd!r}</kd>{pd_rate}</pid>
  <fcs_function name="ap/{name}-int-rate"><function><sum>{product(value(ki), prop(error))}{back}</sum></function></fcs_function>
  <pid name="ap/{name}-int"><input>ap/{name}-int-rate</input><ki type="ab2">1.0</ki></pid>
  <summer name="ap/{name}-u"><input>ap/{name}-pd</input><input>ap/{name}-int</input>
    <clipto><min>{lo!r}</min><max>{hi!r}</max></clipto></summer>"""


def seen(act_min, act_max, trim, sign):
    a, b = (act_min - trim) * sign, (act_max - trim) * sign
    return min(a, b), max(a, b)


def signum(x):
    # Rust's f64::signum: +1 for +0.0.
    return -1.0 if x < 0 else 1.0


def flight_control(u):
    ap, act, aero = u["autopilot"], u["actuators"], u["aero"]
    trim = {
        "elevator": math.radians(u["elevator_deg"]),
        "aileron": math.radians(u["aileron_deg"]),
        "rudder": math.radians(u.get("rudder_deg", 0.0)),
        "throttle": u["propulsion"]["throttle"],
    }
    signs = {"elevator": signum(aero["cm_de"]), "aileron": signum(aero["cl_da"]), "rudder": signum(aero["cn_dr"])}
    servo = {k: (math.radians(act[k]["min_deg"]), math.radians(act[k]["max_deg"])) for k in ("elevator", "aileron", "rudder")}
    aw = ap["anti_windup"]
    # Before engagement (during JSBSim's initialisation, whose first actuator frame takes the
    # command without lag) the commands are the trims, as in models/autopilot.rs.
    out = ['<flight_control name="maglaunch autopilot">', '<property value="0">ap/engaged</property>']
    out.append('<channel name="sensors">')
    out.append('<pure_gain name="ap/height-m"><input>position/h-sl-ft</input><gain>0.3048</gain></pure_gain>')
    out.append('<pure_gain name="ap/climb-rate-m_s"><input>velocities/h-dot-fps</input><gain>0.3048</gain></pure_gain>')
    out.append('<pure_gain name="ap/airspeed-m_s"><input>velocities/vt-fps</input><gain>0.3048</gain></pure_gain>')
    out.append("</channel>")
    out.append('<channel name="outer loops">')
    climb = math.radians(ap["climb_pitch_deg"])
    if ap.get("altitude_m") is not None:
        out.append(
            f'<summer name="ap/altitude-error"><input>-ap/height-m</input><bias>{ap["altitude_m"]!r}</bias></summer>'
        )
        out.append(
            pid_loop("altitude", "ap/altitude-error", "ap/climb-rate-m_s", ap["altitude"], (math.radians(ap["min_pitch_deg"]), climb), aw)
        )
        pitch_cmd = "ap/altitude-u"
    else:
        out.append(f'<fcs_function name="ap/pitch-cmd"><function>{value(climb)}</function></fcs_function>')
        pitch_cmd = "ap/pitch-cmd"
    if ap.get("airspeed_m_s") is not None:
        out.append(
            f'<summer name="ap/airspeed-error"><input>-ap/airspeed-m_s</input><bias>{ap["airspeed_m_s"]!r}</bias></summer>'
        )
        t0 = trim["throttle"]
        out.append(pid_loop("airspeed", "ap/airspeed-error", None, ap["airspeed"], (-t0, 1.0 - t0), aw))
        out.append(
            f'<fcs_function name="ap/throttle-cmd"><function><sum>{value(t0)}'
            f'{product(prop("ap/airspeed-u"), prop("ap/engaged"))}</sum></function></fcs_function>'
        )
    else:
        out.append(f'<fcs_function name="ap/throttle-cmd"><function>{value(trim["throttle"])}</function></fcs_function>')
    if ap.get("heading") is not None:
        sys.exit("heading hold: not in this cross-check")
    out.append("</channel>")
    out.append('<channel name="inner loops">')
    out.append(f'<summer name="ap/pitch-error"><input>{pitch_cmd}</input><input>-attitude/theta-rad</input></summer>')
    out.append(
        pid_loop("pitch", "ap/pitch-error", "velocities/q-rad_sec", ap["pitch"], seen(*servo["elevator"], trim["elevator"], signs["elevator"]), aw)
    )
    out.append(f'<summer name="ap/roll-error"><input>-attitude/phi-rad</input></summer>')
    out.append(
        pid_loop("roll", "ap/roll-error", "velocities/p-rad_sec", ap["roll"], seen(*servo["aileron"], trim["aileron"], signs["aileron"]), aw)
    )
    out.append(
        f'<fcs_function name="ap/elevator-cmd"><function><sum>{value(trim["elevator"])}'
        f'{product(value(signs["elevator"]), prop("ap/pitch-u"), prop("ap/engaged"))}</sum></function></fcs_function>'
    )
    out.append(
        f'<fcs_function name="ap/aileron-cmd"><function><sum>{value(trim["aileron"])}'
        f'{product(value(signs["aileron"]), prop("ap/roll-u"), prop("ap/engaged"))}</sum></function></fcs_function>'
    )
    out.append(
        f'<fcs_function name="ap/rudder-cmd"><function><sum>{value(trim["rudder"])}'
        f'{product(value(-signs["rudder"] * ap["yaw_damper_s"]), prop("velocities/r-rad_sec"), prop("ap/engaged"))}</sum></function></fcs_function>'
    )
    out.append("</channel>")
    out.append('<channel name="actuators">')
    for k in ("elevator", "aileron", "rudder"):
        s = act[k]
        out.append(
            f'<actuator name="fcs/{k}-actuator"><input>ap/{k}-cmd</input><lag>{1.0 / s["time_constant_s"]!r}</lag>'
            f'<rate_limit>{math.radians(s["rate_deg_s"])!r}</rate_limit>'
            f"<clipto><min>{servo[k][0]!r}</min><max>{servo[k][1]!r}</max></clipto>"
            f"<output>fcs/{k}-pos-rad</output></actuator>"
        )
    t = act["throttle"]
    out.append(
        f'<actuator name="fcs/throttle-actuator"><input>ap/throttle-cmd</input><lag>{1.0 / t["time_constant_s"]!r}</lag>'
        f'<rate_limit>{t["rate_per_s"]!r}</rate_limit><clipto><min>0.0</min><max>1.0</max></clipto>'
        "<output>fcs/throttle-pos</output></actuator>"
    )
    out.append("</channel></flight_control>")
    return "\n".join(out) + "\n"


def aircraft(cfg):
    u, sim = cfg["uav"], cfg["simulation"]
    if sim["site_altitude_m"] != 0.0:
        sys.exit("site altitude: the cross-check flies at sea level + height")
    aero = dict(u["aero"])
    aero["_static_thrust_n"] = u["propulsion"]["static_thrust_n"]
    aero["_pitch_speed_m_s"] = u["propulsion"]["pitch_speed_m_s"]
    i = u["inertia_kg_m2"]
    g = sim["gravity_m_s2"]
    gm = g * PLANET_RADIUS_M**2
    return f"""<?xml version="1.0"?>
<fdm_config name="bullit" version="2.0" release="PRODUCTION">
<fileheader><author>tools/jsbsim_autopilot.py (maglaunch)</author>
<description>The Bullit of maglaunch's scenario {cfg['name']}, for the autopilot cross-check</description></fileheader>
<planet name="flat limit">
  <semimajor_axis unit="M">{PLANET_RADIUS_M!r}</semimajor_axis>
  <semiminor_axis unit="M">{PLANET_RADIUS_M!r}</semiminor_axis>
  <rotation_rate unit="RAD/SEC">0.0</rotation_rate>
  <GM unit="FT3/SEC2">{gm / FT**3!r}</GM>
  <J2>0.0</J2>
</planet>
<metrics>
  <wingarea unit="M2">{aero['wing_area_m2']!r}</wingarea>
  <wingspan unit="M">{aero['span_m']!r}</wingspan>
  <chord unit="M">{aero['chord_m']!r}</chord>
  <htailarea unit="M2">0</htailarea><htailarm unit="M">0</htailarm>
  <vtailarea unit="M2">0</vtailarea><vtailarm unit="M">0</vtailarm>
  <location name="AERORP" unit="M"><x>0</x><y>0</y><z>0</z></location>
  <location name="EYEPOINT" unit="M"><x>0</x><y>0</y><z>0</z></location>
  <location name="VRP" unit="M"><x>0</x><y>0</y><z>0</z></location>
</metrics>
<mass_balance negated_crossproduct_inertia="false">
  <ixx unit="KG*M2">{i['xx']!r}</ixx><iyy unit="KG*M2">{i['yy']!r}</iyy><izz unit="KG*M2">{i['zz']!r}</izz>
  <ixy unit="KG*M2">{i['xy']!r}</ixy><ixz unit="KG*M2">{i['xz']!r}</ixz><iyz unit="KG*M2">{i['yz']!r}</iyz>
  <emptywt unit="KG">{u['mass_kg']!r}</emptywt>
  <location name="CG" unit="M"><x>0</x><y>0</y><z>0</z></location>
</mass_balance>
<ground_reactions/>
{flight_control(u)}
{aerodynamics(aero, "models/uav_aero.rs and models/uav_thrust.rs, term by term")}
</fdm_config>
"""


COLUMNS = ["t_s", "pitch_rad", "airspeed_m_s", "h_m", "q_rad_s", "alpha_rad", "elevator_rad", "throttle"]


def fly(root, cfg, dt_s):
    ff, sim = cfg["free_flight"], cfg["simulation"]
    fdm = jsbsim.FGFDMExec(str(root), None)
    fdm.set_debug_level(0)
    fdm.disable_output()
    fdm.set_dt(dt_s)  # before the model: its FCS components take their time step at load
    if not fdm.load_model("bullit"):
        sys.exit("JSBSim did not load the aircraft")
    for name in ("rate/rotational", "rate/translational", "position/rotational", "position/translational"):
        fdm[f"simulation/integrator/{name}"] = 5  # Adams-Bashforth 4
    fdm["simulation/gravity-model"] = 0
    if any(ff["rates_deg_s"]) or ff["roll_deg"] or ff["yaw_deg"] or ff["velocity_m_s"][1]:
        sys.exit("the cross-check starts wings level, heading north, with no rates")
    fdm["ic/lat-geod-deg"] = 0.0
    fdm["ic/long-gc-deg"] = 0.0
    fdm["ic/h-sl-ft"] = ff["height_m"] / FT
    fdm["ic/psi-true-rad"] = 0.0
    fdm["ic/phi-rad"] = 0.0
    fdm["ic/theta-rad"] = math.radians(ff["pitch_deg"])
    vx, _, vup = ff["velocity_m_s"]
    fdm["ic/vn-fps"] = vx / FT
    fdm["ic/ve-fps"] = 0.0
    fdm["ic/vd-fps"] = -vup / FT
    fdm["ic/p-rad_sec"] = fdm["ic/q-rad_sec"] = fdm["ic/r-rad_sec"] = 0.0
    if not fdm.run_ic():
        sys.exit("JSBSim refused the initial conditions")
    fdm["ap/engaged"] = 1.0  # the autopilot engages at t = 0 (inhibit_s = 0)
    every = round(1.0 / (sim["output_rate_hz"] * dt_s))
    steps = round(sim["t_end_s"] / dt_s)
    rows = []
    for k in range(steps + 1):
        if k % every == 0:
            rows.append(
                [
                    k * dt_s,
                    fdm["attitude/theta-rad"],
                    fdm["velocities/vt-fps"] * FT,
                    fdm["position/h-sl-ft"] * FT,
                    fdm["velocities/q-rad_sec"],
                    fdm["aero/alpha-rad"],
                    fdm["fcs/elevator-pos-rad"],
                    fdm["fcs/throttle-pos"],
                ]
            )
        if k < steps:
            fdm.run()
    return rows


def time_step_share(fine, coarse, column):
    """The largest difference of a column between two runs, over its swing in the first."""
    values = [r[column] for r in fine]
    diff = max(abs(a[column] - b[column]) for a, b in zip(fine, coarse))
    return diff / (max(values) - min(values))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--maglaunch", default="target/release/maglaunch")
    ap.add_argument("--cases", default="reference/jsbsim-autopilot")
    args = ap.parse_args()
    cases = sorted(pathlib.Path(args.cases).glob("*.toml"))
    if not cases:
        sys.exit(f"no scenarios in {args.cases}")
    for case in cases:
        with tempfile.TemporaryDirectory() as tmp:
            tmp = pathlib.Path(tmp)
            subprocess.run([args.maglaunch, "run", str(case), "--out", str(tmp / "run")], check=True, capture_output=True)
            cfg = tomllib.loads((tmp / "run" / "scenario.toml").read_text())
            model = tmp / "root" / "aircraft" / "bullit"
            model.mkdir(parents=True)
            (model / "bullit.xml").write_text(aircraft(cfg))
            fine = fly(tmp / "root", cfg, DT_S)
            coarse = fly(tmp / "root", cfg, 2.0 * DT_S)
        spread = [time_step_share(fine, coarse, c) for c in (1, 2, 3)]
        version = subprocess.run([args.maglaunch, "--version"], check=True, capture_output=True, text=True)
        digest = hashlib.sha256(case.read_bytes()).hexdigest()
        header = [
            f"# JSBSim {jsbsim.__version__} (PyPI) flying {case.name} (sha256 {digest[:16]}), written by",
            "# tools/jsbsim_autopilot.py: the UAV, its aerodynamics, propeller, actuators and autopilot",
            f"# rebuilt as a JSBSim aircraft from the scenario as {version.stdout.strip()} resolves it;",
            f"# dt {DT_S} s, Adams-Bashforth 4. At dt {2 * DT_S} s pitch, airspeed and height differ by at",
            "# most {:.1e}, {:.1e}, {:.1e} of their swings.".format(*spread),
        ]
        out = case.with_suffix(".csv")
        with open(out, "w") as f:
            f.write("\n".join(header) + "\n" + ",".join(COLUMNS) + "\n")
            for r in fine:
                f.write(",".join(f"{x:.10g}" for x in r) + "\n")
        print(f"{out}: {len(fine)} rows, time-step spread {spread} of the swings")


if __name__ == "__main__":
    main()
