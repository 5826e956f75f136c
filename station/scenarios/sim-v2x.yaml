# The simulated lot with the standard's broadcast: the RSU sends SPATEM
# and MAPEM on a multicast group beside /spat, secured as IEEE 1609.2
# with a ticket from the sim's own root (made once in the temporary
# folder), and both glide cars take their light from it alone, checked
# against that root (`v` in the console shows the last of each, judged).
name: sim-v2x
master: embedded
course: builtin:campus-lot
light: { mode: four-way, green_s: 25, red_s: 5, v2x: "239.20.20.20:5004" }
sim: { speed_factor: 10, laps: 2 }
vehicles:
  - { name: car1, lane: northbound, driver: glide, spat_source: v2x }
  - { name: car2, lane: southbound, driver: glide, spat_source: v2x }
restart: { on_failure: true, max_restarts: 3 }
