//! `station experiment`'s and the fault sweep's options.

use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct ExperimentArgs {
    /// Course file (default: the built-in campus lot).
    #[arg(long)]
    pub course: Option<PathBuf>,
    /// Seed of every random stream (human drivers, GPS noise).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Light configs, GREEN/RED seconds, comma separated.
    #[arg(long, value_delimiter = ',', default_value = "40/10,25/25,10/40")]
    pub configs: Vec<vehicle::experiment::LightConfig>,
    /// Drivers, comma separated.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "human,non-adaptive,paper,glide"
    )]
    pub drivers: Vec<vehicle::DriverKind>,
    /// Folder for CSV trajectories and PNG/SVG plots.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Write every figure of the tables as JSON (schema in the README).
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Also run N light phases at the start, evenly over the cycle.
    #[arg(long, default_value_t = 0)]
    pub sweep: usize,
    /// Skip the plots (CSV only).
    #[arg(long)]
    pub no_plots: bool,
    /// Simulation step, milliseconds.
    #[arg(long, default_value_t = 50, value_parser = clap::value_parser!(u64).range(1..=1000))]
    pub dt_ms: u64,
    /// Cars per lane, queued at the line as a platoon (with car
    /// following); several, comma separated, run side by side.
    #[arg(long, value_delimiter = ',', default_value = "1", value_parser = clap::value_parser!(u64).range(1..=100))]
    pub cars_per_lane: Vec<u64>,
    /// One speed cap for every driver, m/s (default: the human's fitted
    /// cruise, 2.64).
    #[arg(long, default_value_t = vehicle::experiment::DEFAULT_MAX_SPEED_MPS, value_parser = positive_speed)]
    pub max_speed_mps: f64,
    /// Glide's comfort/speed weight, 0 (fastest speed that makes the
    /// green) to 1 (least change of speed).
    #[arg(long, default_value_t = vehicle::glide::DEFAULT_WEIGHT, value_parser = unit_weight)]
    pub glide_weight: f64,
}
/// What `station faults` sweeps: runs per kind, the seed, the course, the
/// light's mode and cars per lane.
#[derive(Debug, Clone, clap::Args)]
pub struct SweepArgs {
    /// Runs per fault kind.
    #[arg(long, default_value_t = 200)]
    pub runs: u32,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Course file, loops, open lanes or both (default: the built-in
    /// campus lot; `builtin:lot-and-corridor` adds an open lane to it).
    #[arg(long)]
    pub course: Option<PathBuf>,
    /// The light's mode (default: the paper's three crosswalk configs
    /// and the four-way plan, drawn at random).
    #[arg(long, value_enum)]
    pub mode: Option<SweepMode>,
    /// Cars queued on every lane.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=200))]
    pub cars_per_lane: u32,
}
/// The light of `station faults --mode`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SweepMode {
    /// All approaches change together (the paper's 40/10, 25/25, 10/40).
    Crosswalk,
    /// Approaches alternate with an all-red clearance (25 s green, 5 s
    /// all-red).
    FourWay,
}
/// A speed cap: a finite number of m/s above 0 (and within a GEM e2's).
pub fn positive_speed(s: &str) -> Result<f64, String> {
    let v: f64 = s.parse().map_err(|_| format!("{s:?} is not a number"))?;
    let top = vehicle::params::GEM_E2.max_speed_mps;
    if v.is_finite() && v > 0.0 && v <= top {
        Ok(v)
    } else {
        Err(format!("{s} m/s is not a speed in (0, {top}] m/s"))
    }
}
/// A weight in [0, 1].
pub fn unit_weight(s: &str) -> Result<f64, String> {
    let w: f64 = s.parse().map_err(|_| format!("{s:?} is not a number"))?;
    if (0.0..=1.0).contains(&w) {
        Ok(w)
    } else {
        Err(format!("{s} is not a weight in [0, 1]"))
    }
}
