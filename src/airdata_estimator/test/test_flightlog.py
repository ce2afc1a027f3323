"""Reading flight logs: missing columns, bad rows, other rates (resampled, never extrapolated)."""
import math

import numpy as np
import pytest

from airdata_estimator.flightlog import REQUIRED, FlightLogError, read_flight_log


def _write(path, t, extra_cols=(), bad_rows=(), bad_column="fz"):
    cols = list(REQUIRED) + list(extra_cols)
    lines = [",".join(cols)]
    for i, ti in enumerate(t):
        vals = {c: 0.0 for c in cols}
        vals.update(t=ti, fz=-9.81, vn=18.0, pitot=18.0 + 0.1 * ti, h=100.0, yaw=(0.5 * ti + math.pi) % (2 * math.pi) - math.pi)
        row = [repr(float(vals[c])) for c in cols]
        if i in bad_rows:
            row[cols.index(bad_column)] = bad_rows[i]
        lines.append(",".join(row))
    path.write_text("\n".join(lines) + "\n")


def test_missing_columns_are_named(tmp_path):
    path = tmp_path / "f.csv"
    path.write_text("t,fx,fy,fz,p,q,r,vn,ve,vd,roll,pitch,yaw\n0,0,0,0,0,0,0,0,0,0,0,0,0\n")
    with pytest.raises(FlightLogError, match=r"missing required column\(s\): pitot h"):
        read_flight_log(path)


def test_truth_and_unknown_columns_are_ignored_and_bad_rows_counted(tmp_path):
    path = tmp_path / "f.csv"
    t = np.arange(50) * 0.1
    _write(path, t, extra_cols=("true_alpha", "whatever"), bad_rows={3: "nan", 7: "inf", 9: "", 11: "abc"})
    samples, report = read_flight_log(path)
    assert report.rows == 50 and report.skipped_bad == 4
    # the gaps left by the bad rows are 0.2 s: resampled (linearly), not extrapolated
    assert report.resampled and samples[0].t == 0.0 and samples[-1].t == pytest.approx(4.9)
    assert all(math.isfinite(s.pitot) and math.isfinite(s.fz) for s in samples)
    assert samples[3].pitot == pytest.approx(18.0 + 0.1 * 0.3)


def test_a_missing_pitot_reading_keeps_its_row(tmp_path):
    """An empty or NaN pitot is a dropout (no sample): the row stays, its pitot is NaN and
    counted; an infinite pitot is a bad value (row skipped)."""
    path = tmp_path / "f.csv"
    t = np.arange(50) * 0.1
    _write(path, t, bad_rows={3: "nan", 4: "", 5: "nan", 7: "inf"}, bad_column="pitot")
    samples, report = read_flight_log(path)
    assert report.skipped_bad == 1 and report.pitot_missing == 3
    assert "3 ticks without a pitot reading" in report.summary()
    assert [i for i, s in enumerate(samples) if not math.isfinite(s.pitot)] == [3, 4, 5]
    assert samples[2].pitot == pytest.approx(18.0 + 0.1 * 0.2) and samples[7].pitot == pytest.approx(18.07)


@pytest.mark.parametrize("rate_in", [20.0, 50.0])
def test_faster_logs_are_resampled_to_10_hz(tmp_path, rate_in):
    path = tmp_path / "f.csv"
    t = np.arange(int(10 * rate_in) + 1) / rate_in
    _write(path, t)
    samples, report = read_flight_log(path, rate=10.0)
    assert report.resampled
    ts = np.array([s.t for s in samples])
    np.testing.assert_allclose(np.diff(ts), 0.1, atol=1e-9)
    assert ts[0] == 0.0 and ts[-1] == pytest.approx(10.0)
    # yaw wraps through +-pi in this log: interpolated on the unwrapped angle
    for s in samples:
        assert s.euler[2] == pytest.approx((0.5 * s.t + math.pi) % (2 * math.pi) - math.pi, abs=1e-9)


def test_irregular_log_and_gaps_are_not_bridged(tmp_path):
    path = tmp_path / "f.csv"
    rng = np.random.default_rng(0)
    t1 = np.cumsum(rng.uniform(0.03, 0.12, 100))
    t = np.concatenate([t1, t1[-1] + 3.0 + np.arange(20) * 0.05])  # a 3 s gap
    _write(path, t)
    samples, report = read_flight_log(path, rate=10.0)
    ts = np.array([s.t for s in samples])
    assert ts.min() >= t[0] - 1e-12 and ts.max() <= t[-1] + 1e-12  # never extrapolated
    assert report.grid_dropped >= 25  # no ticks inside the gap
    assert not np.any((ts > t1[-1] + 0.5) & (ts < t1[-1] + 2.5))


def test_time_going_backwards_is_skipped(tmp_path):
    path = tmp_path / "f.csv"
    t = np.array([0.0, 0.1, 0.2, 0.15, 0.3, 0.4])
    _write(path, t)
    samples, report = read_flight_log(path)
    assert report.skipped_time == 1
    assert [s.t for s in samples] == pytest.approx([0.0, 0.1, 0.2, 0.3, 0.4])


def test_the_velocity_is_read_later_by_its_latency_each_axis_by_its_own(tmp_path):
    """gnss_latency (0.3, 0.1): vn read 0.3 s later, vd 0.1 s; the last 0.3 s left out."""
    path = tmp_path / "f.csv"
    cols = list(REQUIRED)
    lines = [",".join(cols)]
    for ti in np.arange(50) * 0.1:
        vals = {c: 0.0 for c in cols}
        vals.update(t=ti, fz=-9.81, vn=18.0 + ti, vd=ti, pitot=18.0, h=100.0)
        lines.append(",".join(repr(float(vals[c])) for c in cols))
    path.write_text("\n".join(lines) + "\n")
    samples, _ = read_flight_log(path, gnss_latency=(0.3, 0.1))
    assert samples[-1].t == pytest.approx(4.6)
    assert samples[10].v_ned[0] == pytest.approx(18.0 + 1.3) and samples[10].v_ned[2] == pytest.approx(1.1)
