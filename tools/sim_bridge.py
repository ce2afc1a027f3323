"""Where the simulator's samples become the estimator's inputs (the estimator never imports
uav_sim, the simulator never imports the estimator: this module, on the command-line layer,
does both). Used by ``airdata reproduce`` and the workspace integration tests."""
from __future__ import annotations

import numpy as np

from airdata_estimator.samples import Sample


def to_estimator_sample(s) -> Sample:
    """A uav_sim Sample (sensors) -> an airdata_estimator Sample (what a flight log holds)."""
    r = s.reading
    return Sample(s.t, float(r.accel[2]), float(r.gyro[1]), tuple(float(v) for v in r.gnss_velocity),
                  tuple(float(v) for v in r.attitude), float(r.pitot), float(r.altitude))


def truth_columns(samples) -> dict[str, np.ndarray]:
    """The columns airdata_estimator.evaluation reads from a flight log, from uav_sim samples."""
    cols = {
        "t": [s.t for s in samples],
        **{f"true_wind_{a}": [s.wind[i] for s in samples] for i, a in enumerate("ned")},
        "true_airspeed": [s.airspeed for s in samples],
        "true_alpha": [s.alpha for s in samples],
        "true_beta": [s.beta for s in samples],
        **{k: [s.reading.attitude[i] for s in samples] for i, k in enumerate(("roll", "pitch", "yaw"))},
        **{k: [s.reading.gnss_velocity[i] for s in samples] for i, k in enumerate(("vn", "ve", "vd"))},
        "pitot": [s.reading.pitot for s in samples],
    }
    return {k: np.asarray(v, float) for k, v in cols.items()}


def run_estimator(estimator, samples) -> dict[str, np.ndarray]:
    """Step ``estimator`` through uav_sim ``samples``; the estimate as columns (samples.COLUMNS)."""
    from airdata_estimator.samples import COLUMNS

    rows = np.array([estimator.step(to_estimator_sample(s)).row() for s in samples])
    return {c: rows[:, i] for i, c in enumerate(COLUMNS)}
