"""What the MHE computes besides its NLP (the estimator itself is tested on simulated flights, test/)."""
import math

import numpy as np
import pytest

from airdata_estimator.samples import heading_range, wrap_angle


def test_heading_range_is_that_of_the_unwrapped_headings():
    rng = np.random.default_rng(5)
    for _ in range(200):
        yaw = np.cumsum(rng.normal(0.0, 0.3, 21)) + rng.uniform(-10.0, 10.0)
        wrapped = list((yaw + math.pi) % (2.0 * math.pi) - math.pi)  # as an AHRS reports them
        u = np.unwrap(wrapped)
        assert heading_range(wrapped) == pytest.approx(u.max() - u.min(), abs=1e-12)


def test_heading_range_across_the_wrap_and_of_one_value():
    assert heading_range([math.pi - 0.05, -math.pi + 0.05]) == pytest.approx(0.1)  # through south, not round
    assert heading_range([0.3]) == 0.0


def test_wrap_angle_keeps_the_direction_in_minus_pi_to_pi():
    a = np.linspace(-20.0, 20.0, 401)
    w = wrap_angle(a)
    assert np.all((w >= -math.pi) & (w < math.pi))
    np.testing.assert_allclose(np.cos(w), np.cos(a), atol=1e-12)
    np.testing.assert_allclose(np.sin(w), np.sin(a), atol=1e-12)
    assert wrap_angle(math.pi) == pytest.approx(-math.pi) and wrap_angle(0.25) == pytest.approx(0.25)
