# Health of the estimator at one tick.
std_msgs/Header header

string estimator                    # e.g. "mhe", "ekf"
string solver                       # e.g. "ipopt", "sqpmethod-rti", "none" for a filter
int32 return_status                 # 0 solved; >0 solved with a warning; <0 failed (see status_text)
string status_text                  # the solver's own word for the return status
int32 iterations                    # solver iterations this tick
float64 solve_time                  # wall time of this tick's solve, s
float64 latency                     # wall time, s, from the input message that completed this
                                    # tick's sample (or the timer tick that formed it) to publication
bool input_driven                   # this tick ran on its completing input (false: on the timer)
float64 cost                        # optimal cost (MHE) or normalised innovation squared (filter)
int32 window_length                 # L: intervals in the horizon (0 for a filter)

# Excitation/observability indicator over the window, 0 (none) to 1 (well excited):
# how well the data of the window determine the estimated parameters.
float64 excitation
bool excited                        # excitation above its configured threshold

# Counters since start-up.
uint64 ticks                        # estimator ticks run
uint64 skipped_ticks                # sample times never estimated: the estimator fell more than
                                    # 5 samples behind (slow solves), or an input was missing
uint64 rejected_inputs              # input messages rejected (NaN/Inf, out of order, too old)
uint64 dropped_inputs               # input messages dropped (buffer overflow)
uint64 solver_failures              # solves that returned a failure
uint64 resets                       # resets to the prior (divergence detected)

bool pitot_fault                    # the pitot monitor withholds the pitot from the estimator
string pitot_status                 # its word: ok, no data, inconsistent with the lift (+-N %)
float64 pitot_consistency           # smoothed Va_pitot / Va_lift - 1 (NaN while not checkable)
uint64 pitot_fault_detections       # faults declared since start-up
