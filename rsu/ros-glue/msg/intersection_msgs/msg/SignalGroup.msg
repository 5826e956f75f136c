# One signal group (approach) of a SPaT.
uint8 RED=0
uint8 GREEN=1
uint8 YELLOW=2
uint8 DARK=3
string name
uint8 state
# Seconds until the state changes; -1 when it holds (manual mode).
float64 time_left_s
uint8 next_state
# Seconds the next state lasts; -1 when unknown.
float64 next_duration_s
# Earliest and latest end of the state (equal for fixed time); zero if none.
time min_end
time max_end
# The cars heading for this group's stop lines, lane by lane, each lane
# nearest the line first (empty when the RSU sees none).
QueuedVehicle[] queue
