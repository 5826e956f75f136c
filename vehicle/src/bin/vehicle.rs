//! `vehicle`: one car's ROS1 node (see [`vehicle::node::car`]).

use clap::Parser;

fn main() -> std::process::ExitCode {
    let args = vehicle::node::car::Args::parse();
    ros_glue::node::main(|| vehicle::node::car::run(&args))
}
