# The real lot: no simulator. The laptop runs the RSU and hosts the master;
# each car runs its own `vehicle` node on its computer, pointed at this
# laptop (ROS_MASTER_URI=http://<laptop>:11311/, ROS_IP=<car>).
name: real-lot
master: embedded
course: builtin:campus-lot
# The paper's light board connects to this laptop's rosserial port: add
#   board: { tcp: "0.0.0.0:11411" }      (or { serial: "/dev/ttyUSB0:57600" })
# to the light below (the book's "Running in the lot" tells how).
light: { mode: crosswalk, green_s: 25, red_s: 25 }
vehicles: []
restart: { on_failure: true, max_restarts: 10 }
# Its SPaT is signed: on the first start the station makes a key pair in
# real-lot-keys/ of the folder it runs in (the secret 0600); each car's node
# takes the public key: --spat-pubkey real-lot-keys/spat.pub (copy the file
# to the car). `security: { keys_dir: DIR }` keeps it elsewhere;
# `security: { allow_unsigned: true }` runs the lot unsigned.
