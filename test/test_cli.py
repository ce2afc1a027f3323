"""The ./airdata entry script: bad input is one clear line and exit code 2."""
from __future__ import annotations

import json
import math
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent


def airdata(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([str(ROOT / "airdata"), *args], capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize("args, message", [
    (("frobnicate",), "unknown command 'frobnicate'"),
    (("run",), "the following arguments are required: package, executable"),
    (("run", "no_such_package", "x"), "package 'no_such_package' not found"),
    (("run", "uav_sim", "no_such_exe"), "no executable 'no_such_exe' in package 'uav_sim' (it has: sim_node"),
    (("setup", "extra"), "setup takes no arguments"),
])
def test_bad_input_is_one_line_and_exit_2(args, message):
    result = airdata(*args)
    assert result.returncode == 2, result
    lines = [line for line in result.stderr.splitlines() if not line.startswith("airdata setup")]
    assert len(lines) == 1 and message in lines[0], result.stderr
    assert "Traceback" not in result.stderr


def test_help_lists_the_commands():
    result = airdata("--help")
    assert result.returncode == 0
    for name in ("setup", "shell", "test", "demo", "run"):
        assert name in result.stdout


def test_setup_is_idempotent_and_fast_when_nothing_changed():
    result = airdata("setup")
    assert result.returncode == 0, result.stderr
    assert "colcon build" not in result.stdout + result.stderr
    assert "installing" not in result.stdout + result.stderr


def test_demo_runs_live_and_prints_the_table(tmp_path):
    import json
    result = subprocess.run([str(ROOT / "airdata"), "demo", "--duration", "110", "--skip", "60", "--rtf", "8",
                             "--out", str(tmp_path / "demo")], capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stdout + result.stderr
    out = result.stdout
    import re
    assert re.search(r"^t +\d+\.\d s \| airspeed +\d+\.\d\d \(true +\d+\.\d\d\) m/s", out, re.M), out
    assert "RMSE after the first 60 s" in out
    assert "alpha_aero_deg" in out and "baseline" in out
    assert "sim_node 0, estimator_node 0" in out
    metrics = json.loads((tmp_path / "demo" / "metrics.json").read_text())
    assert set(metrics) >= {"skip_s", "rmse", "baselines"} and metrics["skip_s"] == 60.0
    assert len(list((tmp_path / "demo").glob("fig*.png"))) == 6


@pytest.fixture(scope="module")
def short_flight(tmp_path_factory):
    out = tmp_path_factory.mktemp("flight") / "flight.csv"
    result = airdata("simulate", "--duration", "12", "--seed", "4", "--out", str(out))
    assert result.returncode == 0, result.stderr
    return out


def test_simulate_writes_the_canonical_log(short_flight):
    import csv
    with open(short_flight) as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 121
    for col in ("t", "fx", "fy", "fz", "p", "q", "r", "vn", "ve", "vd", "roll", "pitch", "yaw", "pitot", "h",
                "elevator", "aileron", "rudder", "throttle", "true_wind_n", "true_wind_s_e", "true_airspeed",
                "true_alpha", "true_beta"):
        assert col in rows[0]


@pytest.mark.parametrize("args, message", [
    (("simulate", "--duration", "-5", "--out", "/tmp/x.csv"), "duration must be a finite number >= 0.0"),
    (("simulate", "--airframe", "nope", "--out", "/tmp/x.csv"), "unknown airframe 'nope'"),
    (("simulate", "--scenario", "nope", "--out", "/tmp/x.csv"), "unknown scenario 'nope'"),
    (("simulate", "--duration", "1", "--out", "/nonexistent/x.csv"), "cannot write /nonexistent/x.csv"),
    (("trim", "--airframe", "x8", "--airspeed", "18", "--flight-path-angle", "0.5"), "x8 cannot fly 18.0 m/s at gamma 0.5 rad"),
    (("estimate", "/nonexistent.csv", "--out", "/tmp/e.csv"), "cannot read /nonexistent.csv"),
    (("estimate", "/nonexistent.csv", "--gnss-latency", "soon", "--out", "/tmp/e.csv"),
     "--gnss-latency: expects 'auto', seconds or H,V seconds, not 'soon'"),
    (("estimate", "/nonexistent.csv", "--gnss-latency", "2", "--out", "/tmp/e.csv"),
     "--gnss-latency: must be in [0, 1] s, not 2"),
])
def test_simulator_and_estimator_bad_input(args, message):
    result = airdata(*args)
    assert result.returncode == 2, result
    lines = [line for line in result.stderr.splitlines() if not line.startswith("airdata setup")]
    assert len(lines) == 1 and message in lines[0], result.stderr


def test_a_reader_that_leaves_is_not_a_traceback():
    """`./airdata trim --json | head -c 1`: the pipe closes before the output is written."""
    p = subprocess.Popen([str(ROOT / "airdata"), "trim", "--airframe", "x8", "--airspeed", "18", "--json"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    p.stdout.close()  # before the command has started (its imports take a second)
    err = p.stderr.read()
    assert p.wait(timeout=120) == 141 and "Traceback" not in err, err


def test_trim_json_keys():
    import json
    result = airdata("trim", "--airframe", "x8", "--airspeed", "18", "--json")
    data = json.loads(result.stdout)
    for key in ("alpha", "theta", "elevator", "aileron", "rudder", "throttle", "residual"):
        assert key in data
    assert data["residual"] < 1e-6


def test_estimate_names_missing_columns(tmp_path, short_flight):
    lines = short_flight.read_text().splitlines()
    header = lines[0].split(",")
    drop = [header.index("pitot"), header.index("h")]
    cut = [",".join(v for i, v in enumerate(line.split(",")) if i not in drop) for line in lines]
    bad = tmp_path / "cut.csv"
    bad.write_text("\n".join(cut) + "\n")
    result = airdata("estimate", str(bad), "--out", str(tmp_path / "e.csv"))
    assert result.returncode == 2
    assert "missing required column(s): pitot h" in result.stderr and "Traceback" not in result.stderr


def test_estimate_skips_and_counts_bad_rows_and_evaluate_writes_json_and_plots(tmp_path, short_flight):
    import csv
    import json
    import math
    lines = short_flight.read_text().splitlines()
    header = lines[0].split(",")
    k = header.index("fz")
    for i in (30, 31, 77):
        row = lines[i].split(",")
        row[k] = "nan" if i != 77 else "inf"
        lines[i] = ",".join(row)
    dirty = tmp_path / "dirty.csv"
    dirty.write_text("\n".join(lines) + "\n")
    est = tmp_path / "est.csv"
    result = airdata("estimate", str(dirty), "--estimator", "mhe", "--out", str(est))
    assert result.returncode == 0, result.stderr
    assert "3 skipped (NaN/Inf/missing in a required column)" in result.stdout
    with open(est) as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 121  # resampled onto the 10 Hz grid across the 0.2 s holes
    assert all(math.isfinite(float(r[c])) for r in rows for c in ("airspeed", "alpha_aero", "beta", "kclalpha"))
    metrics = tmp_path / "m.json"
    plots = tmp_path / "plots"
    result = airdata("evaluate", str(est), "--truth", str(short_flight), "--skip", "3",
                     "--json", str(metrics), "--plots", str(plots))
    assert result.returncode == 0, result.stderr
    data = json.loads(metrics.read_text())
    assert data["skip_s"] == 3.0
    assert set(data["rmse"]) >= {"alpha_aero_deg", "alpha_wind_deg", "beta_deg", "airspeed_mps",
                                 "wind_n_mps", "wind_e_mps", "wind_d_mps"}
    assert set(data["baselines"]) == set(data["rmse"])
    assert "baseline" in result.stdout and "paper MHE" in result.stdout
    assert len(list(plots.glob("fig*.png"))) == 6


def test_bench_quick_writes_the_rows(tmp_path):
    """What CI runs to keep the benchmark working: no timing is asserted."""
    out = tmp_path / "bench.json"
    result = subprocess.run([str(ROOT / "airdata"), "bench", "--quick", "--json", str(out)],
                            capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    rows = json.loads(out.read_text())
    assert [(r["mode"], r["window"]) for r in rows] == [("ipopt", 20), ("fast", 20), ("rti", 20), ("rti2", 20),
                                                      ("rti-adaptive", 20), ("do-mpc", 20), ("ekf", None), ("node", 20)]
    keys = ("median_ms", "p90_ms", "p99_ms", "max_ms", "rmse_alpha_aero_deg", "rmse_beta_deg", "rmse_airspeed_mps")
    for r in rows:
        assert all(math.isfinite(r[k]) and r[k] >= 0.0 for k in keys), r
        assert r["median_ms"] <= r["p90_ms"] <= r["p99_ms"] <= r["max_ms"], r
    assert "52.0 ms per MHE iteration" in result.stdout and "| fast | 20 |" in result.stdout
    node = rows[-1]  # the live node at 10x real time: 100 Hz of input messages per topic
    # how many ticks it keeps up with depends on the machine: reported (bench-history.md), not
    # asserted here, as every speed goal (a slow CI machine must not fail the suite)
    assert node["input_rate_hz"] == 100.0 and node["ticks"] > 0 and node["clean_exit"], node
    assert isinstance(node["missing_ticks"], int) and node["missing_ticks"] >= 0, node
    assert 0.0 < node["input_driven_share"] <= 1.0 and "| 10x real time | 100 Hz |" in result.stdout
    assert rows[1]["rmse_alpha_aero_deg"] == pytest.approx(rows[0]["rmse_alpha_aero_deg"], rel=1e-3)


@pytest.mark.parametrize("args, message", [
    (("bench", "--modes", "ipopt,warp"), "--modes: unknown mode 'warp'"),
    (("bench", "--windows", "20,x"), "--windows: not a list of integers"),
    (("tune-check", "--variants", "fz_var*4,warp"), "tune-check: unknown variant 'warp'"),
    (("tune-check", "--config", "nosuch"), "nosuch"),
    (("reproduce-realistic", "--wind-speed", "-1"), "--wind-speed and --w6 must be non-negative, not -1 and 6"),
    (("evaluate", "e.csv", "--truth", "f.csv", "--fault-at", "-1"), "--fault-at must be a non-negative number of seconds"),
])
def test_bench_bad_input(args, message):
    result = airdata(*args)
    assert result.returncode == 2 and message in result.stderr and "Traceback" not in result.stderr, result.stderr


def test_tune_check_compares_the_preset_with_the_best_variant(tmp_path):
    """A small tuning check (one 150 s flight, one variant): both metrics reported, the best per
    flight is the lower of the two runs, so preset / best >= 1, and the JSON keeps the runs."""
    out = tmp_path / "tune.json"
    r = airdata("tune-check", "--seeds", "1", "--duration", "150", "--skip", "60", "--variants", "fz_var*4",
                "--json", str(out))
    assert r.returncode == 0, r.stderr
    data = json.loads(out.read_text())
    assert sorted((run["variant"], run["seed"]) for run in data["runs"]) == [("fz_var*4", 3), ("preset", 3)]
    for metric in ("alpha_aero_deg", "airspeed_mps"):
        rep = data["report"][metric]
        runs = {run["variant"]: run["rmse"][metric] for run in data["runs"]}
        assert rep["best_per_flight"] == [min(runs.values())] and rep["preset"] == [runs["preset"]]
        assert rep["ratio_per_flight"][0] >= 1.0 and rep["ratio_single"] >= 1.0
        assert f"| preset | {runs['preset']:.3f} |" in r.stdout
    assert "within 1.2x on every seed" in r.stdout


def test_tune_check_lift_variants_change_the_lift_line_only():
    """tune-check's lift-line variants on `real`, whose lift line drifts where the lasting gust
    says so (Settings.lift_drift_Q): 'lift_Q paper' is the constant line, 'lift_drift always'
    the drift Q on every tick, lift_Q/100 scales both Q's and the drift's."""
    import sys
    sys.path.insert(0, str(ROOT / "tools"))
    from cmd_tune_check import VARIANTS
    from airdata_estimator.settings import load_settings
    real, paper = load_settings("real"), load_settings("paper")
    assert any(real.lift_drift_Q)
    const = VARIANTS["lift_Q paper"](real)
    assert const["Q"][6:8] == paper.Q[6:8] and const["lift_drift_Q"] == (0.0, 0.0)
    always = VARIANTS["lift_drift always"](real)
    assert always["Q"][6:8] == real.lift_drift_Q and always["lift_drift_Q"] == (0.0, 0.0)
    small = VARIANTS["lift_Q/100"](real)
    assert small["Q"][6:8] == pytest.approx([v / 100 for v in real.Q[6:8]])
    assert small["lift_drift_Q"] == pytest.approx([v / 100 for v in real.lift_drift_Q])
    for changes in (const, always, small):
        assert changes["Q"][:6] == real.Q[:6] and changes["Q"][8:] == real.Q[8:]
        load_settings("real", **changes)  # valid settings


ALFA = ROOT.parent / "shared" / "data" / "alfa"


@pytest.mark.skipif(not ALFA.is_dir(), reason="../shared/data/alfa is not beside this checkout")
def test_real_flight_import_estimate_and_compare_with_ardupilot(tmp_path):
    """The ALFA flight end to end with the real-sensor preset: never NaN, and the wind within
    1.5 m/s RMS per axis of ArduPilot's own estimate after the first minute (measured 0.82 and
    0.81 m/s on 2026-12-12); plots written."""
    flight, est, out = tmp_path / "alfa.csv", tmp_path / "est.csv", tmp_path / "cmp.json"
    assert airdata("import", "alfa", str(ALFA), "--out", str(flight)).returncode == 0
    r = airdata("estimate", str(flight), "--config", "real", "--out", str(est))
    assert r.returncode == 0 and "0 resets to the prior" in r.stdout, r.stderr
    # each flag's share, from the estimate CSV's columns; the vertical wind here is its noise
    # (0.27 m/s RMS against a standard deviation of 0.20 after the first minute): never valid
    import csv
    with open(est) as fh:
        rows = list(csv.DictReader(fh))
    shares = {f: round(100 * sum(float(row[f]) for row in rows) / len(rows)) for f in
              ("airspeed_valid", "alpha_valid", "beta_valid", "wind_valid", "wind_d_valid")}
    assert "estimate: flagged valid on " + ", ".join(f"{f} {v} %" for f, v in shares.items()) in r.stdout, r.stdout
    assert shares["wind_d_valid"] == 0 and shares["airspeed_valid"] > 90
    # the log's own kinematics: its raw GNSS horizontal velocity 0.138 +- 0.010 s late, its vertical
    # velocity (the autopilot's fused one; the raw message has none) 0.001 +- 0.017 s: real's 0.1 s
    # for both is warned about (README "GNSS latency")
    import re
    split = re.search(r"the horizontal and the vertical velocity disagree: (-?[\d.]+) \+- [\d.]+ and "
                      r"(-?[\d.]+) \+- [\d.]+ s; using the config's 0.100 s. WARNING", r.stdout)
    assert split and abs(float(split.group(1)) - 0.14) < 0.03 and abs(float(split.group(2))) < 0.04, r.stdout
    auto = airdata("estimate", str(flight), "--config", "real", "--gnss-latency", "auto", "--out", str(est))
    used = re.search(r"using (0\.1\d\d) s horizontal, (0\.0\d\d) s vertical \(--gnss-latency auto\)", auto.stdout)
    assert auto.returncode == 0 and used, auto.stdout + auto.stderr
    given = airdata("estimate", str(flight), "--config", "real", "--gnss-latency", "0.14,0", "--out", str(est))
    assert "using --gnss-latency 0.140 s horizontal, 0.000 s vertical" in given.stdout, given.stdout
    assert "WARNING" not in given.stdout, given.stdout
    r = airdata("compare", str(est), "--reference", str(flight), "--json", str(out), "--plots", str(tmp_path / "p"))
    assert r.returncode == 0, r.stderr
    c = json.loads(out.read_text())
    assert c["rms_diff"]["wind_n_mps"] < 1.5 and c["rms_diff"]["wind_e_mps"] < 1.5
    assert abs(c["direction_diff_deg"]) < 45.0
    assert sorted(p.name for p in (tmp_path / "p").iterdir()) == ["alpha.png", "wind_vs_reference.png"]
    import csv as _csv
    with open(est) as fh:
        rows = list(_csv.DictReader(fh))
    assert all(math.isfinite(float(row[c])) for row in rows[21:] for c in ("airspeed", "alpha_aero", "wind_n"))


def test_compare_needs_a_reference(tmp_path, short_flight):
    est = tmp_path / "e.csv"
    assert airdata("estimate", str(short_flight), "--out", str(est)).returncode == 0
    r = airdata("compare", str(est), "--reference", str(short_flight))
    assert r.returncode == 2 and "missing required column(s): ref_wind_n ref_wind_e" in r.stderr
    assert "Traceback" not in r.stderr
