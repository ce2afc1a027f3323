"""The estimators by name: one ``step(sample) -> Estimate`` interface."""
from __future__ import annotations

from .ekf import EKF
from .mhe import MHE
from .settings import Settings

ESTIMATORS = {"mhe": MHE, "ekf": EKF}


def make_estimator(name: str, settings: Settings):
    return ESTIMATORS[name](settings)
