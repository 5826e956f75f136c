# Signal phase and timing of one intersection, broadcast at 10 Hz.
Header header
string intersection
# Phases begun since the controller started: changes exactly when the lights do.
uint64 phase_count
# crosswalk, four-way or manual.
string mode
# Cycle length in seconds; -1 in manual mode.
float64 cycle_s
SignalGroup[] groups
# True while an accepted edit waits for the next phase boundary: the
# timing after that boundary is the new plan's.
bool plan_pending
# Authentication, empty when the RSU signs nothing (rsu::auth): the
# signer's key id (the first 8 bytes of its public key, hex), a number that
# rises with every message, and the ed25519 signature over this message as
# serialized with `signature` empty.
string key_id
uint64 auth_seq
uint8[] signature
