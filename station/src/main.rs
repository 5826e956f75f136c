//! The `station` command.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use station::cli::{
    Cli, Command, CourseCmd, ExperimentArgs, FaultTool, LessonCmd, LightCmd, NodeCmd, RecordCmd,
};
use station::course_cmd;

fn experiment(a: ExperimentArgs) -> anyhow::Result<bool> {
    let course = match &a.course {
        Some(p) => course_cmd::load(p)?.1,
        None => waypoints::builtin::campus_lot(),
    };
    let opts = station::experiment_cmd::Options {
        course,
        seed: a.seed,
        configs: a.configs,
        drivers: a.drivers,
        out: a.out,
        json: a.json,
        sweep: a.sweep,
        plots: !a.no_plots,
        dt: std::time::Duration::from_millis(a.dt_ms),
        progress: true,
        cars_per_lane: a
            .cars_per_lane
            .iter()
            .map(|&n| usize::try_from(n).unwrap_or(1))
            .collect(),
        max_speed_mps: a.max_speed_mps,
        glide_weight: a.glide_weight,
    };
    emit(&station::experiment_cmd::execute(&opts)?);
    Ok(true)
}

fn lesson(dir: Option<PathBuf>, command: LessonCmd) -> anyhow::Result<bool> {
    use station::lesson_cmd as l;
    let dir = dir.unwrap_or_else(l::default_dir);
    let work = || l::Work::open(&dir);
    let (text, ok) = match command {
        LessonCmd::Check { no_mutants, mutate } => {
            l::check(&dir.join("check"), !no_mutants, &mutate)?
        }
        LessonCmd::List => (l::list(&work()?)?, true),
        LessonCmd::Run { n, out } => {
            let o = l::run(&work()?, n, out.as_deref())?;
            (o.report, o.passed)
        }
        LessonCmd::Watch { n } => {
            l::watch(&work()?, n, &mut std::io::stdout())?;
            (String::new(), true)
        }
        LessonCmd::Hint { n } => (l::hint(&work()?, n)?, true),
        LessonCmd::Reset { n } => (l::reset(&work()?, n)?, true),
        LessonCmd::Solution { n } => (l::solution(&work()?, n)?, true),
        LessonCmd::Grade {
            paths,
            json,
            no_sandbox,
            seed,
            scratch,
            target_dir,
            lessons: only,
        } => {
            let scratch =
                scratch.unwrap_or_else(|| lessons::checkout().join("target").join("lessons-grade"));
            let seed = seed.unwrap_or_else(l::grade::fresh_seed);
            eprintln!("hidden scenarios: seed {seed}");
            let opts = l::grade::GradeOptions {
                target: target_dir.unwrap_or_else(|| scratch.join("target")),
                scratch,
                sandbox: !no_sandbox,
                seed,
                only,
            };
            let rows = l::grade::grade(&paths, &opts)?;
            let text = if json {
                serde_json::to_string_pretty(&rows)?
            } else {
                l::grade::csv(&rows)
            };
            (text, rows.iter().all(|r| r.passed))
        }
        LessonCmd::Leaderboard { files } => (l::grade::leaderboard(&files)?, true),
        LessonCmd::Report { json, student } => (
            l::report(&work()?, json, &student.unwrap_or_else(l::default_student))?,
            true,
        ),
    };
    emit(&text);
    Ok(ok)
}

fn light_emulate(
    tcp: Option<std::net::SocketAddr>,
    serial: Option<&str>,
    pty: bool,
    groups: Vec<String>,
    course: &str,
    plain: bool,
    for_s: Option<f64>,
) -> anyhow::Result<bool> {
    use station::light_cmd::{emulate, Emulate, Via};
    let via = match (tcp, serial, pty) {
        (Some(a), _, _) => Via::Tcp(a),
        (None, Some(spec), _) => {
            let (path, baud) =
                rsu::light_link::serial_spec(spec, rsu::rosserial::DEFAULT_BAUD, "--serial")?;
            Via::Serial { path, baud }
        }
        (None, None, true) => Via::Pty,
        (None, None, false) => {
            anyhow::bail!("say how to reach the RSU: --tcp ADDR:PORT, --serial DEV[:BAUD] or --pty")
        }
    };
    let groups = if groups.is_empty() {
        waypoints::load_course_or_builtin(course)?.1.signal_groups()
    } else {
        groups
    };
    emulate(&Emulate {
        via,
        groups,
        plain,
        for_s,
    })?;
    Ok(true)
}

fn record(cmd: RecordCmd) -> anyhow::Result<bool> {
    let print = |s: String| {
        emit(&s);
        true
    };
    match cmd {
        RecordCmd::Replay {
            lane,
            fixes,
            journal,
            out,
            rate_hz,
            begin_at_s,
            end_at_s,
            closed,
            spacing_m,
        } => station::record_cmd::replay(&station::record_cmd::Replay {
            lane: &lane,
            fixes: &fixes,
            journal: &journal,
            out: &out,
            rate_hz,
            begin_at_s,
            end_at_s,
            closed,
            spacing_m,
        })
        .map(print),
        RecordCmd::Serial {
            port,
            baud,
            lane,
            out,
            journal,
            begin_at_s,
            end_at_s,
            closed,
            spacing_m,
            max_hdop,
            for_s,
        } => {
            let journal = journal.unwrap_or_else(|| out.with_extension("journal"));
            station::record_cmd::serial(&station::record_cmd::SerialRecording {
                lane: &lane,
                port: &port,
                baud,
                journal: &journal,
                out: &out,
                begin_at_s,
                end_at_s,
                closed,
                spacing_m,
                gate: waypoints::nmea::GateConfig {
                    max_hdop,
                    ..waypoints::nmea::GateConfig::default()
                },
                for_s,
            })
            .map(print)
        }
        RecordCmd::Resume {
            journal,
            out,
            closed,
        } => station::record_cmd::resume(&journal, &out, closed).map(print),
    }
}

/// Write to stdout; a reader that went away (`| head`) is not an error.
fn emit(text: &str) {
    use std::io::Write as _;
    let mut o = std::io::stdout().lock();
    let _ = o.write_all(text.as_bytes()).and_then(|()| o.flush());
}

/// `station faults`: the sweep's table and the loss target's; false
/// (exit 1) on any red-light crossing or collision.
fn faults(runs: u32, seed: u64) -> anyhow::Result<bool> {
    use vehicle::faults;
    let course = waypoints::builtin::campus_lot();
    let started = std::time::Instant::now();
    let rows = faults::sweep(&course, runs, seed)?;
    emit(&faults::table(&rows));
    let loss = faults::loss_target(&course, 0.3, 10)?;
    emit(&format!(
        "\n{}({} runs and their clean twins in {:.1} s)\n",
        faults::loss_table(0.3, &loss),
        runs as usize * rows.len(),
        started.elapsed().as_secs_f64()
    ));
    let unsafe_runs = faults::unsafe_runs(&rows);
    if unsafe_runs > 0 {
        eprintln!("station faults: {unsafe_runs} red-light crossings or collisions");
    }
    Ok(unsafe_runs == 0)
}

/// `station faults [proxy | restarts]`.
fn faults_command(runs: u32, seed: u64, tool: Option<FaultTool>) -> anyhow::Result<bool> {
    match tool {
        Some(FaultTool::Proxy {
            listen,
            to,
            mirror_pid,
            listen_ip,
            to_ip,
            mode,
        }) => station::proxy::interactive(
            listen.zip(to),
            mirror_pid.zip(listen_ip.zip(to_ip)),
            mode,
            &mut std::io::stdout(),
        )
        .map(|()| true),
        Some(FaultTool::Restarts {
            scenarios,
            restarts,
            cars,
            bin_dir,
            log,
        }) => restart_sweep(&scenarios, restarts, cars, bin_dir, seed, log.as_deref()),
        None => faults(runs, seed),
    }
}

/// `station faults restarts`: one session per scenario, the table; false
/// (exit 1) on any red-light crossing.
fn restart_sweep(
    scenarios: &[String],
    restarts: u32,
    cars: bool,
    bin_dir: Option<PathBuf>,
    seed: u64,
    log: Option<&std::path::Path>,
) -> anyhow::Result<bool> {
    use anyhow::Context as _;
    use station::restart_sweep;
    let programs = station::launch::Programs::new(bin_dir);
    if let Some(path) = log {
        // Each session appends its part.
        std::fs::write(path, "")
            .with_context(|| format!("--log {}: cannot write it", path.display()))?;
    }
    let started = std::time::Instant::now();
    let mut rows = Vec::new();
    for (i, s) in scenarios.iter().enumerate() {
        rows.push(restart_sweep::run(
            s,
            &programs,
            restarts,
            cars,
            seed + i as u64,
            log,
        )?);
    }
    emit(&restart_sweep::table(&rows));
    emit(&format!(
        "({} sessions in {:.0} s)\n",
        rows.len(),
        started.elapsed().as_secs_f64()
    ));
    let crossings = restart_sweep::red_light_crossings(&rows);
    if crossings > 0 {
        eprintln!("station faults restarts: {crossings} red-light crossings");
    }
    Ok(crossings == 0)
}

/// A node runs as its own program would (its own exit codes).
fn node(node: NodeCmd) -> ExitCode {
    match node {
        NodeCmd::Rsu(a) => ros_glue::node::main(|| rsu::node::run(&a)),
        NodeCmd::Sim(a) => ros_glue::node::main(|| vehicle::node::sim::run(&a)),
        NodeCmd::Vehicle(a) => ros_glue::node::main(|| vehicle::node::car::run(&a)),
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
                emit(&s);
                true
            })
        }
        Command::Course(CourseCmd::Merge { name, out, files }) => {
            course_cmd::merge(&name, &files, &out).map(|s| {
                emit(&s);
                true
            })
        }
        Command::Experiment(a) => experiment(a),
        Command::Console { scenario, options } => {
            let bag = options.session.bag();
            let programs = station::launch::Programs::new(options.session.bin_dir);
            station::console_cmd::console(
                &scenario,
                &programs,
                &options.journal_dir,
                options.spacing_m,
                options.gps_serial.as_deref(),
                &bag,
            )
            .map(|()| true)
        }
        Command::Run {
            scenario,
            session,
            duration_s,
        } => {
            let bag = session.bag();
            let programs = station::launch::Programs::new(session.bin_dir);
            station::run_cmd::run(&scenario, &programs, duration_s, true, &bag).map(|s| {
                emit(&s);
                true
            })
        }
        Command::Record(cmd) => record(cmd),
        Command::Lesson { dir, command } => lesson(dir, command),
        Command::Light(LightCmd::Emulate {
            tcp,
            serial,
            pty,
            groups,
            course,
            plain,
            for_s,
        }) => light_emulate(tcp, serial.as_deref(), pty, groups, &course, plain, for_s),
        Command::Faults { runs, seed, tool } => faults_command(runs, seed, tool),
        Command::Analyze { files, plots } => {
            station::analyze_cmd::analyze(&files, plots.as_deref()).map(|s| {
                emit(&s);
                true
            })
        }
        Command::Course(CourseCmd::Builtin) => {
            emit(waypoints::builtin::CAMPUS_LOT_YAML);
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
