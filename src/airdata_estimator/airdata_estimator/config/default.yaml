# Our default: the paper's tuning (paper.yaml) with two changes, chosen on tuning flights
# (paper scenario, seeds 100 and 101; never on the seeds we report):
#  - c scheduled by excitation: the paper's c = 20 in straight flight, down to c = 1 in
#    turns (arrival_weight_excited; settings.py): with a constant c = 20 the lift
#    coefficients converge too slowly here (K*C_Lalpha ~0.3-0.45 of ~0.5 after 700 s),
#    with a constant c = 1 the unobservable wind drifts in straight flight;
#  - the u^b measurement variance 1e-3 (m/s)^2 instead of 0.1: the wind triangle of eq. 24
#    row 2 has no model error, only sensor noise, and the looser value left the airspeed
#    worse than the raw pitot (0.13 against 0.05 m/s RMSE).
# Vector orders: x = (u_t, v_t, w_t) NED;
# p = (u_s, v_s, w_s, K*C_L0, K*C_Lalpha, gamma); measurements (f_z, u^b);
# W = (3 turbulence process noises, input noise on u^b, v^b, w^b, u_r^m).
# The solver (settings.py, mhe_nlp.py): "rti" with rti_iterations 2 = the paper's NLP with
# the collocation states eliminated exactly, two Gauss-Newton SQP steps per tick from
# the shifted previous solution, each QP solved by HPIPM with the window's stage structure,
# the NLP's functions compiled (codegen: true). On the paper flight (seed 0, 400 s) its RMSEs
# are within 0.3 % of the converged solution ("ipopt"/"fast": alpha_aero 0.185 vs 0.188 deg,
# beta 2.758 vs 2.756 deg, airspeed 0.0343 vs 0.0342 m/s) at about half of fast's time; one
# step (rti_iterations 1) loses 5-17 %. "fast" (the same SQP to convergence) stays
# selectable: `solver: fast` in a copy of this file (`--config FILE`, or the node's `config`
# parameter).
solver: rti
rti_iterations: 2
rate: 10.0                 # Hz (seed V)
window: 20                 # L (seed V: L = 20)
collocation_degree: 5      # d (seed IV-B)
arrival_weight: 20.0       # c = L in straight flight (seed V-A)
arrival_weight_excited: 1.0  # c in turns (heading change >= excitation_yaw_range over the window)
excitation_yaw_range: 0.1745 # rad, 10 deg
x0: [0.0, 0.0, 0.0]                          # eq. 54
p0: [0.0, 0.0, 0.0, 0.01, 0.0, 1.0]          # eq. 54
P0: [1.0e-5, 1.0e-5, 1.0e-5, 1.0e-2, 1.0e-2, 1.0e-5, 1.0e-5, 3.0e-3, 1.0e-8]   # eq. 55
# eq. 56, given here already multiplied by dT = 0.1 s. The turbulence entries (1, 1, 1) dT
# are the paper's (1e-2, 1e-2, 1) dT rescaled to the MIL-F-8785C intensities (see W below).
Q: [1.0e-1, 1.0e-1, 1.0e-1, 1.0e-7, 1.0e-7, 1.0e-13, 1.0e-13, 1.0e-21, 1.0e-21]
R_normal: [1.0, 1.0e-3]    # eq. 57 with u^b variance 1e-3 (the paper: 0.1)
R_maneuver: [1.2, 1.0e-3]  # eq. 58, when |q| >= 0.2 rad/s anywhere in the window
q_threshold: 0.2
# eq. 59. The turbulence weights (1, 1, 1) are the paper's (1e-2, 1e-2, 1): its eq. 11
# lacks the standard's factor 0.1 on sigma_u, sigma_v, which its weights 1e-2 undo
# (0.1^2 = 1e-2); with the standard's intensities (model.py) the same noise power is 1.
# The input-noise weights 1e-3 are the paper's printed values (a variance of
# (0.03 m/s)^2), not the simulated sensor noise (0.001 m/s)^2 that IV-C says they equal.
W: [1.0, 1.0, 1.0, 1.0e-3, 1.0e-3, 1.0e-3, 1.0e-3]
p_min: [-inf, -inf, -inf, -0.1, 0.0, 0.0]    # eq. 53 (no bounds on the winds)
p_max: [inf, inf, inf, 0.2, 1.0, 2.0]
kappa: -21.0               # eq. 34 (n_a + kappa = 3)
arrival_mean: predicted    # eq. 39-40: the arrival mean is the UKF's prediction
turbulence_w6: auto        # W6 from the estimated steady wind (the paper used the true 6 m/s)
turbulence_w6_min: 1.0
# The steady wind's cross-check (settings.py, circle_fit.py; real.yaml says how 90 s and 1 m/s
# were chosen). It changes no estimate, only the standard deviations where the steady wind is
# farther than 1 m/s from a wind-triangle fit over the last full circle. With this preset on
# the paper scenario (tuning seeds 100, 101): steady wind 2-sigma coverage north 0.00 -> 0.54
# and 0.00 -> 1.00 (seed 101's north wind is 1.1 m/s off), east 0.17 -> 0.75, 0.21 -> 1.00;
# the paper's sensors in 8 m/s with W6 8 (session 10's flight, seed 62): airspeed 0.62 -> 0.99.
cross_check_span: 90.0
# While the cross-check widens, the pitot monitor's fixed threshold doubles (0.15 -> 0.30;
# its spread-based one is not scaled; pitot_monitor.py): on four flights in 8-12 m/s (seeds
# 50, 57, 61, 62, realistic sensors, `real`) the lift check called a healthy pitot faulty for
# 23-365 s (230-3650 ticks) with statistics of 0.17-0.25 against 0.15, each time while the
# steady wind was 1.7-3.7 m/s from the fit; with 2: no false fault on any of them. The 6 m/s
# flights' drifts (training seeds 20, 22, 24) are found at the same tick as with 1; a drift
# in 10 m/s from 60 (seed 73) 27.3 s after it showed, against 20.2 s with 1 (and 2 false
# alarms before it with 1, none with 2). Scaling the spread-based threshold too hid that drift.
cross_check_fault_factor: 2.0
