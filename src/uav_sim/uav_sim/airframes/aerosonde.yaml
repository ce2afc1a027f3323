# Aerosonde UAV of Beard & McLain, "Small Unmanned Aircraft: Theory and Practice"
# (Princeton University Press, 2012; 2nd-edition propeller model), chapter 4 and
# appendix E, as used by the book's public Python simulator. Figures from
# ../shared/data/reference/aerosonde_chap4_check.json. SI, rad, body FRD.
name: aerosonde
source: "Beard & McLain, Small Unmanned Aircraft (2012), ch. 4 / app. E; mavsim chapter-4 check"
mass: 11.0
inertia: {Jx: 0.8244, Jy: 1.135, Jz: 1.759, Jxz: 0.1204}
geometry: {S: 0.55, b: 2.8956, c: 0.18994}
environment: {rho: 1.2682, g: 9.81}
lift: {C_L0: 0.23, C_Lalpha: 5.61, C_Lq: 7.95, C_Ldelta_e: 0.13, M: 50.0, alpha0: 0.47}
# The book's model adds C_Ddelta_e * delta_e (linear); C_D_0 and C_D_alpha of the book's
# table are not used by its force model (C_D = C_D_p + C_L^2 / (pi e AR)).
drag: {C_Dp: 0.0, e: 0.9, C_Dq: 0.0, C_Ddelta_e: 0.0135, delta_e_form: linear}
pitch: {C_m0: 0.0135, C_malpha: -2.74, C_mq: -38.21, C_mdelta_e: -0.99}
side_force: {C0: 0.0, Cbeta: -0.98, Cp: 0.0, Cr: 0.0, Cdelta_a: 0.075, Cdelta_r: 0.19}
roll_moment: {C0: 0.0, Cbeta: -0.13, Cp: -0.51, Cr: 0.25, Cdelta_a: 0.17, Cdelta_r: 0.0024}
yaw_moment: {C0: 0.0, Cbeta: 0.073, Cp: 0.069, Cr: -0.095, Cdelta_a: -0.011, Cdelta_r: -0.069}
propulsion:
  model: motor_propeller
  D_prop: 0.508
  KV_rpm_per_volt: 145.0
  R_motor: 0.042
  i0: 1.5
  V_max: 44.4
  C_Q0: 0.00523
  C_Q1: 0.00497
  C_Q2: -0.01664
  C_T0: 0.09357
  C_T1: -0.06044
  C_T2: -0.1079
# Limits: 45 deg on each surface (our choice).
controls: {mixing: conventional, max_elevator: 0.7854, max_aileron: 0.7854, max_rudder: 0.7854}
trim_airspeed: 25.0
pitot_scale: 1.0
# Autopilot: the outer loops of the book's public simulator (mavsim, control_parameters.py:
# wn_course = wn_roll / 20, wn_altitude = wn_pitch / 30; its altitude loop limits the pitch
# command to 30 deg). With the X8's 8 and 12 (and 15 deg) this airframe limit-cycled in the
# scenarios' 6 deg/s circles in calm air (roll 5-34 deg, alpha -0.3..6.4 deg, period 2.8 s)
# and could not hold its altitude below about 20 m/s (sinking 1 m/s at 18 m/s: the pitch
# loop's steady error at the cruise trim's elevator left no room under 15 deg).
autopilot: {W_chi: 20.0, W_h: 30.0, theta_max: 0.5236}
