"""The Python package against the command line (the same Rust, two doors).

Run by tests/run.sh: the wheel built with maturin and installed into a fresh virtual
environment; MAGLAUNCH_CLI names the `maglaunch` binary the results are compared with.
"""

import json
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import jsonschema
import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest

try:
    import tomllib
except ModuleNotFoundError:  # Python < 3.11
    import tomli as tomllib

import maglaunch

CLI = os.environ.get("MAGLAUNCH_CLI", "maglaunch")
ROOT = Path(__file__).resolve().parents[3]

MC_CONFIG = """
[montecarlo]
runs = 16
seed = 5

[[montecarlo.dispersion]]
path = "motor.thrust_profile.0.thrust_n"
normal = { sd = 2.0, lo = 44.0, hi = 56.0 }

[[montecarlo.dispersion]]
path = "uav.mass_kg"
uniform = { lo = 1.2, hi = 1.34 }

[[montecarlo.dispersion]]
path = "uav.separation.cart_thrust_after"
choice = { values = ["brake", "cut"] }
"""


def cli(*args, cwd=None):
    return subprocess.run([CLI, *map(str, args)], check=True, capture_output=True, text=True, cwd=cwd)


def test_the_package_is_the_installed_wheel():
    # Not the source tree: the extension module is a built shared library.
    native = Path(maglaunch._native.__file__)
    assert native.suffix == ".so" and "site-packages" in native.parts, native
    assert (native.parent / "py.typed").exists() and (native.parent / "_native.pyi").exists()


def test_presets_are_the_clis():
    listed = cli("presets").stdout
    names = maglaunch.presets()
    assert "paper-takeoff-calm" in names and len(names) >= 10
    for name, summary in names.items():
        assert name in listed and summary in listed


def test_calm_takeoff_summary_equals_the_clis_bit_for_bit(tmp_path):
    cli("run", "paper-takeoff-calm", "--out", tmp_path / "x")
    from_cli = json.loads((tmp_path / "x" / "summary.json").read_text())
    run = maglaunch.run("paper-takeoff-calm")
    t_py, t_cli = run.summary["separation"]["t_s"], from_cli["separation"]["t_s"]
    assert t_py.hex() == t_cli.hex(), (t_py, t_cli)
    assert abs(t_py - 2.17) < 0.01  # the paper's 2.2 s, our 2.1708 s
    assert run.summary == from_cli
    assert run.status == "completed" and run.events == from_cli["events"]


def test_timeseries_equals_the_clis_csv_with_dtype_and_length(tmp_path):
    cli("run", "paper-takeoff-calm", "--out", tmp_path / "x")
    csv = pd.read_csv(tmp_path / "x" / "timeseries.csv")
    run = maglaunch.run("paper-takeoff-calm")
    assert list(run.timeseries) == list(csv.columns)
    assert len(run) == len(csv) == 6003  # 6 s at 1 kHz, the t = 0 row, the separation row and the climb-out verdict's
    for name, values in run.timeseries.items():
        assert values.dtype == np.float64 and values.ndim == 1 and len(values) == len(run), name
        assert np.array_equal(values, csv[name].to_numpy(dtype=np.float64), equal_nan=True), name
    assert run.units["cart_x_m"] == "m" and run.units["t_s"] == "s"
    df = run.to_pandas()
    assert df.shape == csv.shape and list(df.columns) == list(csv.columns)


def test_output_rate_sets_the_rows():
    run = maglaunch.run("paper-takeoff-calm", output_rate_hz=100)
    assert len(run) == 603  # 6 s at 100 Hz, the t = 0 row, the separation row and the climb-out verdict's
    assert run.timeseries["t_s"][1] == pytest.approx(0.01)


def test_a_runs_arrays_outlive_it_and_the_next_runs_reuse_only_what_was_let_go():
    # Runs hand their row and column memory to the next run once nothing refers to it (a
    # loop of runs otherwise pages it back in every time): arrays kept from a dropped run
    # must keep their values, and a run's arrays must not be another's.
    first = maglaunch.run("paper-takeoff-calm", output_rate_hz=200)
    kept = first.timeseries["cart_h_m"]
    expected = kept.copy()
    del first
    again = maglaunch.run("paper-takeoff-calm", output_rate_hz=200)
    other = maglaunch.run("paper-longitudinal", set={"motor.thrust_profile.0.thrust_n": 25.0})
    assert np.array_equal(kept, expected)
    assert np.array_equal(again.timeseries["cart_h_m"], expected), "a run into reused rows is that run"
    again.timeseries["t_s"][:] = -1.0
    assert other.timeseries["t_s"][0] == 0.0 and other.timeseries["t_s"][-1] > 0.0
    del again
    fresh = maglaunch.run("paper-takeoff-calm", output_rate_hz=200)
    assert np.array_equal(fresh.timeseries["cart_h_m"], expected)
    assert fresh.timeseries["t_s"][0] == 0.0


def test_a_scenario_error_lists_every_problem():
    sc = maglaunch.load("paper-takeoff-calm")
    sc["cart.mass_kg"] = -1.0
    sc["solver.rtol"] = 5.0
    sc["uav.mass_kg"] = float("nan")
    with pytest.raises(maglaunch.ScenarioError) as err:
        maglaunch.run(sc)
    assert isinstance(err.value, ValueError)
    paths = sorted(p["path"] for p in err.value.problems)
    assert paths == ["cart.mass_kg", "solver.rtol", "uav.mass_kg"], err.value.problems
    for p in err.value.problems:
        assert p["allowed"] and p["value"] and p["path"] in p["message"]
    # The same problems as the command line reports.
    out = subprocess.run(
        [CLI, "validate", "paper-takeoff-calm", "--set", "cart.mass_kg=-1", "--set", "solver.rtol=5",
         "--set", "uav.mass_kg=nan"],
        capture_output=True, text=True,
    )
    assert out.returncode != 0
    for path in paths:
        assert path in out.stdout + out.stderr


def test_setting_a_value_checks_path_and_type_at_once():
    sc = maglaunch.load("paper-takeoff-calm")
    with pytest.raises(maglaunch.ScenarioError) as err:
        sc["cart.com.x_m"] = "forward"
    (p,) = err.value.problems
    assert p["path"] == "cart.com.x_m" and p["value"] == "forward" and "a number" in p["allowed"]
    with pytest.raises(maglaunch.ScenarioError):
        sc["cart.no_such_field"] = 1.0
    with pytest.raises(KeyError):
        sc["cart.no_such_field"]
    assert sc["cart.com.x_m"] == 0.0, "a failed assignment changes nothing"
    sc["cart.mass_kg"] = 3  # an int where the scenario holds a float
    assert sc["cart.mass_kg"] == 3.0 and isinstance(sc["cart.mass_kg"], float)


def test_an_override_by_path_changes_the_result_as_the_cli_set_does(tmp_path):
    base = maglaunch.run("paper-takeoff-calm").summary["separation"]
    sc = maglaunch.load("paper-takeoff-calm")
    sc["motor.thrust_profile.0.thrust_n"] = 60.0
    assert sc.overrides == ["motor.thrust_profile.0.thrust_n=60"]
    faster = maglaunch.run(sc).summary
    assert faster["separation"]["t_s"] < base["t_s"] - 0.1  # more thrust: earlier lift-off
    cli("run", "paper-takeoff-calm", "--set", "motor.thrust_profile.0.thrust_n=60", "--out", tmp_path / "x")
    assert faster == json.loads((tmp_path / "x" / "summary.json").read_text())
    # `set=` is for one run: the scenario itself is unchanged.
    again = maglaunch.run(sc, set={"motor.thrust_profile.0.thrust_n": 50.0}).summary["separation"]
    assert again == base and sc["motor.thrust_profile.0.thrust_n"] == 60.0


def test_to_toml_runs_again_on_the_cli(tmp_path):
    sc = maglaunch.load("paper-takeoff-calm", set={"cart.com.x_m": 0.004})
    path = tmp_path / "sc.toml"
    path.write_text(sc.to_toml())
    cli("run", path, "--out", tmp_path / "x")
    assert maglaunch.run(sc).summary["separation"] == json.loads(
        (tmp_path / "x" / "summary.json").read_text()
    )["separation"]


def test_mc_table_equals_the_clis_runs_table(tmp_path):
    config = tmp_path / "mc.toml"
    config.write_text(MC_CONFIG)
    cli("mc", "paper-takeoff-calm", "--config", config, "--out", tmp_path / "mc")
    from_cli = pd.read_csv(tmp_path / "mc" / "runs.csv", keep_default_na=False, na_values=[""])
    runs, stats = maglaunch.mc("paper-takeoff-calm", config=config)
    assert list(runs.columns) == list(from_cli.columns)
    assert len(runs) == 16 and runs["run"].dtype == np.int64
    for name in runs.columns:
        ours, theirs = runs[name], from_cli[name]
        if ours.dtype == np.float64:
            assert np.array_equal(ours.to_numpy(), theirs.to_numpy(dtype=np.float64), equal_nan=True), name
        else:
            assert [None if pd.isna(x) else x for x in ours] == [
                None if pd.isna(x) else (x if isinstance(x, str) else int(x)) for x in theirs
            ], name
    assert stats == json.loads((tmp_path / "mc" / "mc.json").read_text())
    # The same table from a dict config, on one thread.
    table = maglaunch._native.read_montecarlo(str(config))
    one_thread, _ = maglaunch.mc("paper-takeoff-calm", config=table, threads=1)
    pd.testing.assert_frame_equal(one_thread, runs)


def test_mc_arguments_replace_the_tables_fields():
    runs, stats = maglaunch.mc(
        "paper-takeoff-calm", runs=12, seed=9,
        dispersions=[{"path": "uav.mass_kg", "normal": {"sd": 0.0127}}],
    )
    assert len(runs) == 12 and stats["seed"] == 9 and stats["inputs"] == ["uav.mass_kg"]
    masses = runs["uav.mass_kg"].to_numpy()
    assert masses.dtype == np.float64 and len(set(masses)) == 12  # every run its own draw
    assert abs(masses.mean() - 1.27) < 3 * 0.0127 / np.sqrt(12) * 2


def test_sweep_is_a_full_factorial():
    runs, stats = maglaunch.sweep(
        "paper-takeoff-calm", grid={"cart.com.x_m": (-0.01, 0.01, 3), "motor.thrust_profile.0.thrust_n": (45, 55, 2)}
    )
    assert len(runs) == 6 and stats["kind"] == "sweep"
    pairs = set(zip(runs["cart.com.x_m"], runs["motor.thrust_profile.0.thrust_n"]))
    assert pairs == {(x, t) for x in (-0.01, 0.0, 0.01) for t in (45.0, 55.0)}
    # Separation comes later with less thrust, in every CoM column.
    for x in (-0.01, 0.0, 0.01):
        rows = runs[runs["cart.com.x_m"] == x].sort_values("motor.thrust_profile.0.thrust_n")
        assert rows["sep_t_s"].iloc[0] > rows["sep_t_s"].iloc[1]


@pytest.mark.parametrize(
    "kwargs, error, words",
    [
        # Fractional counts were truncated (runs=2.5 ran 2); now refused, naming the argument.
        ({"runs": 2.5}, ValueError, "runs = 2.5"),
        ({"runs": True}, TypeError, "runs = True"),
        ({"seed": 1.5}, ValueError, "seed = 1.5"),
        ({"seed": 2**63}, ValueError, "seed = 9223372036854775808"),
        ({"dispersions": "uav.mass_kg"}, TypeError, "dispersions"),
        ({"dispersions": [("uav.mass_kg", 1)]}, TypeError, "dispersions[0]"),
        # Keys that mean nothing (low/high for lo/hi) and two distributions at once were
        # ignored or one silently used; the strict reading refuses them.
        ({"dispersions": [{"path": "uav.mass_kg", "normal": {"sd": 0.1, "low": 1.2}}]}, maglaunch.ScenarioError, "low"),
        ({"dispersions": [{"path": "uav.mass_kg", "normal": {"sd": 0.1}, "bogus": 1}]}, maglaunch.ScenarioError, "bogus"),
        (
            {"dispersions": [{"path": "uav.mass_kg", "normal": {"sd": 0.1}, "uniform": {"lo": 1, "hi": 2}}]},
            maglaunch.ScenarioError,
            "2 distributions (normal, uniform)",
        ),
        ({"config": {"runs": 2, "seed": 1, "dispersion": [], "extra": 1}}, maglaunch.ScenarioError, "extra"),
    ],
)
def test_mc_refuses_arguments_it_would_misread(kwargs, error, words):
    kwargs = {"runs": 2, "seed": 1, "dispersions": [{"path": "uav.mass_kg", "normal": {"sd": 0.01}}], **kwargs}
    if "config" in kwargs:
        kwargs = {"config": kwargs["config"]}
    with pytest.raises(error) as e:
        maglaunch.mc("paper-takeoff-calm", threads=1, **kwargs)
    assert words in str(e.value)


@pytest.mark.parametrize(
    "grid, error, words",
    [
        # A string was split into one axis per character.
        ("cart.com.x_m=0:0.01:2", TypeError, "not one string"),
        ({"cart.com.x_m": (0, 0.01, 2.5)}, ValueError, "n = 2.5"),
        ({"cart.com.x_m": (0, 0.01)}, ValueError, "must be (lo, hi, n)"),
        ({"cart.com.x_m": ("a", 0.01, 2)}, TypeError, "lo = 'a'"),
        (["cart.com.x_m=0:0.01:2", "cart.com.x_m=0:0.02:2"], maglaunch.ScenarioError, "varied twice"),
        (["track.on_contact=0:1:2"], maglaunch.ScenarioError, "not a number"),
    ],
)
def test_sweep_refuses_grids_it_would_misread(grid, error, words):
    with pytest.raises(error) as e:
        maglaunch.sweep("paper-longitudinal", grid=grid, threads=1)
    assert words in str(e.value)


def test_set_must_be_a_mapping():
    with pytest.raises(TypeError, match="set: must be a dict"):
        maglaunch.run("paper-longitudinal", set=[("cart.mass_kg", 1.4)])


def test_envelope_equals_the_clis(tmp_path):
    args = ["paper-longitudinal", "--param", "cart.com.x_m", "--lo", "0", "--hi", "0.5", "--tol", "0.01"]
    cli("envelope", *args, "--out", tmp_path / "e")
    from_cli = json.loads((tmp_path / "e" / "envelope.json").read_text())
    ours = maglaunch.envelope("paper-longitudinal", "cart.com.x_m", 0.0, 0.5, tol=0.01)
    assert ours == from_cli and 0.0 < ours["limit"] < 0.5


def test_no_panic_escapes():
    # A panic inside Rust is an InternalError (a RuntimeError), never pyo3's PanicException
    # (a BaseException that `except Exception` would not catch).
    with pytest.raises(maglaunch.InternalError, match="deliberate panic"):
        maglaunch._native._panic_for_test()
    assert issubclass(maglaunch.InternalError, RuntimeError)


def test_a_run_that_cannot_finish_is_a_simulation_error():
    # A support leaves the field model's table: a model limit, with time and state.
    set = {"levitation.model": "field", "levitation.field.table_g_max_m": 0.0045}
    with pytest.raises(maglaunch.SimulationError, match="left the field model"):
        maglaunch.run("paper-takeoff-calm", set=set)


def test_the_gil_is_released_while_rust_runs():
    ticks = []
    window = {}
    done = threading.Event()

    def batch():
        window["start"] = time.perf_counter()
        maglaunch.mc("paper-takeoff-calm", runs=300, seed=1,
                     dispersions=[{"path": "uav.mass_kg", "uniform": {"lo": 1.2, "hi": 1.3}}])
        window["end"] = time.perf_counter()
        done.set()

    worker = threading.Thread(target=batch)
    worker.start()
    while not done.is_set():
        ticks.append(time.perf_counter())
        time.sleep(0.002)
    worker.join()
    # With the GIL held for the whole batch, this thread could not run Python between the
    # call's start and end: ticks inside that window show it was released (no wall-time bound).
    inside = [t for t in ticks if window["start"] < t < window["end"]]
    assert len(inside) >= 3, (len(inside), window["end"] - window["start"])


def test_ctrl_c_stops_a_batch_with_keyboard_interrupt_and_writes_nothing(tmp_path):
    out = tmp_path / "mc"
    script = textwrap.dedent(f"""
        import maglaunch, sys
        print("started", flush=True)
        try:
            maglaunch.mc("mc-takeoff-dispersions", runs=4000, out={str(out)!r})
        except KeyboardInterrupt:
            print("KeyboardInterrupt", flush=True)
            sys.exit(3)
        print("finished", flush=True)
    """)
    proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "started"
    time.sleep(1.5)
    proc.send_signal(signal.SIGINT)
    sent = time.perf_counter()
    rest, _ = proc.communicate(timeout=60)
    assert proc.returncode == 3 and "KeyboardInterrupt" in rest, (proc.returncode, rest)
    assert time.perf_counter() - sent < 20, "the runs in flight finish, the rest are not started"
    assert not out.exists() and list(tmp_path.iterdir()) == [], list(tmp_path.iterdir())


def test_help_explains():
    assert "summary.json" in maglaunch.Run.__doc__ and "ScenarioError" in maglaunch.run.__doc__
    assert "problems" in maglaunch.ScenarioError.__doc__
    assert "path" in (maglaunch.Scenario.__doc__ or "")


def _schema_validator():
    schema = json.loads(cli("schema").stdout)
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


def _errors(validator, data):
    return [f"{'.'.join(map(str, e.absolute_path))}: {e.message}" for e in validator.iter_errors(data)]


def test_the_schema_validates_every_shipped_scenario_preset_and_starter(tmp_path):
    """`maglaunch schema` checked with the `jsonschema` package (an independent validator):
    every file in scenarios/ as written, every preset resolved (`show`, every default written
    out) and a starter from `init` are valid."""
    validator = _schema_validator()
    files = sorted((ROOT / "scenarios").glob("*.toml"))
    assert len(files) >= 20
    for f in files:
        assert _errors(validator, tomllib.loads(f.read_text())) == [], f.name
        shown = tomllib.loads(cli("show", f.stem).stdout)
        assert _errors(validator, shown) == [], f"show {f.stem}"
    cli("init", "my-cart", "--dir", tmp_path)
    assert _errors(validator, tomllib.loads((tmp_path / "my-cart.toml").read_text())) == []


def test_the_schema_refuses_a_misspelt_key_a_missing_one_and_a_wrong_type():
    validator = _schema_validator()
    good = tomllib.loads((ROOT / "scenarios" / "paper-longitudinal.toml").read_text())
    misspelt = json.loads(json.dumps(good))
    misspelt["cart"]["masss_kg"] = misspelt["cart"].pop("mass_kg")
    assert not validator.is_valid(misspelt)
    missing = json.loads(json.dumps(good))
    del missing["simulation"]["t_end_s"]
    assert not validator.is_valid(missing)
    wrong = json.loads(json.dumps(good))
    wrong["solver"]["method"] = "euler"
    assert not validator.is_valid(wrong)
    glide = tomllib.loads((ROOT / "scenarios" / "free-flight-glide.toml").read_text())
    assert validator.is_valid(glide)
    glide["free_flight"]["heigth_m"] = 1.0
    assert not validator.is_valid(glide)


def test_to_pandas_keeps_the_units():
    run = maglaunch.run("paper-longitudinal", output_rate_hz=50.0)
    df = run.to_pandas()
    units = df.attrs["units"]
    assert set(units) == set(df.columns)
    assert units["cart_x_m"] == "m" and units["t_s"] == "s" and units["thrust_n"] == "N"


def test_runs_tables_carry_a_unit_on_every_column_and_whole_numbers_as_integers(tmp_path):
    runs, _ = maglaunch.mc("mc-takeoff-dispersions", runs=8, out=tmp_path / "mc")
    units = runs.attrs["units"]
    assert set(units) == set(runs.columns)
    assert units["wind.constant_m_s.0"] == "m/s" and units["uav.mass_kg"] == "kg"
    assert units["min_gap_m"] == "m" and units["run"] == "" and units["wind.turbulence.seed"] == ""
    assert runs["wind.turbulence.seed"].dtype == np.int64
    assert runs["run"].dtype == np.int64
    # The file as another reader sees it: a unit in every field's metadata, integer columns.
    schema = pq.read_schema(tmp_path / "mc" / "runs.parquet")
    for field in schema:
        assert field.metadata is not None and b"unit" in field.metadata, field.name
        assert field.metadata[b"unit"].decode() == units[field.name], field.name
    assert str(schema.field("wind.turbulence.seed").type) == "int64"
    assert str(schema.field("sep_t_s").type) == "double"


def test_a_scenario_lists_its_keys_with_their_units_and_describes_each():
    sc = maglaunch.load("paper-takeoff-calm")
    keys = sc.keys()
    assert len(keys) > 100
    assert keys["cart.mass_kg"] == "kg"
    assert keys["motor.thrust_profile.0.thrust_n"] == "N"
    assert keys["uav.inertia_kg_m2.xx"] == "kg m^2"
    assert keys["name"] == "" and keys["solver.rtol"] == "1"
    # Every key is one the scenario can be read (and set) at.
    for path in keys:
        assert path in sc, path
    doc = sc.describe("cart.mass_kg")
    assert doc["unit"] == "kg" and doc["required"] is True
    assert "Mass" in doc["description"] and doc["allowed"]
    with pytest.raises(KeyError):
        sc.describe("cart.mass")
