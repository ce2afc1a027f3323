"""Missions: what the autopilot is commanded, as a function of time.

``paper`` (default), after seed section IV-D and its figures 3-4: the aircraft starts
airborne just after a hand or catapult launch (40 m above ground, at trim airspeed,
heading north), climbs to 100 m, flies circles at one per minute (what pilots fly before
handing over to the autopilot), then is commanded to 150 m and course 60 deg, later to
250 m and, at a second instant, to course 120 deg. Our times (the seed gives none):

| from t (s) | altitude (m) | course | what |
|---|---|---|---|
| 0   | 100 | 0 deg | launch at 40 m, climb (1.5 m/s reference rate) |
| 40  | 100 | +6 deg/s | three right-hand circles, one per minute |
| 220 | 150 | 60 deg | autopilot: climb and straight course |
| 400 | 250 | 60 deg | climb |
| 520 | 250 | 120 deg | turn, then straight to the end |

700 s in all; the airspeed command is the airframe's ``trim_airspeed`` (X8: 18 m/s). The last 300 s are straight,
steady flight, where the estimation problem is poorly observable (seed IV-D).

``straight``: level flight at 100 m, course 0, for tests.

Each phase says from when its commands count as steady (for the closed-loop checks):
``settle`` seconds after the altitude reference has reached its target.
"""
from __future__ import annotations

import dataclasses
import math

from .autopilot import Command


@dataclasses.dataclass(frozen=True)
class Phase:
    start: float  # s
    altitude: float  # m above ground
    course: float  # rad at the phase start
    course_rate: float = 0.0  # rad/s (circles)
    label: str = ""


@dataclasses.dataclass(frozen=True)
class Scenario:
    name: str
    duration: float  # s, default run length
    start_altitude: float  # m
    start_course: float  # rad
    phases: tuple[Phase, ...]

    def phase_at(self, t: float) -> Phase:
        current = self.phases[0]
        for ph in self.phases:
            if t >= ph.start:
                current = ph
        return current

    def command(self, t: float, airspeed: float) -> Command:
        """The autopilot's command at time ``t`` (s), flying at ``airspeed`` (m/s)."""
        ph = self.phase_at(t)
        course = ph.course + ph.course_rate * (t - ph.start)
        return Command(airspeed=airspeed, altitude=ph.altitude, course=course, course_rate=ph.course_rate)


SCENARIOS = {
    "paper": Scenario(
        name="paper", duration=700.0, start_altitude=40.0, start_course=0.0,
        phases=(
            Phase(0.0, 100.0, 0.0, 0.0, "launch and climb"),
            Phase(40.0, 100.0, 0.0, 2.0 * math.pi / 60.0, "circles, one per minute"),
            Phase(220.0, 150.0, math.radians(60.0), 0.0, "150 m, course 60 deg"),
            Phase(400.0, 250.0, math.radians(60.0), 0.0, "250 m"),
            Phase(520.0, 250.0, math.radians(120.0), 0.0, "course 120 deg"),
        ),
    ),
    "straight": Scenario(
        name="straight", duration=120.0, start_altitude=100.0, start_course=0.0,
        phases=(Phase(0.0, 100.0, 0.0, 0.0, "level, course 0"),),
    ),
}


class ScenarioError(ValueError):
    user_error = True


def get_scenario(name: str) -> Scenario:
    try:
        return SCENARIOS[name]
    except KeyError:
        raise ScenarioError(f"unknown scenario '{name}' (known: {', '.join(SCENARIOS)})") from None
