//! What every node binary does the same way: logging, exit status, and
//! loading its course.

use std::process::ExitCode;

use anyhow::{anyhow, Result};

/// Run a node's body with tracing to stderr (`RUST_LOG`, default `info`;
/// colour only on a terminal); an error is logged and exits 1.
pub fn main(run: impl FnOnce() -> Result<()>) -> ExitCode {
    tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env().unwrap_or_else(|_| "info".into()),
        )
        .with_writer(std::io::stderr)
        .with_ansi(std::io::IsTerminal::is_terminal(&std::io::stderr()))
        .init();
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            tracing::error!("{e:#}");
            ExitCode::FAILURE
        }
    }
}

/// The course a `--course` argument names (a file, or `builtin:campus-lot`)
/// and its routes.
pub fn course(arg: &str) -> Result<(waypoints::Course, waypoints::Route)> {
    let (_, course) = waypoints::yaml::load_course_or_builtin(arg)?;
    let route = waypoints::Route::new(&course)
        .map_err(|p| anyhow!("{arg}: {}", waypoints::validate::describe(&p)))?;
    Ok((course, route))
}

/// Join ROS as node `name`. With `sim_time`, first set `/use_sim_time` at
/// the master, so the node follows `/clock` whichever node starts first
/// (rosrust reads the parameter once, when the node starts).
pub fn init(name: &str, sim_time: bool) -> Result<()> {
    if sim_time {
        let uri = crate::master::master_uri();
        rosrust::api::Master::new(&uri, &format!("/{name}"), "http://127.0.0.1:0/")
            .map_err(|e| anyhow!("reaching the ROS master at {uri}: {e}"))?
            .set_param("/use_sim_time", &true)
            .map_err(|e| anyhow!("setting /use_sim_time at {uri}: {e}"))?;
    }
    rosrust::try_init_with_options(name, false)
        .map_err(|e| anyhow!("starting the ROS node {name:?}: {e}"))
}

/// Advertise `topic`; an error names it.
pub fn publish<T: rosrust::Message>(topic: &str, queue: usize) -> Result<rosrust::Publisher<T>> {
    rosrust::publish(topic, queue).map_err(|e| anyhow!("advertising {topic}: {e}"))
}

/// Advertise `topic`, latched: a subscriber that connects later gets the
/// last message at once, so no node waits on a message sent before it
/// connected.
pub fn publish_latched<T: rosrust::Message>(
    topic: &str,
    queue: usize,
) -> Result<rosrust::Publisher<T>> {
    let mut p = publish(topic, queue)?;
    p.set_latching(true);
    Ok(p)
}

/// Subscribe `topic`; an error names it.
pub fn subscribe<T: rosrust::Message>(
    topic: &str,
    queue: usize,
    callback: impl Fn(T) + Send + 'static,
) -> Result<rosrust::Subscriber> {
    rosrust::subscribe(topic, queue, callback).map_err(|e| anyhow!("subscribing {topic}: {e}"))
}

/// A parameter's handle; an error names it.
pub fn param(name: &str) -> Result<rosrust::Parameter> {
    rosrust::param(name).ok_or_else(|| anyhow!("parameter {name}: not a valid name"))
}

/// Set a parameter; an error names it.
pub fn set_param<T: serde::Serialize>(name: &str, value: &T) -> Result<()> {
    param(name)?
        .set(value)
        .map_err(|e| anyhow!("setting parameter {name}: {e}"))
}

/// Advertise service `name`; an error names it.
pub fn service<T, F>(name: &str, handler: F) -> Result<rosrust::Service>
where
    T: rosrust::ServicePair,
    F: Fn(T::Request) -> Result<T::Response, String> + Send + Sync + 'static,
{
    rosrust::service::<T, F>(name, handler).map_err(|e| anyhow!("advertising service {name}: {e}"))
}
