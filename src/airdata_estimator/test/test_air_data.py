"""The pitot monitor and the outputs' standard deviations (air_data.py, pitot_monitor.py)."""
import dataclasses
import math

import numpy as np
import pytest

from airdata_estimator.air_data import (AirDataEstimator, off_fit, output_uncertainty, stall_alpha_estimate,
                                       wind_covariance, with_plausible_scale)
from airdata_estimator import pitot_monitor
from airdata_estimator.pitot_monitor import Hold, PitotMonitor, body_z_acceleration, kinematic_misfit
from airdata_estimator.samples import Estimate, Sample, SolverInfo, predicted_pitot, rotation_nb, slow_std
from airdata_estimator.settings import SettingsError, load_settings
from airdata_estimator.slope_excitation import AlphaExcitation, slope_std

K0, KA, GAMMA, ALPHA = 0.0118, 0.549, 1.1, 0.03
OK = SolverInfo("test", True, "ok", 1, 0.0, 0.0)


def _estimate(t, cov=None, airspeed=18.0, alpha=ALPHA, beta=0.0, wind=(0.0, 0.0, 0.0), valid=True):
    cov = np.diag([1e-2] * 3 + [1e-2] * 3 + [1e-8, 1e-6, 1e-6]) if cov is None else cov
    p = np.array([*wind, K0, KA, GAMMA])
    return Estimate(t, np.zeros(3), p, cov, airspeed, alpha, alpha, beta, valid, OK)


def _sample(t, va=18.0, pitot_factor=1.0, pitot=None):
    """Level flight north in still air at alpha = ALPHA: f_z from eq. 1, the pitot u_r / GAMMA."""
    fz = -va ** 2 * (K0 + KA * ALPHA)
    reading = va * math.cos(ALPHA) / GAMMA * pitot_factor if pitot is None else pitot
    return Sample(t, fz, 0.0, (va, 0.0, 0.0), (0.0, ALPHA, 0.0), reading, 100.0)  # pitch = alpha, level


def _run(monitor, factors, t0=0.0):
    """Feed 10 Hz samples with the given pitot factors; the fault flag per tick."""
    flags = []
    for i, f in enumerate(factors):
        t = t0 + 0.1 * i
        flags.append(monitor.update(_sample(t, pitot_factor=f), _estimate(t)))
    return np.array(flags)


def test_consistent_pitot_is_never_faulty_and_a_low_one_is_found_and_cleared():
    # bias_tau huge (the long-term mean is then the running mean of every sample judged
    # healthy) and threshold 0.1, so that the times are analytic
    s = load_settings("default", pitot_monitor_start=0.0, pitot_bias_tau=1e9, pitot_fault_threshold=0.1)
    m = PitotMonitor(s)
    healthy = _run(m, [1.0] * 600)
    assert not healthy.any() and abs(m.statistic) < 1e-9
    # 20 % low: the smoothed |e| (tau 2 s) passes 0.1 after 2 ln 2 = 1.4 s, then 1 s more
    low = _run(m, [0.8] * 100, t0=60.0)
    first = int(np.argmax(low))
    assert low[-1] and 0.1 * first == pytest.approx(2.0 * math.log(2.0) + 1.0, abs=0.25)
    assert m.status.startswith("inconsistent with the lift (-1")  # the smoothed e when declared
    back = _run(m, [1.0] * 200, t0=70.0)
    # the long-term mean holds the low readings up to the detection's tick: -0.2 n / (600 + n);
    # |e - mean| falls below 0.05 after 24 ticks of the discrete filter (factor 0.95; 27 with no
    # mean, 2 ln 4 = 2.8 s), then 10 s of consistency (100 ticks, the first included) clear it
    n_low = first + 1
    mean = -0.2 * n_low / (600 + n_low)
    n_below = math.ceil(math.log((0.05 - mean) / 0.2) / math.log(0.95)) - 1
    assert back[0] and not back[-1] and int(np.argmin(back)) == pytest.approx(n_below + 99, abs=1)
    assert m.detections == 1


def test_a_steady_bias_is_learnt_a_change_is_a_fault():
    """Defaults (threshold 0.15, long-term mean over 60 s): a pitot 10 % high from the start
    (a lift model 10 % off) is never a fault; the same pitot dropping 25 % more is one."""
    m = PitotMonitor(load_settings("default", pitot_monitor_start=0.0))
    assert not _run(m, [1.1] * 3000).any()
    assert abs(m.statistic) < 0.01
    drop = _run(m, [0.85] * 100, t0=300.0)
    assert drop[-1] and m.detections == 1


def test_a_lift_line_off_when_the_monitor_arms_is_its_offset_a_pitot_far_off_is_a_fault():
    """The long-term mean starts as the running mean of the checked samples, held within the
    threshold (0.15) while it does: a pitot/lift ratio 14 % or 18 % off from the first checked
    sample on (a lift line that far off when the monitor arms: healthy realistic flights had
    +16 % at 123 s, seed 28, and -18 %) is no fault, and a 25 % drop after it is one; a pitot
    40 % off from the start is a fault (0.40 - 0.15 beyond the threshold), as is one off by
    18 % against a mean that starts at 0 (what the monitor did before: pitot_bias_tau 60 s)."""
    for factor in (1.14, 0.82):
        m = PitotMonitor(load_settings("default", pitot_monitor_start=0.0))
        assert not _run(m, [factor] * 1200).any()
        # the mean: the offset at once up to 0.15, the rest (0.03 of the 18 %) over the first
        # order's 60 s that follow the running mean's 60 s: e^-1 of it left at 120 s
        excess = max(0.0, abs(factor - 1.0) - 0.15)
        assert abs(m.statistic) == pytest.approx(excess * math.exp(-1.0), abs=2e-3)
        assert _run(m, [factor * 0.75] * 100, t0=120.0)[-1] and m.detections == 1
    far = PitotMonitor(load_settings("default", pitot_monitor_start=0.0))
    assert _run(far, [0.6] * 100)[-1] and far.statistic == pytest.approx(-0.4 + 0.15, abs=0.01)
    # the same flight judged against a mean that starts at 0 and follows over 60 s
    old = PitotMonitor(load_settings("default", pitot_monitor_start=0.0))
    old._n_mean = 10 ** 9  # past the running-mean start: first order from the first sample on
    assert _run(old, [0.82] * 100).any()


def test_an_unchecked_sample_does_not_restart_the_smoothing_from_one_raw_reading():
    """A sample the monitor cannot check (here: an invalid estimate) keeps the smoothed e and
    breaks a run above the threshold: one 30 %-off reading right after it moves the smoothed
    statistic by a = dt / tau of it (0.015), not to -0.3 (which, decaying by 0.95 a tick,
    stayed above 0.15 for 1.3 s and was declared a fault from one reading)."""
    m = PitotMonitor(load_settings("default", pitot_monitor_start=0.0))
    assert not _run(m, [1.0] * 600).any()
    assert not m.update(_sample(60.0), _estimate(60.0, valid=False))
    assert not m.update(_sample(60.1, pitot_factor=0.7), _estimate(60.1))
    assert m.statistic == pytest.approx(-0.3 * 0.1 / 2.0, abs=2e-3)
    assert not _run(m, [1.0] * 50, t0=60.2).any() and m.detections == 0


def test_the_threshold_follows_the_statistics_own_spread_in_healthy_flight():
    """pitot_fault_sigmas (default 4): where the lift check wanders more than on the flights
    that set 0.15 (here a pitot/lift ratio swinging +-10 % over 20 s), the threshold is 4 times
    the statistic's RMS; a 20 % drop is then no fault, a 45 % one still is. On a steady
    flight the threshold stays 0.15, and with pitot_fault_sigmas 0 the 20 % drop is a fault."""
    quiet = PitotMonitor(load_settings("default", pitot_monitor_start=0.0))
    assert not _run(quiet, [1.0] * 1200).any() and quiet.threshold == 0.15
    swing = [1.0 + 0.1 * math.sin(2 * math.pi * 0.1 * i / 20.0) for i in range(1200)]
    results = {}
    for sigmas in (4.0, 0.0):
        m = PitotMonitor(load_settings("default", pitot_monitor_start=0.0, pitot_fault_sigmas=sigmas))
        assert not _run(m, swing).any()
        results[sigmas] = (m.threshold, _run(m, [0.8] * 50, t0=120.0)[-1])
    assert results[4.0][0] > 0.2 and not results[4.0][1]
    assert results[0.0] == (0.15, True)
    m = PitotMonitor(load_settings("default", pitot_monitor_start=0.0))
    _run(m, swing)
    assert _run(m, [0.55] * 50, t0=120.0)[-1]
    # a pitot drifting 2 %/s after a flight with a +-4 % swing (threshold still 0.15) is found
    # on the same tick as with a fixed threshold: the threshold follows the spread of 30 s
    # before, not the drift's own growth (taken at once, it rose ahead of it: never found)
    small = [1.0 + 0.04 * math.sin(2 * math.pi * 0.1 * i / 20.0) for i in range(1200)]
    ramp = [1.0 - 0.002 * k for k in range(400)]
    found = []
    for sigmas in (4.0, 0.0):
        m = PitotMonitor(load_settings("default", pitot_monitor_start=0.0, pitot_fault_sigmas=sigmas))
        _run(m, small)
        assert m.threshold == 0.15
        flags = _run(m, ramp, t0=120.0)
        assert flags.any()
        found.append(int(np.argmax(flags)))
    assert found[0] == found[1]


def test_slower_than_usual_the_statistic_is_scaled_down_never_up():
    """pitot_fault_airspeed_power (default 0.5): 120 s at 24 m/s, then at 12 m/s a pitot 20 %
    low. Before any fault the statistic is the unscaled one times sqrt(12 / the mean V_a-bar of
    the healthy checks so far), exactly; with the default the 20 % is no fault at half the usual
    airspeed (0.2 sqrt(0.5) = 0.14 < 0.15), with the power 0 (off) it is one; a 45 % drop is one
    either way. Faster than usual (30 m/s) the statistic is not scaled."""
    def fly(power, slow_va, factor, ticks=100):
        m = PitotMonitor(load_settings("default", pitot_monitor_start=0.0, pitot_bias_tau=1e9,
                                       pitot_fault_airspeed_power=power))
        stats, flags = [], []
        for k in range(1200 + 100 + ticks):  # 1200 at 24 m/s, 100 settling at slow_va, the drop
            t, va = 0.1 * k, 24.0 if k < 1200 else slow_va
            f = factor if k >= 1300 else 1.0
            flags.append(m.update(_sample(t, va=va, pitot_factor=f), _estimate(t, airspeed=va)))
            stats.append(m.statistic)
        return np.array(stats), np.array(flags)

    scaled, scaled_flags = fly(0.5, 12.0, 0.8)
    plain, plain_flags = fly(0.0, 12.0, 0.8)
    k = 1305  # 6 ticks into the drop: no fault yet in either, the same e, mean and smoothing
    usual = (1200 * 24.0 + 106 * 12.0) / 1306
    assert not plain_flags[:k + 1].any()
    assert scaled[k] == pytest.approx(plain[k] * math.sqrt(12.0 / usual), rel=1e-9) and plain[k] < -0.02
    assert not scaled_flags.any() and plain_flags[-1]
    assert fly(0.5, 12.0, 0.55)[1][-1]
    fast, _ = fly(0.5, 30.0, 0.8)
    assert fast[k] == pytest.approx(fly(0.0, 30.0, 0.8)[0][k], rel=1e-12) and fast[k] < -0.02


def test_the_threshold_is_at_least_what_an_alpha_error_makes_with_the_lift_line():
    """pitot_fault_alpha_error: the threshold is at least 0.5 K*C_Lalpha / K*C_L times the
    alpha error (the Va_lift error it makes: Va_lift = sqrt(-f_z / K*C_L)), here 0.5 * 0.549 /
    (0.0118 + 0.549 * 0.03) * 0.03 = 0.291, exactly, in steady level flight; a pitot 20 % low
    is then no fault, one 40 % low is. With the setting at 0 (off, the default) the threshold
    stays 0.15 and the 20 % is a fault."""
    floor = 0.5 * KA / (K0 + KA * ALPHA) * 0.03
    for err, threshold, faulty in ((0.03, floor, False), (0.0, 0.15, True)):
        m = PitotMonitor(load_settings("default", pitot_monitor_start=0.0, pitot_fault_alpha_error=err))
        assert not _run(m, [1.0] * 1200).any()
        assert m.threshold == pytest.approx(threshold, rel=1e-9) and m.alpha_error_floor == pytest.approx(
            floor if err else 0.0, rel=1e-9)
        assert _run(m, [0.8] * 100, t0=120.0)[-1] == faulty
    m = PitotMonitor(load_settings("default", pitot_monitor_start=0.0, pitot_fault_alpha_error=0.03))
    _run(m, [1.0] * 1200)
    assert _run(m, [0.6] * 100, t0=120.0)[-1]
    with pytest.raises(SettingsError, match="pitot_fault_alpha_error"):
        load_settings("default", pitot_fault_alpha_error=-0.01)


def test_missing_reading_is_a_fault_at_once_and_the_monitor_waits_to_arm():
    s = load_settings("default")  # arms 120 s after the first valid estimate
    m = PitotMonitor(s)
    assert not _run(m, [0.5] * 600).any()  # 60 s: not armed yet, a bad pitot is not judged
    assert m.update(_sample(61.0, pitot=math.nan), _estimate(61.0)) and m.status == "no data"
    assert _run(m, [0.5] * 1000, t0=62.0)[-1]  # armed at 120 s: still faulty, now inconsistent
    assert m.status.startswith("inconsistent")


def test_slow_std_takes_white_noise_out():
    rng = np.random.default_rng(11)
    noise = rng.normal(0.0, 0.15, 200)
    assert slow_std(noise, 10) < 0.04  # white noise alone: its sampling error only
    t = 0.1 * np.arange(200)
    wave = 0.5 * np.sin(2 * math.pi * t / 10.0)  # 0.35 m/s RMS, slow
    assert slow_std(wave + noise, 10) == pytest.approx(0.5 / math.sqrt(2.0) * 0.98, rel=0.15)  # 1-s means: -2 %


def _gusty(monitor, n, t0=0.0, frozen_at=None, noise=0.15, gust=1.0, seed=0):
    """n 10 Hz samples in a slow 1 m/s airspeed gust (period 10 s, so f_z moves); the reading
    follows it, or from sample ``frozen_at`` on stays at its value there (plus white noise)."""
    rng = np.random.default_rng(seed)
    flags, held = [], None
    for i in range(n):
        t = t0 + 0.1 * i
        va = 18.0 + gust * math.sin(2 * math.pi * t / 10.0)
        reading = va * math.cos(ALPHA) / GAMMA
        if frozen_at is not None and i >= frozen_at:
            held = reading if held is None else held
            reading = held
        flags.append(monitor.update(_sample(t, va=va, pitot=reading + rng.normal(0.0, noise)), _estimate(t)))
    return np.array(flags)


def test_a_frozen_reading_is_found_where_the_air_moves_and_cleared_when_it_moves_again():
    """The lift check is not armed here (its 120 s): FrozenCheck alone. A reading that follows
    the gust is healthy; one frozen at 40 s (it stays within 5 % of the airspeed: the lift check
    would pass it) is declared faulty once the 12-s window holds mostly frozen samples, and
    healthy again 10 s after the reading moves with the air again."""
    m = PitotMonitor(load_settings("default"))
    assert not _gusty(m, 400).any()
    frozen = _gusty(m, 400, t0=40.0, frozen_at=0)
    assert frozen[-1] and 10.0 < 0.1 * int(np.argmax(frozen)) < 25.0
    assert m.status.startswith("frozen") and m.detections == 1
    back = _gusty(m, 400, t0=80.0)
    assert not back[-1] and m.detections == 1


def _scripted_ratios(monitor, ratios, monkeypatch):
    """The fault flag per 10 Hz tick where FrozenCheck's once-a-second ratio is scripted (the
    air moving, the reading unexplained by the ground velocity): ``ratios`` one per second."""
    per_tick = iter(np.repeat(ratios, 10))

    def add(check, sample):
        check.ratio, check.moving, check.explained = float(next(per_tick)), True, False
    monkeypatch.setattr(pitot_monitor.FrozenCheck, "add", add)
    return np.array([monitor.update(_sample(0.1 * i), None) for i in range(10 * len(ratios))])


def test_a_frozen_reading_must_look_frozen_on_three_successive_ratios(monkeypatch):
    """A healthy reading's slow standard deviation can come out at zero on two successive
    once-a-second ratios by chance: its white noise's sampling error over the window is about
    the size of a held airspeed's slow motion (a sysid flight never chosen on, seed 936, 9.4 m/s
    of wind, W6 3.1: a false frozen fault of 17 s until 2026-12-25, when pitot_frozen_time was
    2 s). At 2.5 s the run of low ratios must take in a third one: two leave the pitot healthy,
    three declare it, 2.5 s after the first."""
    low, high = 0.0, 0.5  # against pitot_frozen_ratio 0.04
    assert not _scripted_ratios(PitotMonitor(load_settings("default")), [high, low, low, high, high], monkeypatch).any()
    m = PitotMonitor(load_settings("default"))
    flags = _scripted_ratios(m, [high, low, low, low, high], monkeypatch)
    assert flags[-1] and int(np.argmax(flags)) == 10 + 24 and m.status.startswith("frozen")
    # the same two low ratios with the hold of before (2 s) were a fault
    old = PitotMonitor(load_settings("default", pitot_frozen_time=2.0))
    assert _scripted_ratios(old, [high, low, low, high, high], monkeypatch).any()


def test_body_z_acceleration_takes_out_turns_and_pull_ups_not_gusts():
    """w-dot = f_z + g cos(theta) cos(phi) + q u (FRD, p v = 0): zero in a steady coordinated
    turn (f_z = -g / cos(phi), q = omega sin(phi), omega = g tan(phi) / V) and in a pull-up
    (f_z = -g - q V), a gust's extra lift stays."""
    g, va, phi = 9.81, 18.0, math.radians(30.0)
    q_turn = g * math.tan(phi) / va * math.sin(phi)
    turn = Sample(0.0, -g / math.cos(phi), q_turn, (va, 0.0, 0.0), (phi, 0.0, 0.0), 15.0, 100.0)
    assert body_z_acceleration(turn) == pytest.approx(0.0, abs=1e-2)  # g = 9.81 against G
    east = Sample(0.0, -g - 0.2 * va, 0.2, (0.0, va, 0.0), (0.0, 0.0, math.pi / 2), 15.0, 100.0)
    assert body_z_acceleration(east) == pytest.approx(0.0, abs=1e-2)  # u^b from the heading
    gust = Sample(0.0, -g - 1.5, 0.0, (va, 0.0, 0.0), (0.0, 0.0, 0.0), 15.0, 100.0)
    assert body_z_acceleration(gust) == pytest.approx(-1.5, abs=1e-2)


def test_a_held_airspeed_through_pull_ups_is_not_called_frozen(monkeypatch):
    """The autopilot holds the airspeed (a healthy reading that barely moves) while it pitches
    up and down (f_z moves by q u): the aircraft's manoeuvre, not the air's push, so nothing to
    judge a frozen reading by (the 2026-12-17 check, f_z less only the turn's load factor, took
    it for a frozen reading: shown with it below)."""
    def fly(monitor):
        rng = np.random.default_rng(3)
        flags = []
        for i in range(600):
            t = 0.1 * i
            q = 0.15 * math.sin(2 * math.pi * t / 8.0)  # rad/s
            pitch = ALPHA - 0.15 * 8.0 / (2 * math.pi) * math.cos(2 * math.pi * t / 8.0)
            sample = Sample(t, -9.81 * math.cos(pitch) - q * 18.0, q, (18.0, 0.0, 0.0), (0.0, pitch, 0.0),
                            18.0 * math.cos(ALPHA) / GAMMA + rng.normal(0.0, 0.15), 100.0)
            flags.append(monitor.update(sample, _estimate(t)))
        return np.array(flags)

    m = PitotMonitor(load_settings("default"))
    assert not fly(m).any() and not m._frozen_check.moving
    monkeypatch.setattr(pitot_monitor, "body_z_acceleration",  # the turn's load factor only
                        lambda s, u_body=None: s.fz + 9.81 * math.cos(s.euler[1]) / math.cos(s.euler[0]))
    # (without the kinematic condition, which would also pass it: the reading explains the GNSS)
    assert fly(PitotMonitor(load_settings("default", pitot_frozen_min_misfit=0.0))).any()


def test_kinematic_misfit_is_what_scale_offset_and_steady_wind_leave_of_the_ground_velocity():
    """Circling at 6 deg/s in a steady 5 m/s wind, u^b over ground = u_r + w . x_body: a reading
    u_r / 1.15 + 0.3 explains it exactly (misfit 0); a reading frozen while the airspeed swings
    0.5 m/s (period 10 s) leaves that swing (its 1-s means: -2 %)."""
    t = 0.1 * np.arange(160)
    yaw = math.radians(6.0) * t
    x_n, x_e = np.cos(yaw), np.sin(yaw)
    u_r = 18.0 + 0.5 * np.sin(2 * math.pi * t / 10.0)
    ground = u_r + 5.0 * (0.6 * x_n + 0.8 * x_e)
    axis = np.column_stack([ground, x_n, x_e])
    assert kinematic_misfit(u_r / 1.15 + 0.3, axis, 10) == pytest.approx(0.0, abs=1e-6)
    frozen = np.full(160, 18.0 / 1.15 + 0.3) + np.random.default_rng(2).normal(0.0, 0.15, 160)
    assert kinematic_misfit(frozen, axis, 10) == pytest.approx(0.5 / math.sqrt(2.0) * 0.98, rel=0.2)


def _doublets(monitor, n, t0=0.0, frozen_at=None, speed_step=0.0, noise=0.05, seed=4):
    """n 10 Hz samples, level flight north in calm air with elevator doublets (every 6 s, the
    lift 2 m/s^2 up for 0.5 s and down for 0.5 s: the body-z acceleration moves about 0.3
    m/s^2 in 1-s means) at a held 18 m/s, plus ``speed_step`` m/s from 20 s after t0 on
    (reached over 5 s); the reading follows the airspeed, or from sample ``frozen_at`` on stays."""
    rng = np.random.default_rng(seed)
    flags, held = [], None
    for i in range(n):
        t = t0 + 0.1 * i
        phase = (t % 6.0) / 0.5
        push = 2.0 if phase < 1.0 else (-2.0 if phase < 2.0 else 0.0)
        va = 18.0 + speed_step * min(max((t - t0 - 20.0) / 5.0, 0.0), 1.0)
        reading = va * math.cos(ALPHA) / GAMMA
        if frozen_at is not None and i >= frozen_at:
            held = reading if held is None else held
            reading = held
        fz = -9.81 * math.cos(ALPHA) - push
        sample = Sample(t, fz, 0.0, (va * math.cos(ALPHA), 0.0, va * math.sin(ALPHA)),
                        (0.0, ALPHA, 0.0), reading + rng.normal(0.0, noise), 100.0)
        flags.append(monitor.update(sample, _estimate(t)))
    return np.array(flags)


def test_doublets_at_a_held_airspeed_are_not_taken_for_a_frozen_reading():
    """The manoeuvre moves the body-z acceleration and not the airspeed: a healthy reading barely
    moves and looks frozen against it (so without the kinematic condition it is called frozen),
    but it explains the GNSS velocity along body x. A reading frozen before the airspeed steps
    up 2 m/s does not, and is found once the step is in the window."""
    m = PitotMonitor(load_settings("default"))
    assert not _doublets(m, 600).any()
    assert m._frozen_check.moving and m._frozen_check.ratio < 0.04 and m._frozen_check.explained
    assert _doublets(PitotMonitor(load_settings("default", pitot_frozen_min_misfit=0.0)), 600).any()
    m = PitotMonitor(load_settings("default"))
    frozen = _doublets(m, 600, frozen_at=0, speed_step=2.0)
    assert not frozen[:200].any() and frozen[-1]  # right while the airspeed is held, found after
    assert 20.0 < 0.1 * int(np.argmax(frozen)) < 30.0 and m.status.startswith("frozen")


def test_a_steady_reading_in_calm_air_is_not_called_frozen():
    """Without gusts or manoeuvres f_z does not move: nothing to judge a frozen reading by."""
    m = PitotMonitor(load_settings("default"))
    assert not _gusty(m, 1000, gust=0.0, frozen_at=300).any()
    assert not _gusty(m, 400, gust=0.02, frozen_at=0, t0=100.0).any()  # 2 cm/s: f_z moves 0.01 m/s^2
    off = PitotMonitor(load_settings("default", pitot_frozen_ratio=0.0))  # 0: the check is off
    assert not _gusty(off, 800, frozen_at=100).any()


def _innovation_run(m, x_bx, sigma_u=0.14, pitot_factor=1.0, t0=0.0):
    """Feed 10 Hz samples (level flight north at 18 m/s) with estimates whose turbulence along
    body x is x_bx[i] (m/s); the fault flag per tick."""
    flags = []
    for i, xb in enumerate(x_bx):
        t = t0 + 0.1 * i
        e = dataclasses.replace(_estimate(t), x=np.array([xb / math.cos(ALPHA), 0.0, 0.0]))
        flags.append(m.update(_sample(t, pitot_factor=pitot_factor), e, sigma_u))
    return np.array(flags)


def test_turbulence_beyond_its_sigma_along_body_x_is_a_fault_and_the_reading_clears_it():
    """A reading drifting in calm air is taken up as turbulence along body x: here 0.3 m/s more
    each second from t = 10 s. The threshold is 7 sigma_u (0.98 m/s), crossed at 13.3 s; held
    pitot_fault_time (1 s, the crossing tick counted): found at 14.2 s. Withheld, the reading's
    own discrepancy decides: consistent with the ground velocity (D = 0), the pitot is healthy
    again after pitot_clear_time (10 s: at 24.2 s); 10 % low (D = -1.8 m/s, 12.8 sigma_u) it
    stays faulty."""
    for factor, clears in ((1.0, True), (0.9, False)):
        m = PitotMonitor(load_settings("default", pitot_monitor_start=0.0))
        ramp = [0.0] * 100 + [0.03 * i for i in range(60)]
        flags = _innovation_run(m, ramp)
        assert not flags[:142].any() and flags[142:].all(), np.argmax(flags)
        assert m.status.startswith("inconsistent with the ground velocity")
        assert m.innovation_ratio == pytest.approx(0.0, abs=1e-6)  # withheld: the reading's D, 0
        later = _innovation_run(m, [0.0] * 150, pitot_factor=factor, t0=16.0)
        assert m.innovation_ratio == pytest.approx(0.0 if clears else 0.1 * 18.0 * math.cos(ALPHA) / 0.14, rel=1e-3, abs=1e-6)
        if clears:  # below half the threshold from the first withheld tick (14.3 s) on, for 10 s
            assert 16.0 + 0.1 * int(np.argmin(later)) == pytest.approx(24.2, abs=0.05) and not later[-1]
        else:
            assert later.all()
    off = PitotMonitor(load_settings("default", pitot_monitor_start=0.0, pitot_innovation_sigmas=0.0))
    assert not _innovation_run(off, ramp).any() and math.isnan(off.innovation_ratio)
    unknown = PitotMonitor(load_settings("default", pitot_monitor_start=0.0))  # no sigma_u: not checked
    assert not _innovation_run(unknown, ramp, sigma_u=math.nan).any()


def test_turbulence_stronger_than_its_sigma_says_is_learnt_not_a_fault():
    """x_bx swinging by +-1.5 m/s (RMS 1.06) with a sigma_u of 0.29 m/s, as on ALFA: the threshold
    takes the learnt RMS (7 x 1.06 = 7.4 m/s, from SPREAD_DELAY = 30 s on), and a 3-m/s gust after
    200 s is no fault; after 200 s of calm air the same gust (10 sigma_u) is one."""
    gusts = [1.5 * math.sin(2 * math.pi * 0.1 * i / 10.0) for i in range(2000)]
    m = PitotMonitor(load_settings("default", pitot_monitor_start=0.0))
    assert not _innovation_run(m, gusts + [3.0] * 30, sigma_u=0.29).any()
    calm = PitotMonitor(load_settings("default", pitot_monitor_start=0.0))
    assert _innovation_run(calm, [0.0] * 2000 + [3.0] * 30, sigma_u=0.29)[-1]


def test_no_check_without_learnt_lift_or_load():
    m = PitotMonitor(load_settings("default", pitot_monitor_start=0.0))
    cov = np.diag([1e-2] * 7 + [0.2 ** 2, 1e-6])  # K C_Lalpha std 0.2 of 0.549: not learnt
    for i in range(100):
        assert not m.update(_sample(0.1 * i, pitot_factor=0.5), _estimate(0.1 * i, cov=cov))
    assert math.isnan(m.statistic)


def test_standard_deviations_match_monte_carlo():
    """First-order airspeed, beta and alpha_wind standard deviations against sampling the
    nonlinear wind triangle (eq. 2-4) with the same covariances (fixed seed)."""
    s = load_settings("default", attitude_std=(0.0, 0.0))
    rng = np.random.default_rng(7)
    A = rng.standard_normal((9, 9)) * 0.3
    cov = A @ A.T + np.diag([0.1] * 9)
    cov[6:, :] = cov[:, 6:] = 0.0
    cov[6:, 6:] = np.diag([1e-6, 1e-4, 1e-6])
    euler = (0.2, 0.05, 0.7)
    wind = np.array([2.0, -5.0, 0.3])
    v_ned = np.array([15.0, 8.0, -1.0])
    vr = rotation_nb(*euler) @ (v_ned - wind)
    Va = float(np.linalg.norm(vr))
    e = _estimate(0.0, cov=cov, airspeed=Va, alpha=math.atan2(vr[2], vr[0]), beta=math.asin(vr[1] / Va), wind=wind)
    sample = Sample(0.0, -9.0, 0.0, tuple(v_ned), euler, 16.0, 100.0)
    sd = output_uncertainty(e, sample, s)
    n = 200000
    C_w = wind_covariance(cov)
    w = wind + rng.multivariate_normal(np.zeros(3), C_w, n)
    v = v_ned + math.sqrt(np.mean(s.W[3:6])) * rng.standard_normal((n, 3))
    vr = (rotation_nb(*euler) @ (v - w).T).T
    va = np.linalg.norm(vr, axis=1)
    assert sd["airspeed"] == pytest.approx(np.std(va), rel=0.03)
    assert sd["beta"] == pytest.approx(np.std(np.arcsin(vr[:, 1] / va)), rel=0.05)
    assert sd["alpha_wind"] == pytest.approx(np.std(np.arctan2(vr[:, 2], vr[:, 0])), rel=0.05)


def test_attitude_errors_widen_beta_and_alpha():
    e = _estimate(0.0)
    sample = _sample(0.0)
    tight = output_uncertainty(e, sample, load_settings("default", attitude_std=(0.0, 0.0)))
    loose = output_uncertainty(e, sample, load_settings("default", attitude_std=(math.radians(0.5), math.radians(2))))
    # a yaw error turns the air-relative velocity: beta's variance grows by (u_r sigma_yaw / Va)^2
    assert loose["beta"] ** 2 - tight["beta"] ** 2 == pytest.approx(math.radians(2) ** 2 * math.cos(ALPHA) ** 2, rel=0.01)
    assert loose["alpha_wind"] > tight["alpha_wind"] and loose["airspeed"] == tight["airspeed"]


def test_a_yaw_error_moves_beta_by_the_air_relative_velocity_not_the_ground_velocity():
    """Flying north into a 6 m/s headwind at 18 m/s airspeed (ground speed 12): the AHRS yaw
    error turns v^n - w^n (the wind estimate is in NED and does not turn with it), so beta's
    spread from a yaw error of sigma is sigma u_r / Va (about sigma), not sigma u^b / Va (2/3
    of it). Checked against beta computed at yaw errors drawn from N(0, sigma^2)."""
    from airdata_estimator.samples import rotation_nb
    sigma = math.radians(2.0)
    wind = (-6.0, 0.0, 0.0)  # NED velocity of the air: blowing south, from the north
    e = _estimate(0.0, wind=wind, cov=np.diag([1e-10] * 9))
    sample = Sample(0.0, -9.0, 0.0, (12.0, 0.0, 0.0), (0.0, ALPHA, 0.0), 16.0, 100.0)  # level, 12 m/s north
    tight = output_uncertainty(e, sample, load_settings("default", attitude_std=(0.0, 0.0)))
    loose = output_uncertainty(e, sample, load_settings("default", attitude_std=(0.0, sigma)))
    rng = np.random.default_rng(7)
    vr_n = np.asarray(sample.v_ned) - np.asarray(wind)
    betas = []
    for d in sigma * rng.standard_normal(20000):
        vr = rotation_nb(0.0, ALPHA, d) @ vr_n
        betas.append(math.asin(vr[1] / np.linalg.norm(vr)))
    spread = math.sqrt(loose["beta"] ** 2 - tight["beta"] ** 2)
    assert spread == pytest.approx(np.std(betas), rel=0.02)
    ub = (rotation_nb(0.0, ALPHA, 0.0) @ np.asarray(sample.v_ned))[0]
    assert ub / np.linalg.norm(vr_n) < 0.7  # the old u^b term would have been 30 % short
    assert spread > 1.3 * sigma * ub / np.linalg.norm(vr_n)


def test_the_pitot_scale_floor_widens_airspeed_and_alpha_aero_only():
    """gamma_std_floor adds (Va floor)^2 to the airspeed's variance, which reaches alpha_aero
    through Va; beta and alpha_wind do not see it."""
    e, sample = _estimate(0.0), _sample(0.0)
    base = output_uncertainty(e, sample, load_settings("default"))
    wide = output_uncertainty(e, sample, load_settings("default", gamma_std_floor=0.015))
    assert wide["airspeed"] ** 2 - base["airspeed"] ** 2 == pytest.approx((e.airspeed * 0.015) ** 2, rel=1e-6)
    assert wide["alpha_aero"] > base["alpha_aero"]
    assert wide["beta"] == base["beta"] and wide["alpha_wind"] == base["alpha_wind"]
    assert load_settings("real").gamma_std_floor == 0.015 and load_settings("paper").gamma_std_floor == 0.0


def test_the_lift_line_floor_widens_alpha_aero_and_the_stall_margin_only():
    """alpha_aero_std_floor adds floor^2 to alpha_aero's variance and nothing else."""
    e, sample = _estimate(0.0), _sample(0.0)
    base = output_uncertainty(e, sample, load_settings("default"))
    wide = output_uncertainty(e, sample, load_settings("default", alpha_aero_std_floor=0.0075))
    assert wide["alpha_aero"] ** 2 - base["alpha_aero"] ** 2 == pytest.approx(0.0075 ** 2, rel=1e-9)
    for key in ("airspeed", "beta", "alpha_wind"):
        assert wide[key] == base[key], key
    assert load_settings("real").alpha_aero_std_floor == 0.0075 and load_settings("paper").alpha_aero_std_floor == 0.0


def test_the_lasting_gust_widens_each_output_by_its_own_offset():
    """output_uncertainty's ``lasting`` (gust_mean.py): d_Va^2 on the airspeed's variance and
    along body x of the total wind's, d_alpha_aero^2 on alpha_aero's and (Va d_alpha_aero)^2
    along body z, d_alpha_wind^2 on alpha_wind's; alpha_aero's Va term does not take d_Va
    (d_alpha_aero holds it), beta sees none of them."""
    e, sample = _estimate(0.0), _sample(0.0)
    s = load_settings("default")
    base = output_uncertainty(e, sample, s)
    same = output_uncertainty(e, sample, s, np.zeros(3))
    assert all(np.array_equal(same[k], base[k]) for k in base)
    wide = output_uncertainty(e, sample, s, np.array([0.5, 0.02, 0.01]))
    assert wide["airspeed"] ** 2 - base["airspeed"] ** 2 == pytest.approx(0.25, rel=1e-9)
    assert wide["alpha_aero"] ** 2 - base["alpha_aero"] ** 2 == pytest.approx(0.02 ** 2, rel=1e-9)
    assert wide["alpha_wind"] ** 2 - base["alpha_wind"] ** 2 == pytest.approx(0.01 ** 2, rel=1e-9)
    assert wide["beta"] == base["beta"]
    R = rotation_nb(*sample.euler)
    extra = R @ (wide["wind_cov"] - base["wind_cov"]) @ R.T  # body axes
    assert np.diag(extra) == pytest.approx([0.25, 0.0, (e.airspeed * 0.02) ** 2], abs=1e-12)
    assert load_settings("real").gust_mean_tau == 60.0 and load_settings("default").gust_mean_tau == 0.0


def test_alpha_valid_falls_where_alpha_aeros_std_exceeds_alpha_valid_std():
    """alpha_valid: a valid estimate with alpha_aero's standard deviation within alpha_valid_std
    (2 deg); its column in the estimate row."""
    from airdata_estimator.air_data import OUTPUT_COLUMNS
    for limit, expected in ((0.0349, True), (1e-4, False)):
        air = AirDataEstimator("mhe", load_settings("default", alpha_valid_std=limit))
        outs = [air.step(_sample(0.1 * k)) for k in range(30)]
        assert not outs[0].estimate.valid and not outs[0].alpha_valid
        last = outs[-1]
        assert last.estimate.valid and last.alpha_valid == expected
        assert (last.alpha_aero_std <= limit) == expected
        assert last.row()[OUTPUT_COLUMNS.index("alpha_valid")] == float(expected)


def test_the_steady_wind_floor_widens_the_steady_wind_and_what_crosses_the_flight_path():
    """wind_s_std_floor: floor^2 on the published steady wind's north and east variances (not
    down, not the core's own); in the outputs across the flight path only, on top of the
    lateral gust: beta's variance grows by (floor / Va)^2 at beta = 0 and the total wind's
    along body y by floor^2; the airspeed and both alphas do not see it (along the path the same
    error is the pitot scale's)."""
    from airdata_estimator.samples import rotation_nb
    e, sample = _estimate(0.0), _sample(0.0)
    base = output_uncertainty(e, sample, load_settings("default"))
    wide = output_uncertainty(e, sample, load_settings("default", wind_s_std_floor=0.31))
    va = float(np.linalg.norm(np.asarray(sample.v_ned) - e.wind))
    assert wide["beta"] ** 2 - base["beta"] ** 2 == pytest.approx((0.31 / va) ** 2, rel=1e-6)
    for key in ("airspeed", "alpha_aero", "alpha_wind"):
        assert wide[key] == base[key], key
    R = rotation_nb(*sample.euler)
    np.testing.assert_allclose(R @ (wide["wind_cov"] - base["wind_cov"]) @ R.T, np.diag([0.0, 0.31 ** 2, 0.0]),
                               atol=1e-12)
    # as published: the estimate's steady-wind std (CSV wind_s_*_std, AirData.wind_steady_covariance)
    plain = AirDataEstimator("mhe", load_settings("default")).step(sample).estimate
    floored = AirDataEstimator("mhe", load_settings("default", wind_s_std_floor=0.31)).step(sample).estimate
    np.testing.assert_array_equal(floored.p, plain.p)
    assert floored.p_std[0:2] ** 2 - plain.p_std[0:2] ** 2 == pytest.approx([0.31 ** 2] * 2, rel=1e-9)
    np.testing.assert_array_equal(floored.p_std[2:], plain.p_std[2:])
    np.testing.assert_array_equal(floored.cov[:3], plain.cov[:3])
    assert load_settings("real").wind_s_std_floor == 0.31 and load_settings("paper").wind_s_std_floor == 0.0
    assert load_settings("default").wind_s_std_floor == 0.0


def test_the_pitot_scale_floor_widens_gamma_as_published_and_nothing_else_there():
    """gamma_std_floor: (gamma floor)^2 on the published gamma's variance (the CSV's gamma_std,
    AeroCoefficients.gamma_variance), the rest of the published covariance and the estimate as
    without it."""
    sample = _sample(0.0)
    plain = AirDataEstimator("mhe", load_settings("default")).step(sample).estimate
    floored = AirDataEstimator("mhe", load_settings("default", gamma_std_floor=0.015)).step(sample).estimate
    np.testing.assert_array_equal(floored.p, plain.p)
    assert floored.p_std[5] ** 2 - plain.p_std[5] ** 2 == pytest.approx((plain.p[5] * 0.015) ** 2, rel=1e-9)
    keep = np.ones(9, bool)
    keep[8] = False
    np.testing.assert_array_equal(floored.cov[keep][:, keep], plain.cov[keep][:, keep])


def test_the_lasting_gust_along_the_airspeed_widens_gamma_as_published_by_its_share_of_the_airspeed():
    """gust_mean_tau on: gamma's published variance also takes (gamma d_Va / Va)^2, the lasting
    gust along the airspeed (gust_mean.py) that the airspeed's standard deviation holds, relative.
    A reading 5 % high with the pitot scale held (default: gamma known) is taken up as a gust
    along body x (its mean over these 6 s -0.29 m/s); the estimate itself is the same with the
    term or without."""
    def run(tau):
        air = AirDataEstimator("mhe", load_settings("default", gamma_std_floor=0.015, gust_mean_tau=tau))
        outs = [air.step(_sample(0.1 * k, pitot_factor=1.05)) for k in range(60)]
        return air, outs[-1].estimate
    air, with_gust = run(60.0)
    _, without = run(0.0)
    np.testing.assert_array_equal(with_gust.p, without.p)
    d_va = float(air.lasting[0])
    assert d_va < -0.2
    extra = (with_gust.p[5] * d_va / with_gust.airspeed) ** 2
    assert with_gust.p_std[5] ** 2 - without.p_std[5] ** 2 == pytest.approx(extra, rel=1e-9)
    from airdata_estimator.air_data import with_steady_wind_floor
    e = _estimate(0.0)
    widened = with_steady_wind_floor(e, 0.0, 0.015, 0.02)
    assert widened.cov[8, 8] - e.cov[8, 8] == pytest.approx(GAMMA ** 2 * (0.015 ** 2 + 0.02 ** 2), rel=1e-12)
    assert with_steady_wind_floor(e, 0.0, 0.0, 0.0) is e


def test_the_lift_line_floors_widen_the_lift_coefficients_as_published_and_nothing_else():
    """with_lift_line_floor: K*C_L0's variance at least kcl0_std_min^2, (K*C_Lalpha slope_floor)^2
    added to K*C_Lalpha's; the estimate and the rest of the covariance unchanged. In the
    estimator (kcl0_std_from_alpha) kcl0_std_min is K*C_Lalpha times alpha_aero's standard
    deviation, which holds K*C_L0's own term, so it is never below the arrival's."""
    from airdata_estimator.air_data import with_lift_line_floor
    e = _estimate(0.0)
    wide = with_lift_line_floor(e, 0.002, 0.15)
    np.testing.assert_array_equal(wide.p, e.p)
    assert wide.p_std[3] == pytest.approx(0.002, rel=1e-12)  # the arrival's 1e-4 raised
    assert wide.p_std[4] ** 2 - e.p_std[4] ** 2 == pytest.approx((KA * 0.15) ** 2, rel=1e-9)
    keep = np.ones(9, bool)
    keep[[6, 7]] = False
    np.testing.assert_array_equal(wide.cov[keep][:, keep], e.cov[keep][:, keep])
    assert with_lift_line_floor(e, 1e-5, 0.15).p_std[3] == e.p_std[3]  # never lowered
    assert with_lift_line_floor(e, 0.0, 0.0) is e and with_lift_line_floor(e, math.nan, 0.0) is e
    sample = _sample(0.0)
    plain_est = AirDataEstimator("mhe", load_settings("default"))
    floored_est = AirDataEstimator("mhe", load_settings("default", kcl0_std_from_alpha=True, kclalpha_std_floor=0.15))
    for k in range(30):
        plain, floored = plain_est.step(_sample(0.1 * k)), floored_est.step(_sample(0.1 * k))
    a, b = plain.estimate, floored.estimate
    np.testing.assert_array_equal(b.p, a.p)
    assert (b.airspeed, b.alpha_aero, floored.alpha_aero_std) == (a.airspeed, a.alpha_aero, plain.alpha_aero_std)
    assert b.p_std[3] == pytest.approx(max(a.p_std[3], abs(a.p[4]) * plain.alpha_aero_std), rel=1e-9)
    assert b.p_std[3] >= a.p_std[3]
    assert b.p_std[4] ** 2 - a.p_std[4] ** 2 == pytest.approx((a.p[4] * 0.15) ** 2, rel=1e-9)
    real = load_settings("real")
    assert real.kclalpha_std_floor == 0.15 and real.kcl0_std_from_alpha
    assert load_settings("default").kclalpha_std_floor == 0.0 and not load_settings("paper").kcl0_std_from_alpha
    with pytest.raises(SettingsError, match="kclalpha_std_floor"):
        load_settings("default", kclalpha_std_floor=-0.1)


def test_the_estimator_widens_only_k_clalphas_published_std():
    """AirDataEstimator with kclalpha_std_excitation: K*C_Lalpha's published variance is the
    plain one plus slope_std^2 of the estimator's own alpha_wind record; every estimate and every
    other output unchanged. The presets: real 0.4 and 0.05 rad, default off; bad values named."""
    plain_est = AirDataEstimator("mhe", load_settings("default"))
    wide_est = AirDataEstimator("mhe", load_settings("default", kclalpha_std_excitation=0.4))
    ex = AlphaExcitation()
    for k in range(30):
        plain, wide = plain_est.step(_sample(0.1 * k)), wide_est.step(_sample(0.1 * k))
        if plain.estimate.valid:
            ex.update(plain.estimate.alpha_wind, plain.alpha_wind_std)
    a, b = plain.estimate, wide.estimate
    np.testing.assert_array_equal(b.p, a.p)
    assert (b.airspeed, b.alpha_aero, b.alpha_wind, wide.alpha_aero_std, wide.stall_margin_std) == (
        a.airspeed, a.alpha_aero, a.alpha_wind, plain.alpha_aero_std, plain.stall_margin_std)
    extra = slope_std(float(a.p[3]), float(a.p[4]), ex.mean, ex.ratio, 0.4, 0.05)
    assert extra > 0.0
    assert b.p_std[4] ** 2 - a.p_std[4] ** 2 == pytest.approx(extra ** 2, rel=1e-9)
    np.testing.assert_array_equal(b.p_std[:4], a.p_std[:4])
    real = load_settings("real")
    assert (real.kclalpha_std_excitation, real.kclalpha_std_lift_angle) == (0.4, 0.05)
    assert load_settings("default").kclalpha_std_excitation == 0.0
    with pytest.raises(SettingsError, match="kclalpha_std_excitation"):
        load_settings("default", kclalpha_std_excitation=-0.1)
    with pytest.raises(SettingsError, match="kclalpha_std_lift_angle"):
        load_settings("default", kclalpha_std_lift_angle=0.0)


def test_the_unobserved_lateral_gust_bounds_beta_from_below():
    """However confident the arrival covariance, beta's standard deviation is at least the
    Dryden sigma_v (at h, W6 from the steady wind) over the airspeed."""
    from airdata_estimator.model import turbulence_intensity
    s = load_settings("default", attitude_std=(0.0, 0.0), turbulence_w6="6")
    e = _estimate(0.0, cov=np.diag([1e-8] * 6 + [1e-8, 1e-8, 1e-8]))
    sd = output_uncertainty(e, _sample(0.0), s)
    sigma_v = float(np.asarray(turbulence_intensity(100.0, 6.0)).ravel()[1])
    assert sd["beta"] == pytest.approx(math.sqrt(sigma_v ** 2 + np.mean(s.W[3:6])) / 18.0, rel=0.01)
    assert sd["airspeed"] < 0.05  # the lateral gust does not enter the airspeed to first order


def test_the_published_wind_covariance_holds_the_unseen_errors_in_body_axes():
    """The total wind's covariance (AirData.wind_cov, the node's TwistWithCovariance, the
    CSV's wind_*_std) is C_w plus, in body axes, what the arrival covariance cannot hold: at
    least sigma_v^2 along body y (the lateral gust no sensor sees), (Va gamma_std_floor)^2
    along body x, (Va alpha_aero_std_floor)^2 along body z; so with a heading of 90 deg the
    lateral floor lands on north."""
    from airdata_estimator.model import turbulence_intensity
    from airdata_estimator.samples import rotation_nb
    s = load_settings("default", attitude_std=(0.0, 0.0), turbulence_w6="6", gamma_std_floor=0.015,
                      alpha_aero_std_floor=0.0075)
    tiny = 1e-8
    e = _estimate(0.0, cov=np.diag([tiny] * 9))
    sample = Sample(0.0, -9.0, 0.0, (0.0, 18.0, 0.0), (0.0, ALPHA, math.pi / 2), 16.0, 100.0)  # flying east
    C = output_uncertainty(e, sample, s)["wind_cov"]
    sigma_v = float(np.asarray(turbulence_intensity(100.0, 6.0)).ravel()[1])
    np.testing.assert_allclose(C, C.T, atol=0.0)
    R = rotation_nb(*sample.euler)
    Cb = R @ C @ R.T
    assert Cb[1, 1] == pytest.approx(sigma_v ** 2, rel=1e-6)
    assert Cb[0, 0] == pytest.approx(2 * tiny + (18.0 * 0.015) ** 2, rel=1e-6)
    assert Cb[2, 2] == pytest.approx(2 * tiny + (18.0 * 0.0075) ** 2, rel=1e-6)
    assert C[0, 0] == pytest.approx(sigma_v ** 2, rel=1e-6)  # body y is north when flying east
    # and the estimate CSV's wind_*_std are its diagonal's square roots
    air = AirDataEstimator("mhe", s)
    out = air.step(_sample(0.0))
    from airdata_estimator.air_data import OUTPUT_COLUMNS, WIND_STD_COLUMNS
    i = OUTPUT_COLUMNS.index(WIND_STD_COLUMNS[0])
    assert out.row()[i:i + 3] == pytest.approx(np.sqrt(np.diag(out.wind_cov)).tolist())


def test_horizontal_std_is_the_largest_in_any_direction():
    from airdata_estimator.air_data import horizontal_std
    c, s_ = math.cos(0.5), math.sin(0.5)
    R = np.array([[c, -s_, 0.0], [s_, c, 0.0], [0.0, 0.0, 1.0]])
    C = R @ np.diag([0.25, 1.0, 9.0]) @ R.T  # 0.5 and 1 m/s in rotated horizontal axes, 3 m/s down
    assert horizontal_std(C) == pytest.approx(1.0) and np.sqrt(C[0, 0]) < 1.0 and np.sqrt(C[1, 1]) < 1.0


@pytest.mark.parametrize("w6, valid", [("6", False), ("1", True)])
def test_wind_valid_falls_where_the_lateral_gust_is_not_known_to_wind_valid_std(w6, valid):
    """wind_valid: a valid estimate whose total wind has a horizontal standard deviation within
    wind_valid_std (0.5 m/s). In W6 = 6 m/s turbulence the unseen lateral gust alone (sigma_v
    0.83 m/s at 100 m) keeps it down; at W6 = 1 (0.14 m/s) it rises once the estimate is valid
    (with the beats-no-wind test off: wind_valid_tau 0, the next test)."""
    from airdata_estimator.air_data import OUTPUT_COLUMNS, horizontal_std
    s = load_settings("default", turbulence_w6=w6, wind_valid_tau=0.0)
    assert s.wind_valid_std == 0.5
    air = AirDataEstimator("mhe", s)
    outs = [air.step(_sample(0.1 * k)) for k in range(40)]
    for out in outs:
        assert out.wind_valid == (out.estimate.valid and horizontal_std(out.wind_cov) <= 0.5)
        assert out.row()[OUTPUT_COLUMNS.index("wind_valid")] == float(out.wind_valid)
    assert not outs[0].estimate.valid and not outs[0].wind_valid
    assert outs[-1].estimate.valid and outs[-1].wind_valid == valid


def test_wind_valid_needs_a_horizontal_wind_above_its_noise_a_minute_in(monkeypatch):
    """wind_valid_tau (above_noise.py on |wind_h| and the trace of its horizontal covariance): in
    still air at W6 = 1 the standard deviation is within 0.5 m/s, but the estimate is noise around
    zero and loses to "no wind", so the flag stays down; with the test saying up it is the
    standard deviation's criterion alone, and that test is off with wind_valid_tau 0. (The pitot
    read at default's gamma of 1: at _sample's 1.1 the estimate takes the scale error for a
    1.6 m/s tailwind, known to 0.14 m/s, and the flag rises as it should for such a wind.)"""
    from airdata_estimator.air_data import horizontal_std
    s = load_settings("default", turbulence_w6="1")
    assert s.wind_valid_tau == 60.0 and load_settings("real").wind_valid_tau == 60.0
    air = AirDataEstimator("mhe", s)
    outs = [air.step(_sample(0.1 * k, pitot_factor=GAMMA)) for k in range(700)]
    assert outs[-1].estimate.valid and horizontal_std(outs[-1].wind_cov) <= 0.5
    assert not any(o.wind_valid for o in outs)
    assert air.horizontal.ratio < 1.5
    air = AirDataEstimator("mhe", s)
    monkeypatch.setattr(type(air.horizontal), "up", property(lambda self: True))
    outs = [air.step(_sample(0.1 * k, pitot_factor=GAMMA)) for k in range(40)]
    assert [o.wind_valid for o in outs] == [o.estimate.valid and horizontal_std(o.wind_cov) <= 0.5 for o in outs]
    assert outs[-1].wind_valid
    assert AirDataEstimator("mhe", load_settings("default", wind_valid_tau=0.0)).horizontal is None
    with pytest.raises(SettingsError, match="wind_valid_tau"):
        load_settings("default", wind_valid_tau=-1.0)


def test_wind_d_valid_needs_a_vertical_wind_above_its_noise_a_minute_in_and_a_healthy_pitot(monkeypatch):
    """wind_d_valid (above_noise.py): in still air the estimate's vertical wind is noise around
    zero and the flag stays down; with the test off (wind_d_valid_tau 0) it is "valid and the
    pitot healthy"; a detector saying up is not enough while the pitot is withheld."""
    from airdata_estimator.air_data import OUTPUT_COLUMNS
    air = AirDataEstimator("mhe", load_settings("default"))
    outs = [air.step(_sample(0.1 * k)) for k in range(700)]
    assert outs[-1].estimate.valid and not any(o.wind_d_valid for o in outs)
    assert air.vertical.ratio < 1.5  # the estimate's mean square about its variance: noise
    assert outs[-1].row()[OUTPUT_COLUMNS.index("wind_d_valid")] == 0.0
    air = AirDataEstimator("mhe", load_settings("default", wind_d_valid_tau=0.0))
    assert air.vertical is None
    outs = [air.step(_sample(0.1 * k)) for k in range(40)]
    assert [o.wind_d_valid for o in outs] == [o.estimate.valid and not o.pitot_fault for o in outs]
    assert outs[-1].wind_d_valid and outs[-1].row()[OUTPUT_COLUMNS.index("wind_d_valid")] == 1.0
    air = AirDataEstimator("mhe", load_settings("default"))
    monkeypatch.setattr(type(air.vertical), "up", property(lambda self: True))
    outs = [air.step(_sample(0.1 * k, pitot=math.nan if k >= 30 else None)) for k in range(40)]
    assert outs[29].wind_d_valid and outs[-1].pitot_fault and not outs[-1].wind_d_valid


def test_an_estimate_without_the_newer_columns_still_reads(tmp_path):
    """evaluate reads estimates written before the outputs, the wind's standard deviations or
    wind_valid existed."""
    from airdata_estimator.air_data import ALL_COLUMNS, OUTPUT_COLUMN_GROUPS
    from airdata_estimator.evaluation import read_estimate
    from airdata_estimator.samples import COLUMNS
    air = AirDataEstimator("mhe", load_settings("default"))
    rows = [air.step(_sample(0.1 * k)).full_row() for k in range(3)]
    older = [COLUMNS + sum(OUTPUT_COLUMN_GROUPS[:k], ()) for k in range(len(OUTPUT_COLUMN_GROUPS) + 1)]
    assert older[-1] == ALL_COLUMNS
    for names in older:
        path = tmp_path / f"est{len(names)}.csv"
        path.write_text(",".join(names) + "\n" + "\n".join(",".join(repr(v) for v in r[:len(names)]) for r in rows) + "\n")
        cols = read_estimate(path)
        assert set(cols) == set(names) and len(cols["t"]) == 3


@pytest.mark.parametrize("name", ["mhe", "ekf"])
def test_divergence_resets_to_the_prior_and_says_so(name):
    """A deliberate inconsistency: from 30 s on the accelerometer reads f_z = +80 m/s^2 in
    level flight, which no lift coefficients within the bounds (eq. 53) can explain. The
    estimator starts again from its prior (counted, with the reason) and stays finite; on
    consistent data it never resets."""
    from airdata_estimator.air_data import AirDataEstimator
    for bad, expect in ((False, 0), (True, 1)):
        est = AirDataEstimator(name, load_settings("default"))
        outs = []
        for i in range(600):
            s = _sample(0.1 * i)
            if bad and i >= 300:
                s = Sample(s.t, 80.0, s.q, s.v_ned, s.euler, s.pitot, s.h)
            outs.append(est.step(s))
        assert all(np.all(np.isfinite(o.estimate.row())) for o in outs)
        if expect:
            assert est.resets >= 1 and est.reset_reason.startswith("diverged at t = ")
            assert "standard deviations off for" in est.reset_reason
        else:
            assert est.resets == 0


def test_a_suspect_lift_line_needs_a_larger_inconsistency():
    """cross_check_fault_factor 2 while lift_suspect: the fixed threshold 0.1 becomes 0.2, so a
    pitot 15 % low is not a fault and 25 % low is; with factor 1 the 15 % is found as before;
    the spread-based threshold is not scaled. (bias_tau huge: the long-term mean is the running
    mean of all healthy samples, and 600 s of healthy flight first keep it within 0.005 of 0
    through the 20 s at 15 % low.)"""
    s = load_settings("default", pitot_monitor_start=0.0, pitot_bias_tau=1e9, pitot_fault_threshold=0.1,
                      cross_check_fault_factor=2.0)
    m = PitotMonitor(s)
    _run(m, [1.0] * 6000)
    m.lift_suspect = True
    assert m.threshold == pytest.approx(0.2)
    assert not _run(m, [0.85] * 200, t0=600.0).any()
    assert _run(m, [0.75] * 100, t0=620.0)[-1]
    plain = PitotMonitor(load_settings("default", pitot_monitor_start=0.0, pitot_bias_tau=1e9,
                                       pitot_fault_threshold=0.1, cross_check_fault_factor=1.0))
    _run(plain, [1.0] * 6000)
    plain.lift_suspect = True  # no effect with the factor 1
    assert _run(plain, [0.85] * 200, t0=600.0)[-1]
    # the spread-based threshold (4 x RMS 0.1 = 0.4) is the check's own noise: not scaled
    m._spread2_past[0] = 0.01  # the delayed mean square the threshold reads
    assert m.threshold == pytest.approx(0.4)
    m.lift_suspect = False
    assert m.threshold == pytest.approx(0.4)


def test_a_suspect_lift_lines_larger_threshold_relaxes_over_bias_tau():
    """Once the steady wind agrees again (lift_suspect falls), the factor 2 relaxes to 1 as
    1 + exp(-t / pitot_bias_tau): the fixed threshold 0.1 is 0.2 while suspect, 0.1 (1 + e^-1)
    one bias_tau (60 s) later and 0.1 (1 + e^-5) after five. So a pitot 15 % low for the 10 s
    right after the suspicion ends is no fault (the threshold is still 0.1 (1 + e^-1/6) = 0.185
    at their end; before 2026-12-18 it fell to 0.1 at once and this was a fault), and the same
    5 min later is. (The spread-based threshold is off: pitot_fault_sigmas 0.)"""
    s = load_settings("default", pitot_monitor_start=0.0, pitot_bias_tau=60.0, pitot_fault_threshold=0.1,
                      cross_check_fault_factor=2.0, pitot_fault_sigmas=0.0)
    m = PitotMonitor(s)
    m.lift_suspect = True
    _run(m, [1.0] * 600)
    assert m.threshold == pytest.approx(0.2)
    m.lift_suspect = False
    assert not _run(m, [0.85] * 100, t0=60.0).any()  # 10 s at 15 % low, from 0.1 s after
    _run(m, [1.0] * 500, t0=70.0)
    assert m.threshold == pytest.approx(0.1 * (1.0 + math.exp(-1.0)), rel=1e-9)
    _run(m, [1.0] * 2400, t0=120.0)
    assert m.threshold == pytest.approx(0.1 * (1.0 + math.exp(-5.0)), rel=1e-9)
    assert _run(m, [0.85] * 100, t0=360.0)[-1]
    m.lift_suspect = True  # suspect again: the full factor at once
    assert m.threshold == pytest.approx(0.2)


def test_the_lift_line_is_suspect_from_the_factor_on_until_within_the_fit_error():
    """off_fit (Settings.cross_check_suspect_factor): a hysteresis between fit_error and
    factor * fit_error; with factor 1, exactly where the steady wind's covariance widens."""
    walk = [0.5, 1.2, 1.6, 1.2, 1.01, 0.99, 1.2, float("nan")]
    state, seen = False, []
    for d in walk:
        state = off_fit(state, d, 1.0, 1.5)
        seen.append(state)
    assert seen == [False, False, True, True, True, False, False, False]
    assert [off_fit(w, d, 1.0, 1.0) for w in (False, True) for d in (0.99, 1.01)] == [False, True, False, True]
    assert not off_fit(True, float("nan"), 1.0, 1.5)  # no fit: no suspicion
    assert load_settings("real").cross_check_suspect_factor == 1.5
    assert load_settings("default").cross_check_suspect_factor == 1.0
    with pytest.raises(SettingsError, match="cross_check_suspect_factor"):
        load_settings("default", cross_check_suspect_factor=0.5)


@pytest.mark.parametrize("yaw", [0.0, 0.7, -2.5])
def test_one_course_widens_gamma_and_the_wind_along_it_but_not_what_the_pitot_row_holds(yaw):
    """with_unswept_heading: gamma's variance grows by share (P0's + (gamma - p0's)^2), the
    steady wind's along the heading by (m / cos(theta))^2 times that, across it by share
    wind_unswept_std^2 only, and the combination the pitot row fixes (gamma m + x_b . v_s) not
    at all; share 0 or an invalid estimate: unchanged."""
    from airdata_estimator.air_data import with_unswept_heading
    e = _estimate(10.0)
    sample = dataclasses.replace(_sample(10.0), euler=(0.0, ALPHA, yaw))
    m, share = sample.pitot, 0.6
    for cross in (0.0, 5.0):
        s = load_settings("real", wind_unswept_std=cross)
        wide = with_unswept_heading(e, sample, s, share)
        extra = wide.cov - e.cov
        var = share * (s.P0[8] + (GAMMA - s.p0[5]) ** 2)
        t = np.array([math.cos(yaw), math.sin(yaw)])
        along, across = np.zeros(9), np.zeros(9)
        along[3:5], across[3:5] = t, (-t[1], t[0])
        held = np.zeros(9)
        held[3:5], held[8] = t * math.cos(ALPHA), m  # x_b's north and east, and gamma's m
        assert extra[8, 8] == pytest.approx(var, rel=1e-12)
        assert along @ extra @ along == pytest.approx((m / math.cos(ALPHA)) ** 2 * var, rel=1e-12)
        assert across @ extra @ across == pytest.approx(share * cross ** 2, rel=1e-12, abs=1e-12)
        assert held @ extra @ held == pytest.approx(0.0, abs=1e-9)
        assert np.array_equal(with_unswept_heading(e, sample, s, 0.0).cov, e.cov)
    invalid = _estimate(10.0, valid=False)
    assert np.array_equal(with_unswept_heading(invalid, sample, s, share).cov, invalid.cov)
    # no reading (withheld or missing): the reading the estimate predicts, gamma m = u_r
    no_reading = dataclasses.replace(sample, pitot=math.nan)
    assert with_unswept_heading(e, no_reading, s, share).cov == pytest.approx(
        with_unswept_heading(e, dataclasses.replace(sample, pitot=predicted_pitot(sample, e.x, e.p)), s, share).cov)


def test_the_heading_range_is_swept_since_the_start_across_the_wrap():
    air = AirDataEstimator("mhe", load_settings("real"))
    for yaw in (3.0, -3.0, 2.9, -2.8):  # 3.0 -> -3.0 is +0.28 rad across the wrap
        swept = air.heading_swept(yaw)
    assert swept == pytest.approx(2.0 * math.pi - 2.8 - 2.9, abs=1e-9)  # unwrapped: 2.9 .. 2 pi - 2.8


def test_airspeed_valid_falls_until_the_heading_has_swept_and_where_its_std_exceeds_the_limit():
    """airspeed_valid: valid with the airspeed's standard deviation within airspeed_valid_std;
    on one course with gamma free (real's P0: sigma 0.1) that std is about V sigma = 1.8 m/s
    until the heading sweeps gamma_observable_heading; its column in the estimate row."""
    from airdata_estimator.air_data import OUTPUT_COLUMNS
    for overrides, expected in (({}, True), ({"airspeed_valid_std": 1e-3}, False),
                                ({"gamma_observable_heading": math.pi, "P0": [1e-5] * 3 + [1e-2] * 2 + [1e-5] * 2 + [3e-3, 1e-2]},
                                 False)):
        air = AirDataEstimator("mhe", load_settings("default", **overrides))
        outs = [air.step(_sample(0.1 * k)) for k in range(30)]
        assert not outs[0].airspeed_valid
        last = outs[-1]
        assert last.estimate.valid and last.airspeed_valid == expected, overrides
        assert (last.airspeed_std <= air.s.airspeed_valid_std) == expected
        assert last.row()[OUTPUT_COLUMNS.index("airspeed_valid")] == float(expected)


def test_the_stall_margins_alpha_weights_the_two_alphas_by_their_inverse_variances():
    """stall_alpha_estimate: w = s_w^2 / (s_a^2 + s_w^2) on alpha_aero; std w s_a + (1 - w) s_w."""
    alpha, std = stall_alpha_estimate(0.10, 0.01, 0.04, 0.02)
    assert alpha == pytest.approx(0.8 * 0.10 + 0.2 * 0.04) and std == pytest.approx(0.8 * 0.01 + 0.2 * 0.02)
    assert stall_alpha_estimate(0.1, 0.02, 0.2, 0.02) == pytest.approx((0.15, 0.02))
    # a lift line not learnt yet (alpha_aero unknown): the wind triangle's alone, and back
    assert stall_alpha_estimate(0.3, math.inf, 0.02, 0.01) == (0.02, 0.01)
    assert stall_alpha_estimate(0.3, 40.0, 0.02, 0.01) == pytest.approx((0.02, 0.01), abs=1e-5)  # std + w 40 rad
    assert stall_alpha_estimate(0.05, 0.01, math.nan, math.nan) == (0.05, 0.01)
    assert stall_alpha_estimate(0.05, 0.01, 0.04, 0.0) == (0.05, 0.01)


def test_the_stall_margins_standard_deviation_bounds_the_weighted_mean_for_any_correlation():
    """Monte Carlo (fixed seed): with the two alphas' errors correlated by rho in [-0.9, 1], the
    weighted mean's spread is at most the standard deviation given, and equals it at rho = 1."""
    rng = np.random.default_rng(11)
    s_a, s_w = 0.02, 0.01
    _, std = stall_alpha_estimate(0.0, s_a, 0.0, s_w)
    for rho in (-0.9, 0.0, 0.5, 0.9, 1.0):
        z1, z2 = rng.standard_normal((2, 200_000))
        e_a, e_w = s_a * z1, s_w * (rho * z1 + math.sqrt(1.0 - rho ** 2) * z2)
        fused = np.array([stall_alpha_estimate(a, s_a, w, s_w)[0] for a, w in zip(e_a[:2000], e_w[:2000])])
        w = s_w ** 2 / (s_a ** 2 + s_w ** 2)
        assert fused == pytest.approx(w * e_a[:2000] + (1 - w) * e_w[:2000])
        spread = float(np.std(w * e_a + (1 - w) * e_w))
        assert spread <= std * 1.005, rho
    assert spread == pytest.approx(std, rel=0.01)  # rho = 1


def test_a_hold_flips_only_after_its_condition_held_for_its_time():
    """pitot_monitor.Hold: declared after 1 s of ``declare`` (10 ticks at 0.1 s), not after 0.9
    s broken by one tick; cleared after 3 s of ``clear``; a broken run starts again; ``set``
    decides at once."""
    h = Hold(0.1)
    for _ in range(9):
        assert not h.update(True, False, 1.0, 3.0)
    h.break_run()  # one tick that cannot be judged
    for _ in range(9):
        assert not h.update(True, False, 1.0, 3.0)
    assert h.update(True, False, 1.0, 3.0)  # the 10th tick of this run
    assert h.update(True, False, 1.0, 3.0)  # declare holding while on changes nothing
    for _ in range(29):
        assert h.update(False, True, 1.0, 3.0)
    assert not h.update(False, True, 1.0, 3.0)  # 30 ticks: 3 s
    h.set(True)
    assert h.on and h.update(False, False, 1.0, 3.0)  # stays on until clear holds
    h.set(False)
    assert not h.on


def test_on_one_course_a_gamma_out_of_its_prior_is_moved_along_the_ambiguity_the_measurements_keep():
    """with_plausible_scale: north at 28 m/s over ground, the estimate's steady wind 0 and gamma
    1.8 (a 10 m/s tailwind taken as pitot scale). Moved to gamma 1.25 (prior 1, sigma 0.1, 2.5
    sigma), the wind along the course takes the rest: eq. 24's f_z and u^b and the reading the
    estimate predicts are those of before, the airspeed is m dg lower, alpha unchanged (level);
    half the share moves half way; a gamma within the bound, share 0 or the setting 0: no move."""
    from airdata_estimator.model import evaluate as model_eval
    from airdata_estimator.samples import input_vector, predicted_pitot
    s = load_settings("real")
    assert s.gamma_plausible_sigmas == 2.5 and load_settings("default").gamma_plausible_sigmas == 0.0
    v_ground, gamma = 28.0, 1.8
    reading = v_ground * math.cos(ALPHA) / gamma
    sample = Sample(0.0, -v_ground ** 2 * (K0 + KA * ALPHA), 0.0, (v_ground, 0.0, 0.0), (0.0, ALPHA, 0.0), reading, 100.0)
    p = np.array([0.0, 0.0, 0.0, K0, KA, gamma])
    e = Estimate(0.0, np.zeros(3), p, np.eye(9) * 1e-4, v_ground, ALPHA, ALPHA, 0.0, True, OK)
    moved = with_plausible_scale(e, sample, s, 1.0)
    assert moved.p[5] == pytest.approx(1.25)
    assert moved.p[0] == pytest.approx(reading * 0.55 / math.cos(ALPHA)) and moved.p[1] == pytest.approx(0.0, abs=1e-12)
    u = input_vector(sample)
    assert model_eval("h", e.x, u, moved.p) == pytest.approx(model_eval("h", e.x, u, e.p), rel=1e-9)
    assert predicted_pitot(sample, e.x, moved.p) == pytest.approx(reading)
    assert moved.airspeed == pytest.approx(v_ground - reading * 0.55 / math.cos(ALPHA))
    assert moved.airspeed == pytest.approx(1.25 * reading / math.cos(ALPHA))  # gamma m / cos(alpha)
    assert moved.alpha_wind == pytest.approx(ALPHA) and moved.alpha_aero == pytest.approx(ALPHA)
    assert with_plausible_scale(e, sample, s, 0.5).p[5] == pytest.approx(1.8 - 0.5 * 0.55)
    assert with_plausible_scale(e, sample, s, 0.0) is e
    inside = dataclasses.replace(e, p=np.array([0.0, 0.0, 0.0, K0, KA, 1.2]))
    assert with_plausible_scale(inside, sample, s, 1.0) is inside
    assert with_plausible_scale(e, sample, load_settings("real", gamma_plausible_sigmas=0.0), 1.0) is e
    with pytest.raises(SettingsError, match="gamma_plausible_sigmas"):
        load_settings("real", gamma_plausible_sigmas=-1.0)


def test_one_course_widens_beta_by_the_crosswinds_prior():
    """wind_unswept_std reaches beta's standard deviation; 0 in the presets that do not set it."""
    from airdata_estimator.air_data import with_unswept_heading
    e = _estimate(10.0)
    sample = dataclasses.replace(_sample(10.0), euler=(0.0, ALPHA, 0.0))
    s = load_settings("real")
    assert s.wind_unswept_std == 5.0 and load_settings("default").wind_unswept_std == 0.0
    base = with_unswept_heading(e, sample, load_settings("real", wind_unswept_std=0.0), 0.6)
    wide = with_unswept_heading(e, sample, s, 0.6)
    assert output_uncertainty(wide, sample, s)["beta"] > 2 * output_uncertainty(base, sample, s)["beta"]
    with pytest.raises(SettingsError, match="wind_unswept_std"):
        load_settings("real", wind_unswept_std=-1.0)
