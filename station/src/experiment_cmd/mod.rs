//! `station experiment`: the paper's matrix in the simulator, its two
//! tables with our figures beside the paper's, per-run CSV trajectories,
//! plots, a sweep over the light's phase at the start, and a JSON export.
//!
//! [`run`] runs the matrix (and glide at the Pareto plot's weights);
//! [`report`] writes the tables; [`files`] the JSON, CSV and plots.
//!
//! JSON schema (`--json FILE`): an array with one object per run (one car):
//! `config` ("40/10"), `driver` (human | non-adaptive | paper | glide),
//! `lane`, `light_offset_s` (where the light was in its cycle at t = 0),
//! `abs_accel_window`, `abs_accel_run`, `abs_accel_cruise` (∫|a|dt in m/s:
//! the paper's 35–65 s window after the start, the whole run, and from the
//! first moment at cruise speed), `reduction_vs_human_window_pct`,
//! `reduction_vs_human_run_pct`, `reduction_vs_nonadaptive_cruise_pct`
//! (percent; null when the reference run is missing), `avg_velocity_mps`
//! (distance over time from the start), `stops`, `idle_s`,
//! `red_light_violations`, `min_gap_m` (centre distance to the nearest other
//! car, m), `energy_wh` (EV battery, VT-CPEM form), `fuel_ml` (fuel proxy,
//! Biggs–Akçelik form), `finished` (both laps done), `end_s` (the paper's end
//! of run: back at the stop line after the last lap, before any wait);
//! and the fair end of run (the crossing after the last lap cleared, so a
//! car that arrives on red pays for it), the headline figures:
//! `end_fair_s` (null if not reached), `avg_velocity_fair_mps`,
//! `abs_accel_fair` (∫|a|dt over that span), `abs_accel_window_fair`,
//! `reduction_vs_human_fair_pct`, `reduction_vs_human_window_fair_pct`,
//! `speed_vs_human_fair_pct`; traffic: `cars_per_lane`, `car` (its name),
//! `position` (0: first in its lane's platoon), `collisions`,
//! `lane_max_queue`, `lane_discharge_headway_s`; `max_speed_mps` (the one
//! speed cap of every driver) and `glide_weight`.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Duration;

use anyhow::{Context, Result};
use vehicle::experiment::{self, LightConfig, PAPER_CONFIGS};
use vehicle::DriverKind;
use waypoints::Course;

pub mod files;
pub mod report;
pub mod run;

pub use files::{records, Record};
pub use report::report;
pub use run::{run_all, Results};

/// What to run.
#[derive(Debug, Clone)]
pub struct Options {
    pub course: Course,
    pub seed: u64,
    pub configs: Vec<LightConfig>,
    pub drivers: Vec<DriverKind>,
    /// Where CSV trajectories and plots go (`None`: nowhere).
    pub out: Option<PathBuf>,
    pub json: Option<PathBuf>,
    /// Light phases to sweep over (0: only the run starting at green).
    pub sweep: usize,
    pub plots: bool,
    pub dt: Duration,
    pub progress: bool,
    /// Platoon sizes to run, cars per lane (each a whole matrix).
    pub cars_per_lane: Vec<usize>,
    /// One speed cap for every driver, m/s.
    pub max_speed_mps: f64,
    /// Glide's comfort/speed weight (0: speed first, 1: comfort first).
    pub glide_weight: f64,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            course: waypoints::builtin::campus_lot(),
            seed: 1,
            configs: PAPER_CONFIGS.to_vec(),
            drivers: DriverKind::ALL.to_vec(),
            out: None,
            json: None,
            sweep: 0,
            plots: true,
            dt: Duration::from_millis(50),
            progress: true,
            cars_per_lane: vec![1],
            max_speed_mps: experiment::DEFAULT_MAX_SPEED_MPS,
            glide_weight: vehicle::glide::DEFAULT_WEIGHT,
        }
    }
}

/// Run everything the options ask for; returns the report.
pub fn execute(opts: &Options) -> Result<String> {
    let res = run::run_all(opts)?;
    let runs = &res.runs;
    let mut text = report::report(&res);
    if let Some(dir) = &opts.out {
        files::write_csvs(dir, runs)?;
        let mut written = 0;
        if opts.plots {
            written += files::write_plots(dir, runs)?;
            let points = run::pareto_points(opts, &res)?;
            text.push_str(&report::pareto_table(&points));
            written += files::write_pareto(dir, &points)?;
        }
        let _ = writeln!(
            text,
            "\nwrote {} CSV trajectories and {written} plots to {}",
            run::main_runs(runs).len(),
            dir.display()
        );
    }
    if let Some(path) = &opts.json {
        let json = serde_json::to_string_pretty(&files::records(&res)).context("encoding JSON")?;
        std::fs::write(path, json).with_context(|| format!("writing {}", path.display()))?;
        let _ = writeln!(text, "wrote {} runs to {}", runs.len(), path.display());
    }
    Ok(text)
}

/// `station experiment`: the command line's options run, the tables printed.
///
/// # Errors
/// The course's, or the run's.
pub fn from_cli(a: crate::cli::ExperimentArgs) -> anyhow::Result<bool> {
    let course = match &a.course {
        Some(p) => crate::course_cmd::load(p)?.1,
        None => waypoints::builtin::campus_lot(),
    };
    let opts = Options {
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
    crate::emit(&execute(&opts)?);
    Ok(true)
}
