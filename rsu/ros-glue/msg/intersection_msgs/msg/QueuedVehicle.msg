# A car in an approach's queue, as the RSU sees it from the car's
# odometry (rsu::watch), with the slot it gives the car (rsu::queue).
string vehicle
string lane
# Along its lane to the stop line, m, and its speed, m/s, at the SPaT's stamp.
float64 distance_m
float64 speed_mps
# When the RSU expects it at the line: it can reach the line at speed then,
# a headway behind the car ahead, inside a green it clears. Zero if no
# green in the horizon takes it.
time at
# Cross no slower than this, m/s: the car behind makes the same green only
# packed that tight (0: no such need).
float64 min_speed_mps
