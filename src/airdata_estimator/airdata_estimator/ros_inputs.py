"""The estimator node's input side without ROS: frame conversions and time alignment.

**Frames (the one place where they are converted).** ROS messages follow REP-103: world
ENU (x east, y north, z up), body FLU (x forward, y left, z up), quaternions (x, y, z, w)
of FLU relative to ENU. The estimator core works in NED/FRD as the paper does.

**Time.** Every input is buffered by its stamp. A sample at time t takes, per input,
the linear interpolation between the last message at or before t and the first after
it; if none has arrived after t yet, the last one before t, if it is at most ``max_age``
old (zero-order hold). Nothing is ever taken from after t alone (no extrapolation,
nothing "from the future"). Messages with NaN/Inf values, or stamped older than the
newest of their input by more than ``max_age``, are rejected and counted.
"""
from __future__ import annotations

import bisect
import collections
import dataclasses
import math

import numpy as np

from .samples import Sample, wrap_angle

R_ENU_NED = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])  # its own inverse
R_FLU_FRD = np.diag([1.0, -1.0, -1.0])  # its own inverse

ROLES = ("imu", "attitude", "gnss_velocity", "pitot", "altitude")

# Where each input role comes from, and its message type or frame: the estimator node's
# parameters (``<role>_topic``, ``attitude_type``, ``gnss_velocity_frame``, ``altitude_type``)
# and ``airdata import rosbag``'s ``-p``, one table for both. ``uav_sim``: the simulator node's
# topics (relative names); ``mavros``: an ArduPilot or PX4 autopilot through mavros.
PROFILES = {
    "uav_sim": {
        "imu_topic": "imu", "attitude_topic": "attitude", "attitude_type": "quaternion_stamped",
        "gnss_velocity_topic": "gnss/velocity", "gnss_velocity_frame": "enu", "vertical_velocity_topic": "none",
        "pitot_topic": "pitot/differential_pressure", "altitude_topic": "altitude", "altitude_type": "point_stamped",
    },
    "mavros": {
        "imu_topic": "/mavros/imu/data", "attitude_topic": "/mavros/imu/data", "attitude_type": "imu",
        "gnss_velocity_topic": "/mavros/global_position/raw/gps_vel", "gnss_velocity_frame": "enu",
        # raw/gps_vel is GPS_RAW_INT's speed and course: mavros never sets its z. The down velocity
        # is then the autopilot's fused one (local_position/velocity_local, ENU), as ALFA's log
        "vertical_velocity_topic": "/mavros/local_position/velocity_local",
        "pitot_topic": "/mavros/imu/diff_pressure", "altitude_topic": "/mavros/global_position/rel_alt",
        "altitude_type": "float64",
    },
}
INPUT_KEYS = tuple(PROFILES["uav_sim"])
INPUT_CHOICES = {"attitude_type": ("quaternion_stamped", "imu"), "gnss_velocity_frame": ("enu", "body_flu"),
                 "altitude_type": ("point_stamped", "float64")}


def input_config(profile: str, overrides=None) -> dict[str, str]:
    """A profile's topics and types with ``overrides`` (key -> value; "" or None keeps the
    profile's). ValueError, naming the key, for an unknown profile, key or choice."""
    if profile not in PROFILES:
        raise ValueError(f"'profile' must be one of {', '.join(PROFILES)}, not '{profile}'")
    overrides = dict(overrides or {})
    unknown = [k for k in overrides if k not in INPUT_KEYS]
    if unknown:
        raise ValueError(f"'{unknown[0]}' is not an input parameter (known: {', '.join(INPUT_KEYS)})")
    cfg = {k: (overrides.get(k) or v) for k, v in PROFILES[profile].items()}
    for key, allowed in INPUT_CHOICES.items():
        if cfg[key] not in allowed:
            raise ValueError(f"'{key}' must be one of {', '.join(allowed)}, not '{cfg[key]}'")
    return cfg


def enu_to_ned(v) -> np.ndarray:
    return R_ENU_NED @ np.asarray(v, dtype=float)


def ned_to_enu(v) -> np.ndarray:
    return R_ENU_NED @ np.asarray(v, dtype=float)


def covariance_ned_to_enu(cov) -> np.ndarray:
    """A 3x3 covariance of an NED vector as the covariance of the same vector in ENU."""
    return R_ENU_NED @ np.asarray(cov, dtype=float) @ R_ENU_NED.T


def flu_to_frd(v) -> np.ndarray:
    return R_FLU_FRD @ np.asarray(v, dtype=float)


def quaternion_enu_flu_to_euler_ned_frd(x: float, y: float, z: float, w: float) -> tuple[float, float, float]:
    """Quaternion of FLU relative to ENU (ROS order, normalised here) -> (roll, pitch, yaw) of
    FRD relative to NED (ZYX Euler angles, rad; pitch in [-pi/2, pi/2]).

    Closed form rather than scipy's ``Rotation`` (the same numbers to 1e-12, test_ros_inputs):
    the node converts every attitude message here, and scipy took 236 us a call, this 13 us
    (at 100 attitude messages a second: 2.4 % of a core against 0.1 %; 2026-12-17)."""
    n = math.sqrt(x * x + y * y + z * z + w * w)
    x, y, z, w = x / n, y / n, z / n, w / n
    R_enu_flu = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                          [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                          [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    R = R_ENU_NED @ R_enu_flu @ R_FLU_FRD  # FRD -> NED
    roll = math.atan2(R[2, 1], R[2, 2])
    pitch = math.asin(max(-1.0, min(1.0, -R[2, 0])))
    yaw = math.atan2(R[1, 0], R[0, 0])
    return roll, pitch, yaw


def airspeed_from_differential_pressure(dp: float, rho: float) -> float:
    """Pitot reading u_r^m (m/s) from the differential pressure (Pa): sqrt(2 dp / rho), signed."""
    return math.copysign(math.sqrt(2.0 * abs(dp) / rho), dp)


@dataclasses.dataclass
class InputStats:
    received: int = 0
    rejected: int = 0
    dropped: int = 0
    last_stamp: float = -math.inf
    arrival_times: collections.deque = dataclasses.field(default_factory=lambda: collections.deque(maxlen=50))

    def rate(self) -> float:
        """Message rate (Hz) over the recent stamps."""
        ts = self.arrival_times
        return (len(ts) - 1) / (ts[-1] - ts[0]) if len(ts) >= 2 and ts[-1] > ts[0] else 0.0


class InputBuffer:
    """Stamped values of one input role; ``angles`` marks entries interpolated on the circle."""

    def __init__(self, size: int, angles: tuple[int, ...] = (), max_age: float = 0.5, capacity: int = 400):
        self.size, self.angles, self.max_age = size, angles, max_age
        self.stamps: collections.deque = collections.deque(maxlen=capacity)
        self.values: collections.deque = collections.deque(maxlen=capacity)
        self.stats = InputStats()

    def add(self, stamp: float, values) -> bool:
        """Buffer a message; False (and counted) if rejected (NaN/Inf, duplicate, too old)."""
        v = np.asarray(values, dtype=float).ravel()
        self.stats.received += 1
        if v.size != self.size or not all(map(math.isfinite, v.tolist())) or not math.isfinite(stamp):
            self.stats.rejected += 1
            return False
        if self.stamps and stamp <= self.stamps[-1]:
            if stamp < self.stamps[-1] - self.max_age or stamp == self.stamps[-1]:
                self.stats.rejected += 1  # too old or a duplicate
                return False
            if len(self.stamps) == self.stamps.maxlen:
                self.stamps.popleft()
                self.values.popleft()
                self.stats.dropped += 1
            i = bisect.bisect(list(self.stamps), stamp)  # slightly out of order: insert in place
            self.stamps.insert(i, stamp)
            self.values.insert(i, v)
        else:
            if len(self.stamps) == self.stamps.maxlen:
                self.stats.dropped += 1
            self.stamps.append(stamp)
            self.values.append(v)
        self.stats.last_stamp = max(self.stats.last_stamp, stamp)
        self.stats.arrival_times.append(stamp)
        return True

    def at(self, t: float) -> np.ndarray | None:
        """The value at time t (see module doc), or None if it cannot be formed."""
        if not self.stamps or self.stamps[0] > t:
            return None
        stamps = list(self.stamps)
        i = bisect.bisect_right(stamps, t) - 1  # last at or before t
        t0, v0 = stamps[i], self.values[i]
        if i + 1 < len(stamps):
            t1, v1 = stamps[i + 1], self.values[i + 1]
            if t1 - t0 > 2.0 * self.max_age:
                return None  # a gap: do not bridge it
            f = (t - t0) / (t1 - t0)
            d = v1 - v0
            for k in self.angles:
                d[k] = wrap_angle(d[k])
            out = v0 + f * d
            for k in self.angles:
                out[k] = wrap_angle(out[k])
            return out
        return v0.copy() if t - t0 <= self.max_age else None

    def age(self, now: float) -> float:
        return now - self.stats.last_stamp


class SampleAssembler:
    """Buffers per role; ``sample(t)`` forms the estimator's sample, or says what is missing."""

    def __init__(self, max_age: float = 0.5, gnss_latency: float | tuple[float, float] = 0.0,
                 pitot_timeout: float = 2.0, vertical_velocity: bool = False):
        # s: the GNSS velocity of time t arrives stamped t + latency; (horizontal, vertical)
        # where the two differ (Settings.gnss_latencies)
        self.gnss_latency = (gnss_latency,) * 2 if np.isscalar(gnss_latency) else tuple(gnss_latency)
        self.pitot_timeout = pitot_timeout  # s without pitot messages before the pitot counts as gone
        self._first_t: float | None = None  # the first sample time asked for
        self.buffers = {
            "imu": InputBuffer(4, max_age=max_age),  # (f_x, f_y, f_z, q), FRD
            "attitude": InputBuffer(3, angles=(0, 1, 2), max_age=max_age),  # roll, pitch, yaw (NED/FRD)
            "gnss_velocity": InputBuffer(3, max_age=max_age),  # NED
            "pitot": InputBuffer(1, max_age=max_age),  # u_r^m
            "altitude": InputBuffer(1, max_age=max_age),  # h
        }
        if vertical_velocity:  # the down velocity from its own source (the autopilot's fused one)
            self.buffers["vertical_velocity"] = InputBuffer(1, max_age=max_age)  # NED down, m/s

    def specific_force(self, t: float) -> np.ndarray | None:
        """The specific force (FRD, m/s^2, shape (3,)) at t, as ``sample(t)`` takes f_z."""
        imu = self.buffers["imu"].at(t)
        return None if imu is None else np.asarray(imu[:3], dtype=float)

    def _pitot_gone(self, t: float) -> bool:
        """No pitot message for ``pitot_timeout`` s before t (or since the first sample time)."""
        last = self.buffers["pitot"].stats.last_stamp
        since = last if math.isfinite(last) else (t if self._first_t is None else self._first_t)
        return t - since >= self.pitot_timeout

    def _stamp_for(self, role: str, t: float, last: bool = True) -> float:
        """The stamp a role's message for sample time t carries: the GNSS velocity t + latency
        (``last``: the later of its horizontal and vertical latency, else the earlier; with a
        ``vertical_velocity`` role, the horizontal's, and that role's the vertical's)."""
        h, v = self.gnss_latency
        if role == "vertical_velocity":
            return t + v
        if role != "gnss_velocity":
            return t
        if "vertical_velocity" in self.buffers:
            return t + h
        return t + (max(h, v) if last else min(h, v))

    def first_time(self, period: float) -> float | None:
        """The earliest sample time on the grid ``k * period`` (s) that every role's oldest
        buffered message reaches (the GNSS velocity's stamp less its latency), or None while a
        role has sent nothing. The node starts its grid there, so the first inputs are used
        and where a flight starts does not depend on when the node's timer first fires."""
        firsts = []
        for role, buf in self.buffers.items():
            if not buf.stamps:
                return None
            firsts.append(buf.stamps[0] - self._stamp_for(role, 0.0, last=False))
        return math.ceil(round(max(firsts) / period, 6)) * period

    def ready(self, t: float) -> bool:
        """Every role has a message stamped at or after t (the GNSS velocity: t + latency), so
        ``sample(t)`` interpolates and no later message can change it; a gone pitot does not
        hold it up. What lets the node run a tick as soon as its last input arrives."""
        for role, buf in self.buffers.items():
            if not buf.stats.last_stamp >= self._stamp_for(role, t) and not (role == "pitot" and self._pitot_gone(t)):
                return False
        return True

    def sample(self, t: float) -> tuple[Sample | None, list[str]]:
        """The sample at ``t`` and the roles without a usable input. Any role missing: no sample,
        except the pitot once it has sent nothing for ``pitot_timeout`` seconds (a dropout, or
        never a message since the first sample time asked for): the sample is then formed with
        ``pitot`` NaN and the estimators run without it. (A pitot that is only late or has a
        short gap, as under load, is waited for like the other roles.)"""
        if self._first_t is None:
            self._first_t = t
        values, missing = {}, []
        down = self.buffers.get("vertical_velocity", self.buffers["gnss_velocity"])
        for role, buf in self.buffers.items():
            if role == "gnss_velocity":  # north and east at the horizontal latency, down at the vertical
                h, d = buf.at(t + self.gnss_latency[0]), down.at(t + self.gnss_latency[1])
                v = None if h is None or d is None else np.array([h[0], h[1], d[-1]])
            else:
                v = buf.at(self._stamp_for(role, t))
            if v is None:
                missing.append(role)
            values[role] = v
        if [m for m in missing if m != "pitot"]:
            return None, missing
        if "pitot" in missing and not self._pitot_gone(t):
            return None, missing
        imu, att, vel = values["imu"], values["attitude"], values["gnss_velocity"]
        pitot = math.nan if values["pitot"] is None else float(values["pitot"][0])
        return Sample(t, float(imu[2]), float(imu[3]), tuple(vel), tuple(att), pitot,
                      float(values["altitude"][0])), missing
