"""Wind: a steady part plus Dryden turbulence in NED (seed section II-B, eq. 6-12).

Steady wind: given as a speed and a meteorological direction, the direction the wind
blows FROM, clockwise from north: 90 deg is wind from the east, moving west, so its NED
velocity is ``-speed * (cos(dir), sin(dir), 0)``.

Turbulence: the seed's first-order Gauss-Markov form of the Dryden model (eq. 8), one
process per NED axis, driven by the airspeed Va, with the MIL-F-8785C low-altitude scales:

    L_u = L_v = h / (0.177 + 0.0027 h)^1.2,   L_w = h                     (eq. 9, 10; h in m)
    sigma_w = 0.1 W6,  sigma_u = sigma_v = sigma_w / (0.177 + 0.0027 h)^0.4   (eq. 12, 11)

**Choice (erratum of eq. 11):** the seed prints sigma_u = W6 / (0.177 + 0.0027 h)^0.4,
without the factor 0.1 of MIL-F-8785C (and MIL-HDBK-1797); that would be 7.5 m/s rms at
150 m for W6 = 6 m/s. We use the standard: sigma_u = sigma_v = 0.1 W6 / (...)^0.4.

**Discretisation:** eq. 8 is Euler's step of du/dt = -(Va/L) u + sigma sqrt(2 Va/L) n(t)
(n unit white noise). We step this process exactly over each interval dt:
u_{k+1} = a u_k + sigma sqrt(1 - a^2) eta_k, a = exp(-Va dt / L), eta ~ N(0, 1). For
Va dt / L << 1 that is eq. 8; it keeps the stationary standard deviation sigma and the
correlation time L / Va exact at any dt (Euler's step inflates the variance by 1/(1 - Va dt/(2L))).

**Altitude range:** the low-altitude model holds for 10 ft to 1000 ft (3.048 m to
304.8 m); h is clamped to that range (below 3 m the scales would collapse to zero).
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

H_MIN = 3.048  # m, 10 ft
H_MAX = 304.8  # m, 1000 ft


def steady_wind_ned(speed: float, from_deg: float) -> np.ndarray:
    """NED velocity (m/s) of the air for a wind of ``speed`` blowing FROM ``from_deg`` (deg from north)."""
    d = math.radians(from_deg)
    return np.array([-speed * math.cos(d), -speed * math.sin(d), 0.0])


def length_scales(h: float) -> tuple[float, float, float]:
    """(L_u, L_v, L_w), m, at altitude above ground ``h`` (m), seed eq. 9-10."""
    h = min(max(h, H_MIN), H_MAX)
    Lu = h / (0.177 + 0.0027 * h) ** 1.2
    return Lu, Lu, h


def intensities(h: float, w6: float) -> tuple[float, float, float]:
    """(sigma_u, sigma_v, sigma_w), m/s, for wind speed ``w6`` 6 m above ground (MIL-F-8785C)."""
    h = min(max(h, H_MIN), H_MAX)
    sigma_w = 0.1 * w6
    sigma_u = sigma_w / (0.177 + 0.0027 * h) ** 0.4
    return sigma_u, sigma_u, sigma_w


@dataclasses.dataclass
class DrydenTurbulence:
    """Turbulent wind in NED (seed eq. 8): ``step(dt, Va, h)`` advances and returns it."""

    w6: float  # wind speed 6 m above ground, m/s
    rng: np.random.Generator
    state: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(3))

    def start_stationary(self, Va: float, h: float) -> None:
        """Draw the initial turbulence from its stationary distribution at (Va, h)."""
        self.state = np.array(intensities(h, self.w6)) * self.rng.standard_normal(3)

    def step(self, dt: float, Va: float, h: float) -> np.ndarray:
        Ls = length_scales(h)
        sig = intensities(h, self.w6)
        eta = self.rng.standard_normal(3)
        Va = max(Va, 0.0)
        for i in range(3):
            a = math.exp(-Va * dt / Ls[i])
            self.state[i] = a * self.state[i] + sig[i] * math.sqrt(1.0 - a * a) * eta[i]
        return self.state.copy()
