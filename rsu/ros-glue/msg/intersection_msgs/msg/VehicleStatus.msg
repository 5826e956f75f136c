# What a vehicle node reports about itself, at 10 Hz.
Header header
string vehicle
string lane
string driver
# Measured (the odometry), m/s; target_mps is what it aims for.
float64 speed_mps
float64 target_mps
# Along the lane to the next stop point; -1 if none ahead.
float64 distance_to_stop_m
# cruise, glide, stop or lost.
string advisory
# Age of the last SPaT, seconds; -1 if none yet.
float64 spat_age_s
# How the car reads the light: fresh, predicted (the last SPaT aged, with a
# margin), fallback (stopping at the line) or none (never heard).
string light_mode
# "unauthenticated" without a public key; else the verified and refused
# counts, e.g. "verified 120, refused 5 (forged 2, replayed 3)".
string spat_auth
uint64 spat_refused
# The operator's all-stop as the car takes it: whether it holds, and the
# sequence number of the last order it accepted (0: none yet).
bool all_stop
uint64 all_stop_seq
# The car's GPS fix, when it has a receiver: horizontal dilution of
# precision (-1 without a fix or a receiver) and satellites in use.
float64 gps_hdop
int32 gps_satellites
