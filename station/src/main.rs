//! The `station` command.

use std::process::ExitCode;

use clap::Parser;
use station::cli::{Cli, Command, CourseCmd, LightCmd, NodeCmd};
use station::course_cmd;

/// A node runs as its own program would (its own exit codes).
fn node(node: NodeCmd) -> ExitCode {
    match node {
        NodeCmd::Rsu(a) => ros_glue::node::main(|| rsu::node::run(&a)),
        NodeCmd::Sim(a) => ros_glue::node::main(|| vehicle::node::sim::run(&a)),
        NodeCmd::Vehicle { car, lesson } => {
            ros_glue::node::main(|| station::lesson_cmd::car::run(&car, &lesson))
        }
        NodeCmd::Judge => ros_glue::node::main(station::lesson_cmd::judge::run),
    }
}

/// Every other command: true when it passed (exit 0), false when it ran
/// and failed (exit 1).
fn dispatch(command: Command) -> anyhow::Result<bool> {
    match command {
        Command::Node(n) => Ok(node(n) == ExitCode::SUCCESS),
        Command::Course(CourseCmd::Check { files }) => course_cmd::check(&files),
        Command::Course(CourseCmd::Import { name, out, files }) => {
            course_cmd::import(&name, &files, &out).map(|s| {
                station::emit(&s);
                true
            })
        }
        Command::Course(CourseCmd::Merge { name, out, files }) => {
            course_cmd::merge(&name, &files, &out).map(|s| {
                station::emit(&s);
                true
            })
        }
        Command::Experiment(a) => station::experiment_cmd::from_cli(a),
        Command::Console { scenario, options } => {
            station::console_cmd::from_cli(&scenario, options).map(|()| true)
        }
        Command::Run {
            scenario,
            session,
            duration_s,
        } => station::run_cmd::from_cli(&scenario, session, duration_s).map(|s| {
            station::emit(&s);
            true
        }),
        Command::Record(cmd) => station::record_cmd::from_cli(cmd),
        Command::Lesson { dir, command } => station::lesson_cmd::from_cli(dir, command),
        Command::Light(LightCmd::Emulate {
            tcp,
            serial,
            pty,
            groups,
            course,
            plain,
            for_s,
        }) => station::light_cmd::emulate_from_cli(
            tcp,
            serial.as_deref(),
            pty,
            groups,
            &course,
            plain,
            for_s,
        ),
        Command::V2x(cmd) => station::v2x_cmd::from_cli(cmd),
        Command::Keys(cmd) => station::keys_cmd::from_cli(cmd),
        Command::AllStop {
            order,
            key,
            for_s,
            cars,
        } => station::all_stop_cmd::run(order == "set", key.as_deref(), for_s, &cars),
        Command::Rehearse(a) => station::rehearse::run(&a).map(|(report, ok)| {
            station::emit(&report);
            ok
        }),
        Command::Faults { sweep, tool } => station::faults_cmd::from_cli(&sweep, tool),
        Command::Analyze { files, plots } => {
            station::analyze_cmd::analyze(&files, plots.as_deref()).map(|s| {
                station::emit(&s);
                true
            })
        }
        Command::Course(CourseCmd::Builtin) => {
            station::emit(waypoints::builtin::CAMPUS_LOT_YAML);
            Ok(true)
        }
    }
}

fn main() -> ExitCode {
    let command = Cli::parse().into_command();
    if let Command::Node(n) = command {
        return node(n);
    }
    let result = dispatch(command);
    match result {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
