//! `rsu`: the roadside unit's ROS1 node (see [`rsu::node`]).

use clap::Parser;

fn main() -> std::process::ExitCode {
    let args = rsu::node::Args::parse();
    ros_glue::node::main(|| rsu::node::run(&args))
}
