//! Running the experiment: the matrix of light configs, drivers, platoon
//! sizes and light phases, and glide again at each of the Pareto plot's
//! weights.

use anyhow::Result;
use vehicle::experiment::{self, LaneQueue, Run, Traffic};
use vehicle::{DriverKind, SimConfig};

use super::Options;

/// Every run of an experiment and each lane's queue.
#[derive(Debug, Clone, Default)]
pub struct Results {
    pub runs: Vec<Run>,
    pub queues: Vec<LaneQueue>,
    /// Glide's weight in these runs.
    pub glide_weight: f64,
}

impl Results {
    pub(super) fn queue_of(&self, r: &Run) -> Option<&LaneQueue> {
        self.queues.iter().find(|q| {
            q.config == r.config
                && q.driver == r.driver
                && q.lane == r.lane
                && q.cars_per_lane == r.cars_per_lane
                && q.light_offset_s.to_bits() == r.light_offset_s.to_bits()
        })
    }
}

/// The world's settings for one run of the matrix.
pub(super) fn sim_config(opts: &Options, offset: f64, glide_weight: f64) -> SimConfig {
    SimConfig {
        dt: opts.dt,
        seed: opts.seed,
        light_offset_s: offset,
        max_speed_mps: Some(opts.max_speed_mps),
        glide_weight: Some(glide_weight),
        ..SimConfig::default()
    }
}

/// Run the matrix (and the sweep) for every platoon size; returns every
/// run and every lane's queue.
pub fn run_all(opts: &Options) -> Result<Results> {
    let offsets_per_config = opts.sweep.max(1);
    let sizes = if opts.cars_per_lane.is_empty() {
        vec![1]
    } else {
        opts.cars_per_lane.clone()
    };
    let total = opts.configs.len() * opts.drivers.len() * offsets_per_config * sizes.len();
    let bar = if opts.progress {
        indicatif::ProgressBar::new(total as u64)
    } else {
        indicatif::ProgressBar::hidden()
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} runs {msg}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let mut res = Results {
        glide_weight: opts.glide_weight,
        ..Results::default()
    };
    for &n in &sizes {
        for &config in &opts.configs {
            let cycle = config.green_s + config.red_s;
            for k in 0..offsets_per_config {
                let offset = cycle * k as f64 / offsets_per_config as f64;
                for &driver in &opts.drivers {
                    bar.set_message(format!("{config} {driver} ×{n} offset {offset:.1} s"));
                    let cfg = sim_config(opts, offset, opts.glide_weight);
                    let (runs, queues) = experiment::run_traffic(
                        &opts.course,
                        config,
                        driver,
                        &cfg,
                        Traffic { cars_per_lane: n },
                    )?;
                    res.runs.extend(runs);
                    res.queues.extend(queues);
                    bar.inc(1);
                }
            }
        }
    }
    bar.finish_and_clear();
    Ok(res)
}

/// The runs that start as the light turns green (offset 0), as in the paper.
#[must_use]
pub fn main_runs(runs: &[Run]) -> Vec<&Run> {
    runs.iter()
        .filter(|r| r.light_offset_s.abs() < 1e-9)
        .collect()
}

/// Glide's weights on the Pareto plot.
pub const PARETO_WEIGHTS: [f64; 5] = [0.0, 0.25, 0.5, 0.75, 1.0];

/// Mean travel time and ∫|a|dt (fair end of run) of `runs`.
fn point(label: String, driver: DriverKind, runs: &[&Run]) -> Option<crate::plot::ParetoPoint> {
    let done: Vec<(f64, f64)> = runs
        .iter()
        .filter_map(|r| {
            r.end_fair_s
                .map(|end| (end - r.figures_fair.start_s, r.figures_fair.abs_accel_run))
        })
        .collect();
    if done.is_empty() {
        return None;
    }
    let n = done.len() as f64;
    Some(crate::plot::ParetoPoint {
        label,
        driver,
        travel_s: done.iter().map(|d| d.0).sum::<f64>() / n,
        abs_accel: done.iter().map(|d| d.1).sum::<f64>() / n,
    })
}

/// Every driver of the runs starting at green (the smallest platoon), and
/// glide again at each of [`PARETO_WEIGHTS`].
pub fn pareto_points(opts: &Options, res: &Results) -> Result<Vec<crate::plot::ParetoPoint>> {
    let start = main_runs(&res.runs);
    let n = start.iter().map(|r| r.cars_per_lane).min().unwrap_or(1);
    let mut points = Vec::new();
    for d in [
        DriverKind::Human,
        DriverKind::NonAdaptive,
        DriverKind::Paper,
    ] {
        let these: Vec<&Run> = start
            .iter()
            .filter(|r| r.driver == d && r.cars_per_lane == n)
            .copied()
            .collect();
        points.extend(point(d.name().to_owned(), d, &these));
    }
    for w in PARETO_WEIGHTS {
        let mut runs = Vec::new();
        for &config in &opts.configs {
            let cfg = sim_config(opts, 0.0, w);
            let traffic = Traffic { cars_per_lane: n };
            runs.extend(
                experiment::run_traffic(&opts.course, config, DriverKind::Glide, &cfg, traffic)?.0,
            );
        }
        let these: Vec<&Run> = runs.iter().collect();
        points.extend(point(format!("glide w={w}"), DriverKind::Glide, &these));
    }
    Ok(points)
}
