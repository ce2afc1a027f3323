# Estimated lift coefficients and pitot scale at one estimator tick.
#
# K = rho S / (2 m), 1/m (air density rho, wing area S, mass m): the seed paper estimates
# the products K*C_L0 and K*C_Lalpha, not C_L0 and C_Lalpha alone (seed eq. 1, 14).
std_msgs/Header header

float64 k_cl0                       # K*C_L0, 1/m
float64 k_cl0_variance              # (1/m)^2
float64 k_clalpha                   # K*C_Lalpha, 1/(m rad)
float64 k_clalpha_variance          # (1/(m rad))^2
# Pitot scale gamma, dimensionless: longitudinal relative airspeed u_r = gamma * pitot reading.
float64 gamma
float64 gamma_variance
