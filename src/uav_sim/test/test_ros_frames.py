import math

import numpy as np

from uav_sim.ros_frames import euler_ned_frd_to_quaternion_enu_flu, frd_to_flu, ned_to_enu
from scipy.spatial.transform import Rotation


def test_vectors():
    np.testing.assert_allclose(ned_to_enu([1.0, 2.0, 3.0]), [2.0, 1.0, -3.0])
    np.testing.assert_allclose(frd_to_flu([1.0, 2.0, 3.0]), [1.0, -2.0, -3.0])


def test_attitude_level_north_is_enu_yaw_90():
    """Level, nose north (NED yaw 0) is ENU yaw +90 deg (REP-103: yaw from east, counter-clockwise)."""
    q = euler_ned_frd_to_quaternion_enu_flu(0.0, 0.0, 0.0)
    yaw, pitch, roll = Rotation.from_quat(q).as_euler("ZYX")
    np.testing.assert_allclose([roll, pitch, yaw], [0.0, 0.0, math.pi / 2], atol=1e-12)


def test_attitude_maps_body_axes_consistently():
    roll, pitch, yaw = 0.3, -0.2, 1.1
    R_ned_frd = Rotation.from_euler("ZYX", [yaw, pitch, roll]).as_matrix()
    R_enu_flu = Rotation.from_quat(euler_ned_frd_to_quaternion_enu_flu(roll, pitch, yaw)).as_matrix()
    v_frd = np.array([1.0, -0.5, 0.25])
    # rotating then converting frames equals converting then rotating
    np.testing.assert_allclose(ned_to_enu(R_ned_frd @ v_frd), R_enu_flu @ frd_to_flu(v_frd), atol=1e-12)
    # in ENU/FLU: right-wing-down roll stays positive, nose-up pitch is negative (about y = left),
    # yaw is counted from east counter-clockwise
    yaw_e, pitch_e, roll_e = Rotation.from_matrix(R_enu_flu).as_euler("ZYX")
    np.testing.assert_allclose([roll_e, pitch_e, yaw_e], [roll, -pitch, math.pi / 2 - yaw], atol=1e-12)
