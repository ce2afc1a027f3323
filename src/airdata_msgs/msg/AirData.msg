# Air-data estimate at one estimator tick (or the simulator's truth, on its truth topic).
#
# header.stamp: the time of the sample the estimate refers to.
# header.frame_id: the frame of the wind vectors below. The estimator publishes wind in
#   "map" (ENU, REP-103: x east, y north, z up), the velocity of the air mass (where the
#   air moves TO), as mavros' wind_estimation does. Angles refer to the body frame
#   "base_link" (FLU); alpha and beta are frame-independent by their definitions below.
std_msgs/Header header

# True airspeed, the norm of the velocity relative to the air, m/s (seed eq. 4).
float64 airspeed
float64 airspeed_variance            # (m/s)^2

# Angle of attack, rad, positive nose up relative to the airflow: atan2(w_r, u_r) in FRD.
# alpha_aero: from the aerodynamic model, f_z = -K Va^2 (C_L0 + C_Lalpha alpha) (seed eq. 1).
# alpha_wind: from the wind triangle (seed eq. 2).
float64 alpha_aero
float64 alpha_aero_variance          # rad^2
float64 alpha_wind
float64 alpha_wind_variance          # rad^2

# Sideslip, rad: asin(v_r / Va) with v_r the body-y (right wing, FRD) relative velocity (seed eq. 3).
float64 beta
float64 beta_variance                # rad^2

# Wind, m/s, in header.frame_id: total = steady + turbulent. Covariance row-major 3x3, (m/s)^2.
# wind_covariance (the total's) also holds what the estimator's own covariance cannot: the
# lateral gust no sensor sees (at least the turbulence model's sigma_v^2 along body y) and
# the configured floors of the pitot scale and the lift line (along body x and z) and the
# steady wind's (across the flight path). wind_steady_covariance is the estimator's plus the
# configured steady-wind floor (estimator setting wind_s_std_floor) on east and north;
# wind_turbulent_covariance is the estimator's alone.
geometry_msgs/Vector3 wind
float64[9] wind_covariance
geometry_msgs/Vector3 wind_steady
float64[9] wind_steady_covariance
geometry_msgs/Vector3 wind_turbulent
float64[9] wind_turbulent_covariance

# Validity: false where the quantity is not observable or the estimator is not converged;
# consumers should then not act on it. beta_valid and wind_valid fall where the lateral gust
# no sensor sees makes beta's standard deviation exceed the estimator's beta_valid_std (2 deg)
# or the total wind's horizontal one exceed wind_valid_std (0.5 m/s); wind_steady is not
# covered by wind_valid. alpha_valid falls where alpha_aero's standard deviation exceeds
# alpha_valid_std (2 deg): in strong turbulence, where the estimate owes a lasting part of
# alpha to a gust (estimator setting gust_mean_tau), the lift line may be that far off.
# airspeed_valid falls where the airspeed's standard deviation exceeds airspeed_valid_std
# (1.5 m/s): with the real preset, until the heading has swept 180 deg since the start, since
# on one course the pitot scale and the wind along it cannot be told apart.
# vertical_wind_valid (wind.z) falls where the vertical wind does not beat "no vertical wind"
# by the estimate's own statistics: its mean square over the estimator's wind_d_valid_tau
# (60 s) within twice its mean variance (calm or light air, where it is noise), in the first
# 60 s of healthy flight, and while pitot_fault is true.
bool airspeed_valid
bool alpha_valid
bool beta_valid
bool wind_valid
bool vertical_wind_valid
# True while the pitot reading is judged inconsistent (blocked, drifting or missing);
# airspeed then comes from the aerodynamic model.
bool pitot_fault

# Stall margin: alpha_s minus the configured stall angle (estimator setting stall_alpha),
# rad; negative below the stall angle. alpha_s: alpha_aero and alpha_wind weighted by their
# inverse variances (air_data.stall_alpha_estimate). stall_warning: alpha_s + 2 sigma is past it.
float64 stall_margin
float64 stall_margin_variance        # rad^2
bool stall_warning
