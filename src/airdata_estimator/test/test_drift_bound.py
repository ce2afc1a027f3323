"""drift_bound.py on a hand-made flight whose healthy innovation is zero but for one pair of
seconds: the threshold and every injected drift's delay follow by hand."""
import numpy as np
import pytest

from airdata_estimator.drift_bound import drift_detection_bound, oracle_flight

GAMMA, READING = 1.2, 15.0  # the true airspeed over the healthy reading; the healthy reading, m/s


def _flight(spike_mps: float, duration_s: float = 400.0) -> dict[str, np.ndarray]:
    """10 Hz, straight at 18 m/s in no wind; the reading spike_mps low over second 100 and as
    much high over second 101, exact otherwise."""
    n = int(round(duration_s * 10))
    t = 0.1 * np.arange(n)
    pitot = np.full(n, READING)
    pitot[1000:1010] -= spike_mps
    pitot[1010:1020] += spike_mps
    zero = np.zeros(n)
    return {"t": t, "vn": np.full(n, GAMMA * READING), "ve": zero, "vd": zero, "true_wind_s_n": zero,
            "true_wind_s_e": zero, "true_wind_s_d": zero, "true_airspeed": np.full(n, GAMMA * READING),
            "true_pitot": np.full(n, READING), "pitot": pitot}


@pytest.mark.parametrize("spike_mps, delay_s", [(2.0, 4.5), (3.0, 8.5)])
def test_a_drift_is_found_in_the_first_second_that_goes_below_the_healthy_low(spike_mps, delay_s):
    bound = drift_detection_bound([oracle_flight(_flight(spike_mps), 100.0)], skip_s=100.0)
    # healthy innovation after 100 s: -2.4 and +2.4 m/s (x gamma) on two of 300 seconds, else 0
    sd = GAMMA * spike_mps * np.sqrt(2 / 300)
    assert bound.test.sd_mps == pytest.approx(sd)
    assert bound.test.threshold_sd == pytest.approx(GAMMA * spike_mps / sd)
    # second j of the drift is READING (j + 0.45) / 60 low on average: found at the end of the first
    # j with GAMMA READING (j + 0.45) / 60 > GAMMA spike; visible once the last second's mean is
    # 1 m/s off, READING (t - 0.45) / 60 > 1, at 4.5 s
    assert bound.visible_after_s == pytest.approx(4.5)
    assert bound.delays_s.size == 19  # onsets 150, 160, ..., 330 s: each 60 s before the end
    np.testing.assert_allclose(bound.delays_s, delay_s, atol=1e-6)
    assert bound.share_within_target == (1.0 if delay_s <= 5.0 else 0.0)


def test_the_oracle_names_what_a_log_without_the_simulators_truth_lacks():
    truth = _flight(2.0)
    del truth["true_wind_s_e"], truth["true_pitot"]
    with pytest.raises(ValueError, match="true_wind_s_e, true_pitot"):
        oracle_flight(truth, 100.0)
