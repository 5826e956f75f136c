# The RSU's link to a physical light board (rosserial), once a second and
# at every change of state.
Header header
# How the board is reached: "tcp 0.0.0.0:11411" or "serial /dev/ttyUSB0:57600".
string transport
# waiting (no board or port), negotiating (topics asked), connected.
string state
# Seconds since the last valid frame from the board; -1 if none on this link.
float64 last_frame_age_s
# The signal groups whose /light/<group>/state the board is served,
# comma separated.
string serving
# Frames rejected since the node started (bad checksum, oversized, malformed).
uint32 rejected
# The board's last log line ("" if none).
string last_log
# True while the board has no live link: by its fail-safe its heads flash yellow.
bool fallback
