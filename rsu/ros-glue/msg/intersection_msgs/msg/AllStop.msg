# The operator's all-stop (rsu::all_stop), sent by the console five times a
# second straight to every car and the RSU: while `set`, every car brakes to
# rest and holds, and the light shows all-red. A car holds to the last
# order it accepted until a newer one verifies.
Header header
bool set
# Who sent it (for the logs).
string operator
# Authentication, as in Spat: the lot key's id, a number that rises with
# every order, and the ed25519 signature over the order's bytes under the
# all-stop domain tag; empty where the lot signs nothing.
string key_id
uint64 auth_seq
uint8[] signature
