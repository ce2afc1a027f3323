"""airdata_estimator: moving-horizon estimation of wind and aerodynamic coefficients."""
