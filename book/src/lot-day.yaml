# The lot day: the RSU on the Pi at the intersection, three cars, each
# started over ssh from the instructor's laptop:
#   ROS_MASTER_URI=http://192.168.1.20:11311/ station console lot-day.yaml
# (the laptop's address: its station hosts the ROS master).
name: lot-day
# The station on the laptop hosts the ROS master (a restarted RSU keeps
# the graph); the RSU is started first.
master: embedded
# The merged lanes of the morning (builtin:campus-lot to record them).
course: lot.yaml
light:
  mode: crosswalk
  green_s: 25
  red_s: 25
  # The lamps, on the Pi's USB port.
  board: { serial: "/dev/ttyUSB0:57600" }
  # Where the rsu runs (over ssh, as the cars do).
  host: pi@rsu.local
vehicles:
  # car1 carries the GPS receiver the lanes are recorded with.
  - { name: car1, lane: northbound, driver: glide, host: student@car1.local, gps: "/dev/ttyACM0" }
  - { name: car2, lane: southbound, driver: glide, host: student@car2.local }
  # Half a lap (38 m) behind car1 on the same loop.
  - { name: car3, lane: northbound, driver: glide, host: student@car3.local }
restart: { on_failure: true, max_restarts: 10 }
ssh_options: ["-i", "/home/instructor/.ssh/lot"]
remote_bin_dir: /opt/intersection-station/bin
# The laptop (its address on the lot's Wi-Fi) may edit the light and
# stop the RSU; nobody else.
operators: ["192.168.1.20"]
# Made on the first start: spat.key (0600) signs SPaT and the all-stop.
security: { keys_dir: lot-day-keys }
