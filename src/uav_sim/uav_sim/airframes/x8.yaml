# Skywalker X8 flying wing: the seed paper's airframe.
# Figures from Gryte, Hann, Alam, Rohac, Johansen, Fossen, "Aerodynamic modeling of the
# Skywalker X8 Fixed-Wing Unmanned Aerial Vehicle", ICUAS 2018, as published in the
# parameter files x8_param.mat of the NTNU model repository (krisgry/x8) and of the pyfly
# simulator (eivindeb/pyfly); see ../shared/notes/x8-parameters.md. Where the two differ:
# pitch from the NTNU file; stall blending, parasitic drag, Oswald factor and propeller
# from pyfly (the seed's eq. 47-52 use the blended model). SI, rad, body FRD.
name: x8
source: "Gryte et al., ICUAS 2018; x8_param.mat (krisgry/x8, eivindeb/pyfly)"
mass: 3.364
# The source calls this inertia "very rough" (it violates the triangle inequality);
# the matrix is positive definite and integrates.
inertia: {Jx: 1.229, Jy: 0.1702, Jz: 0.8808, Jxz: 0.9343}
geometry: {S: 0.75, b: 2.1, c: 0.35714}
environment: {rho: 1.225, g: 9.81}
lift: {C_L0: 0.086736, C_Lalpha: 4.02033, C_Lq: 3.87, C_Ldelta_e: 0.278074, M: 50.0, alpha0: 0.267}
# The NTNU file's C_Ddelta_e multiplies delta_e^2 (not |delta_e| as seed eq. 51 prints).
drag: {C_Dp: 0.0102, e: 0.9935, C_Dq: 0.0, C_Ddelta_e: 0.063347, delta_e_form: square}
pitch: {C_m0: 0.02275, C_malpha: -0.4629, C_mq: -1.30124, C_mdelta_e: -0.2292}
side_force: {C0: 0.0, Cbeta: -0.223872, Cp: -0.137355, Cr: 0.083869, Cdelta_a: 0.043276, Cdelta_r: 0.0}
roll_moment: {C0: 0.0, Cbeta: -0.084896, Cp: -0.404198, Cr: 0.055521, Cdelta_a: 0.120188, Cdelta_r: 0.0}
yaw_moment: {C0: 0.0, Cbeta: 0.0283, Cp: 0.0043655, Cr: -0.072, Cdelta_a: -0.00339, Cdelta_r: 0.0}
# pyfly's propeller: C_prop 0.248, k_motor 37.42, torque k_T_P (k_Omega delta_t)^2.
propulsion: {model: simple, S_prop: 0.10179, C_prop: 0.248, k_motor: 37.42, k_T_P: 1.1871e-06, k_Omega: 797.1268}
# Flying wing: elevons, no rudder. Limits: 30 deg per elevon (our choice).
controls: {mixing: elevon, max_elevator: 0.5236, max_aileron: 0.5236, max_elevon: 0.5236}
trim_airspeed: 18.0
pitot_scale: 1.0
