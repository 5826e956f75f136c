# The RSU's own state, latched on ~status once a second and at every change.
Header header
# The plan in force: crosswalk, four-way or manual, and its durations.
string mode
float64 green_s
float64 red_s
# An accepted edit waits for the next phase boundary (its durations).
bool plan_pending
float64 pending_green_s
float64 pending_red_s
# The light went on from its state file after a restart.
bool resumed
# Orders refused since the node started: `shutdown` (rosnode kill) and
# `~set_plan` connections from hosts that are not operators, and
# parameter changes put back (on a real lot the parameters only show the
# plan); the last reason.
uint32 refused_shutdown
uint32 refused_set_plan
uint32 params_put_back
string last_refusal
