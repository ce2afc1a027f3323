"""``airdata simulate --hidden-effect`` and ``airdata discrepancy`` end to end: a hidden
effect is named and its gap shrinks on held-out blocks, a flight without one names nothing,
a log without control columns skips the effects that need them, and bad input is one line
with exit code 2. (The rates over many seeds: ``airdata discrepancy-check``.)"""
from __future__ import annotations

import csv
import json
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent


def airdata(*args: str, timeout: float = 600) -> subprocess.CompletedProcess:
    return subprocess.run([str(ROOT / "airdata"), *args], capture_output=True, text=True, timeout=timeout)


def _simulate(path: pathlib.Path, *extra: str) -> None:
    result = airdata("simulate", "--scenario", "sysid", "--duration", "300", "--w6", "0", "--wind-speed", "5",
                     "--wind-from", "45", "--seed", "11", *extra, "--out", str(path))
    assert result.returncode == 0, result.stderr


@pytest.fixture(scope="module")
def biased_log(tmp_path_factory) -> pathlib.Path:
    path = tmp_path_factory.mktemp("disc") / "biased.csv"
    _simulate(path, "--hidden-effect", "accel_bias_z=0.35")
    return path


def test_the_log_does_not_reveal_the_effect(biased_log):
    text = biased_log.read_text()
    assert "bias" not in text and "effect" not in text
    header = text.splitlines()[0].split(",")
    assert header[:15] == ["t", "fx", "fy", "fz", "p", "q", "r", "vn", "ve", "vd", "roll", "pitch", "yaw", "pitot", "h"]


def test_hidden_effect_is_named_and_the_gap_shrinks(biased_log, tmp_path):
    out = tmp_path / "report"
    result = airdata("discrepancy", str(biased_log), "--estimator", "ekf", "--out", str(out))
    assert result.returncode == 0, result.stderr
    report = json.loads((out / "report.json").read_text())
    assert report["named_effects"][0] == "accel_bias_z"
    assert report["parameters"]["accel_bias_z"] == pytest.approx(0.35, abs=0.03)
    assert report["gap_after"]["fz"] < 0.5 * report["gap_before"]["fz"]
    assert max(report["ranking"], key=report["ranking"].get) in ("accel_bias_z", "accel_scale_z")
    for key in ("named_effects", "parameters", "gap_before", "gap_after", "ranking"):
        assert key in report
    assert (out / "report.md").read_text().count("accel_bias_z") >= 2
    assert (out / "residuals.png").stat().st_size > 0 and (out / "ranking.png").stat().st_size > 0
    # the updated airframe file flies in the simulator and carries the fitted bias
    again = tmp_path / "again.csv"
    result = airdata("simulate", "--scenario", "straight", "--duration", "1", "--airframe",
                     str(out / "airframe.yaml"), "--out", str(again))
    assert result.returncode == 0, result.stderr
    assert "accel_bias_z: 0.3" in (out / "airframe.yaml").read_text()


def test_no_hidden_effect_names_nothing(tmp_path):
    log = tmp_path / "clean.csv"
    _simulate(log)
    out = tmp_path / "report"
    result = airdata("discrepancy", str(log), "--estimator", "ekf", "--out", str(out))
    assert result.returncode == 0, result.stderr
    report = json.loads((out / "report.json").read_text())
    assert report["named_effects"] == [] and report["parameters"] == {}
    assert "No missing effect found" in (out / "report.md").read_text()


def test_log_without_controls_skips_with_a_reason(biased_log, tmp_path):
    stripped = tmp_path / "no_controls.csv"
    with open(biased_log, newline="") as src, open(stripped, "w", newline="") as dst:
        reader, writer = csv.reader(src), csv.writer(dst)
        header = next(reader)
        keep = [i for i, h in enumerate(header) if h not in ("elevator", "aileron", "rudder", "throttle")]
        writer.writerow([header[i] for i in keep])
        for row in reader:
            writer.writerow([row[i] for i in keep])
    out = tmp_path / "report"
    result = airdata("discrepancy", str(stripped), "--estimator", "ekf", "--max-effects", "0", "--out", str(out))
    assert result.returncode == 0, result.stderr
    report = json.loads((out / "report.json").read_text())
    assert "elevator" in report["skipped"]["elevator_lift"]
    assert "fx" not in report["gap_before"] and "fz" in report["gap_before"]


@pytest.mark.parametrize("args, message", [
    (("simulate", "--hidden-effect", "warp_drive=1", "--out", "/tmp/x.csv"), "unknown effect 'warp_drive'"),
    (("simulate", "--hidden-effect", "pitot_scale", "--out", "/tmp/x.csv"), "NAME=VALUE"),
    (("simulate", "--hidden-effect", "air_density=0", "--out", "/tmp/x.csv"), "must be positive"),
    (("discrepancy", "/no/such.csv", "--out", "/tmp/r"), "cannot read /no/such.csv"),
    (("discrepancy", "README.md", "--out", "/tmp/r"), "missing required column"),
    (("discrepancy", "README.md", "--out", "/tmp/r", "--folds", "1"), "--folds must be at least 2"),
    (("discrepancy", "README.md", "--out", "/tmp/r", "--block", "0"), "--block must be a positive number"),
])
def test_bad_input_is_one_line_and_exit_2(args, message):
    result = airdata(*args, timeout=120)
    assert result.returncode == 2, result
    lines = [line for line in result.stderr.splitlines() if not line.startswith("airdata setup")]
    assert len(lines) == 1 and message in lines[0], result.stderr
    assert "Traceback" not in result.stderr
