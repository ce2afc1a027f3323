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

``sysid``: a system-identification flight, as flight testers fly to identify a model
(best in calm air: ``--w6 0``). Circles for the wind, airspeeds from 2/3 to 4/3 of the
airframe's ``trim_airspeed`` (the X8's 12 to 24 m/s: slow flight approaches the stall, fast
flight separates scale from offset errors), climbs and descents, and elevator doublets
injected on top of the autopilot's command throughout (+-3 deg, 0.5 s each way, every 6 s:
they separate the pitch-rate lift from the elevator lift and the angle of attack):

| from t (s) | altitude (m) | course | airspeed (x trim) | X8 (m/s) |
|---|---|---|---|---|
| 0   | 100 | 0 deg | 1 | 18 |
| 20  | 100 | +6 deg/s circles | 1 | 18 |
| 140 | 120 | 90 deg | 24/18 | 24 |
| 200 | 120 | +6 deg/s circles | 13/18 | 13 |
| 290 | 120 | 300 deg | 12/18 | 12 |
| 340 | 90  | 200 deg | 1 | 18 |
| 400 | 140 | -6 deg/s circles | 20/18 | 20 |

(Until 2026-12-20 the airspeeds were these X8 m/s whatever the airframe: the Aerosonde,
trimmed at 25 m/s, was flown at 12-18 m/s and hit the ground in the first circles.)

480 s in all. It starts crabbed into the crosswind (``crab_start``): no start transient.
``paper`` keeps its historical start, nose on the course: the published results include the
transient that follows (and lean on its early excitation: with a crabbed start the paper
scenario's MHE alpha_aero over 5 seeds was 0.49 instead of 0.39 deg). ``straight`` started so
until 2026-12-25, when it was found that the X8 does not always come out of that transient
level at 100 m: in 3 of 48 steady winds (3-12 m/s from every 30 deg, no turbulence, 120 s)
it went into a lasting roll-yaw oscillation, sideslip up to 57-60 deg, full throttle, climbing
(6 m/s from 330 deg, 9 m/s from 30 and 330 deg; a 600-s flight in 9.2 m/s from 21 deg, seed
476, climbed to 1.2 km at alpha up to 32 deg). Crabbed, none of the 48 did; ``paper`` from its
nose-on start none either, nor the Aerosonde on ``straight`` from either start. Straight
flights simulated before that date, and the numbers the notes quote from them, had the
nose-on start.

``survey``: a mapping flight (lawnmower pattern), the mission small fixed-wing UAVs fly most:
level at 100 m, straight legs of 60 s alternately north and south (course 0 and 180
deg), joined by 180-deg turns of 30 s at 6 deg/s, right and left in turn (the step-over to
the next line); no circles before the first leg, which starts at 20 s. 600 s in all, crabbed
start (``crab_start``). Across the wind the crab is the same on both legs, so the legs do not
tell the pitot scale from the crosswind; only the turns do (README "What to expect").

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
    airspeed_factor: float | None = None  # times the airframe's trim airspeed; None: 1


@dataclasses.dataclass(frozen=True)
class Doublets:
    """Elevator doublets added to the autopilot's command: +amplitude for ``width`` s,
    then -amplitude for ``width`` s, every ``period`` s from ``start`` s on."""

    amplitude: float  # rad
    width: float  # s, each half
    period: float  # s
    start: float  # s

    def elevator(self, t: float) -> float:
        if t < self.start:
            return 0.0
        phase = (t - self.start) % self.period
        if phase < self.width:
            return self.amplitude
        if phase < 2.0 * self.width:
            return -self.amplitude
        return 0.0


@dataclasses.dataclass(frozen=True)
class Scenario:
    name: str
    duration: float  # s, default run length
    start_altitude: float  # m
    start_course: float  # rad
    phases: tuple[Phase, ...]
    doublets: Doublets | None = None
    # Start with the heading crabbed into the steady crosswind, so that the ground course
    # is the start course (simulator._initial_state). False: the nose on the course, as
    # the paper scenario has always started: the autopilot then turns into the wind in the
    # first seconds (a roll and sideslip transient of up to ~30 and ~15 deg).
    crab_start: bool = False

    def elevator_excitation(self, t: float) -> float:
        """Elevator (rad) added to the autopilot's command at time ``t`` (s)."""
        return 0.0 if self.doublets is None else self.doublets.elevator(t)

    def phase_at(self, t: float) -> Phase:
        current = self.phases[0]
        for ph in self.phases:
            if t >= ph.start:
                current = ph
        return current

    def command(self, t: float, airspeed: float) -> Command:
        """The autopilot's command at time ``t`` (s); ``airspeed`` (m/s): the airframe's trim
        airspeed, which the phase's ``airspeed_factor`` multiplies."""
        ph = self.phase_at(t)
        course = ph.course + ph.course_rate * (t - ph.start)
        return Command(airspeed=airspeed if ph.airspeed_factor is None else airspeed * ph.airspeed_factor, altitude=ph.altitude, course=course, course_rate=ph.course_rate)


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
        crab_start=True,  # nose on the course, the X8 departed in 3 of 48 steady winds (docstring)
    ),
    "sysid": Scenario(
        name="sysid", duration=480.0, start_altitude=100.0, start_course=0.0,
        phases=(
            Phase(0.0, 100.0, 0.0, 0.0, "level, trim"),
            Phase(20.0, 100.0, 0.0, 2.0 * math.pi / 60.0, "circles at trim (X8 18 m/s)", 1.0),
            Phase(140.0, 120.0, math.radians(90.0), 0.0, "fast (X8 24 m/s)", 24.0 / 18.0),
            Phase(200.0, 120.0, math.radians(90.0), 2.0 * math.pi / 60.0, "slow circles (X8 13 m/s)", 13.0 / 18.0),
            Phase(290.0, 120.0, math.radians(300.0), 0.0, "slow (X8 12 m/s)", 12.0 / 18.0),
            Phase(340.0, 90.0, math.radians(200.0), 0.0, "descent at trim (X8 18 m/s)", 1.0),
            Phase(400.0, 140.0, math.radians(200.0), -2.0 * math.pi / 60.0, "climbing left circles (X8 20 m/s)", 20.0 / 18.0),
        ),
        doublets=Doublets(amplitude=math.radians(3.0), width=0.5, period=6.0, start=20.0),
        crab_start=True,
    ),
}


def _survey_phases(first_leg: float = 20.0, leg: float = 60.0, turn: float = 30.0, legs: int = 10) -> tuple[Phase, ...]:
    """The ``survey`` lawnmower: ``legs`` straight legs of ``leg`` s alternately on course 0 and
    180 deg from ``first_leg`` s on, each pair joined by a 180-deg turn of ``turn`` s, right
    after a northbound leg and left after a southbound one."""
    rate = math.pi / turn
    phases = [Phase(0.0, 100.0, 0.0, 0.0, "level at 100 m, course 0")]
    t = first_leg
    for i in range(legs):
        course = 0.0 if i % 2 == 0 else math.pi
        phases.append(Phase(t, 100.0, course, 0.0, f"leg {i + 1}, course {math.degrees(course):.0f} deg"))
        t += leg
        if i < legs - 1:
            phases.append(Phase(t, 100.0, course, rate if i % 2 == 0 else -rate, f"turn {i + 1}, {'right' if i % 2 == 0 else 'left'}"))
            t += turn
    return tuple(phases)


SCENARIOS["survey"] = Scenario(name="survey", duration=600.0, start_altitude=100.0, start_course=0.0,
                               phases=_survey_phases(), crab_start=True)


class ScenarioError(ValueError):
    user_error = True


def get_scenario(name: str) -> Scenario:
    try:
        return SCENARIOS[name]
    except KeyError:
        raise ScenarioError(f"unknown scenario '{name}' (known: {', '.join(SCENARIOS)})") from None
