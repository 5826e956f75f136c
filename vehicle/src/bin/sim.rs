//! `sim`: the simulator's ROS1 node (see [`vehicle::node::sim`]).

use clap::Parser;

fn main() -> std::process::ExitCode {
    let args = vehicle::node::sim::Args::parse();
    ros_glue::node::main(|| vehicle::node::sim::run(&args))
}
