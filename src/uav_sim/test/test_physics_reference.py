"""Beard & McLain's Aerosonde chapter-4 reference cases: forces, moments and state
derivatives to 1e-6 relative (data: test/data/aerosonde_chap4_check.json, see its 'what')."""
import json
import pathlib

import numpy as np
import pytest

from uav_sim.aerodynamics import Airflow, Deflections, forces_and_moments
from uav_sim.airframe import load_airframe
from uav_sim.dynamics import InertiaTerms, airflow_of_state, gravity_direction, rigid_body_derivatives
from uav_sim.rotations import R_nb

REF = json.loads((pathlib.Path(__file__).parent / "data" / "aerosonde_chap4_check.json").read_text())
CASES = {c["name"]: c for c in REF["cases"]}


@pytest.fixture(scope="module")
def aerosonde():
    return load_airframe("aerosonde")


def test_airframe_file_matches_reference_parameters(aerosonde):
    p = REF["parameters"]
    assert aerosonde.mass == p["mass"] and aerosonde.inertia.Jxz == p["Jxz"]
    assert aerosonde.lift.C_Lalpha == p["C_L_alpha"] and aerosonde.pitch.C_mq == p["C_m_q"]
    assert aerosonde.roll_moment.Cdelta_r == p["C_ell_delta_r"] and aerosonde.yaw_moment.Cr == p["C_n_r"]
    assert aerosonde.propulsion.C_T2 == p["C_T2"] and aerosonde.environment.rho == p["rho"]


def _check(af, case, flow):
    x = np.array(case["state"])
    delta = Deflections(**case["delta"])
    fm = forces_and_moments(af, gravity_direction(x), tuple(x[10:13]), flow, delta)
    assert fm.thrust == pytest.approx(case["T_p"], rel=1e-6)
    assert fm.torque == pytest.approx(case["Q_p"], rel=1e-6)
    np.testing.assert_allclose(fm.as_list(), case["forces_moments"], rtol=1e-6, atol=1e-9)
    xdot = rigid_body_derivatives(x, fm, af, InertiaTerms.of(af))
    np.testing.assert_allclose(xdot, case["x_dot"], rtol=1e-6, atol=1e-9)


@pytest.mark.parametrize("name", ["case_1_initial_state", "case_2_stale_airflow"])
def test_cases_with_given_airflow(aerosonde, name):
    case = CASES[name]
    a = case["airflow_used"]
    _check(aerosonde, case, Airflow(a["Va"], a["alpha"], a["beta"], 0.0, 0.0, 0.0))


def test_case_3_airflow_from_wind_and_forces(aerosonde):
    case = CASES["case_3_with_wind"]
    x = np.array(case["state"])
    w = np.array(case["wind"])
    wind_ned = w[:3] + R_nb(x[6:10]) @ w[3:]  # the gust is given in body axes
    flow = airflow_of_state(x, wind_ned)
    expected = case["expected_airflow"]
    assert flow.Va == pytest.approx(expected["Va"], rel=1e-6)
    assert flow.alpha == pytest.approx(expected["alpha"], rel=1e-6)
    # the reference's beta is off in its 4th digit (see the case's note): 1e-3 relative
    assert flow.beta == pytest.approx(expected["beta"], rel=1e-3)
    # forces at the reference's own airflow, as its note says, to 1e-6
    _check(aerosonde, case, Airflow(expected["Va"], expected["alpha"], expected["beta"], 0.0, 0.0, 0.0))
