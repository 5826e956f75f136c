//! The experiment's files: the JSON export (one record per run), each
//! run's trajectory as CSV, and the plots.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Context, Result};
use serde::Serialize;
use vehicle::experiment::{reductions, Run};
use vehicle::DriverKind;

use super::run::{main_runs, Results};

/// One JSON row.
#[derive(Debug, Clone, Serialize)]
pub struct Record {
    pub config: String,
    pub driver: String,
    pub lane: String,
    pub light_offset_s: f64,
    pub abs_accel_window: f64,
    pub abs_accel_run: f64,
    pub abs_accel_cruise: f64,
    pub reduction_vs_human_window_pct: Option<f64>,
    pub reduction_vs_human_run_pct: Option<f64>,
    pub reduction_vs_nonadaptive_cruise_pct: Option<f64>,
    pub avg_velocity_mps: f64,
    pub stops: u32,
    pub idle_s: f64,
    pub red_light_violations: u32,
    pub min_gap_m: f64,
    pub energy_wh: f64,
    pub fuel_ml: f64,
    pub finished: bool,
    pub end_s: f64,
    pub end_fair_s: Option<f64>,
    pub avg_velocity_fair_mps: f64,
    pub abs_accel_fair: f64,
    pub abs_accel_window_fair: f64,
    pub reduction_vs_human_fair_pct: Option<f64>,
    pub reduction_vs_human_window_fair_pct: Option<f64>,
    pub speed_vs_human_fair_pct: Option<f64>,
    pub cars_per_lane: usize,
    pub car: String,
    pub position: usize,
    pub collisions: u32,
    pub lane_max_queue: Option<usize>,
    pub lane_discharge_headway_s: Option<f64>,
    pub max_speed_mps: Option<f64>,
    pub glide_weight: Option<f64>,
}

/// Records of all runs.
#[must_use]
pub fn records(res: &Results) -> Vec<Record> {
    let runs = &res.runs;
    runs.iter()
        .map(|r| {
            let red = reductions(r, runs);
            let f = &r.figures;
            let fair = &r.figures_fair;
            let q = res.queue_of(r);
            Record {
                config: r.config.to_string(),
                driver: r.driver.name().to_owned(),
                lane: r.lane.clone(),
                light_offset_s: r.light_offset_s,
                abs_accel_window: f.abs_accel_window,
                abs_accel_run: f.abs_accel_run,
                abs_accel_cruise: f.abs_accel_cruise,
                reduction_vs_human_window_pct: red.and_then(|x| x.vs_human_window_pct),
                reduction_vs_human_run_pct: red.and_then(|x| x.vs_human_run_pct),
                reduction_vs_nonadaptive_cruise_pct: red.and_then(|x| x.vs_nonadaptive_cruise_pct),
                avg_velocity_mps: f.avg_velocity_mps,
                stops: f.stops,
                idle_s: f.idle_s,
                red_light_violations: r.red_light_violations,
                min_gap_m: r.min_gap_m,
                energy_wh: f.energy_wh,
                fuel_ml: f.fuel_ml,
                finished: r.finished,
                end_s: f.end_s,
                end_fair_s: r.end_fair_s,
                avg_velocity_fair_mps: fair.avg_velocity_mps,
                abs_accel_fair: fair.abs_accel_run,
                abs_accel_window_fair: fair.abs_accel_window,
                reduction_vs_human_fair_pct: red.and_then(|x| x.vs_human_fair_pct),
                reduction_vs_human_window_fair_pct: red.and_then(|x| x.vs_human_window_fair_pct),
                speed_vs_human_fair_pct: red.and_then(|x| x.speed_vs_human_fair_pct),
                cars_per_lane: r.cars_per_lane,
                car: r.name.clone(),
                position: r.position,
                collisions: r.collisions,
                lane_max_queue: q.map(|q| q.max_queue),
                lane_discharge_headway_s: q.and_then(|q| q.discharge_headway_s),
                max_speed_mps: r.max_speed_mps,
                glide_weight: (r.driver == DriverKind::Glide).then_some(res.glide_weight),
            }
        })
        .collect()
}

fn file_stem(r: &Run) -> String {
    let platoon = if r.cars_per_lane > 1 {
        format!("_x{}_{}", r.cars_per_lane, r.position + 1)
    } else {
        String::new()
    };
    format!(
        "{}g{}r_{}_{}{platoon}",
        r.config.green_s,
        r.config.red_s,
        r.driver.name(),
        r.lane
    )
}

/// Per-run trajectories as CSV.
pub fn write_csvs(dir: &Path, runs: &[Run]) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    for r in main_runs(runs) {
        let path = dir.join(format!("{}.csv", file_stem(r)));
        let mut text =
            String::from("t_s,distance_m,v_mps,a_mps2,x_m,y_m,to_stop_m,lamp,target_mps\n");
        for p in &r.trajectory {
            let _ = writeln!(
                text,
                "{:.2},{:.3},{:.4},{:.4},{:.3},{:.3},{:.3},{:?},{:.3}",
                p.t_s,
                p.distance_m,
                p.v_mps,
                p.a_mps2,
                p.x_m,
                p.y_m,
                p.to_stop_m,
                p.lamp,
                p.target_mps
            );
        }
        std::fs::write(&path, text).with_context(|| format!("writing {}", path.display()))?;
    }
    Ok(())
}

/// Velocity and acceleration plots per config and lane (each platoon's
/// first car) in `dir`; how many files were written.
pub fn write_plots(dir: &Path, runs: &[Run]) -> Result<usize> {
    let mut written = 0;
    let main: Vec<&Run> = main_runs(runs)
        .into_iter()
        .filter(|r| r.position == 0)
        .collect();
    let mut keys: Vec<(String, String)> = Vec::new();
    for r in &main {
        let key = (r.config.to_string(), r.lane.clone());
        if !keys.contains(&key) {
            keys.push(key);
        }
    }
    for (config, lane) in keys {
        let these: Vec<&Run> = main
            .iter()
            .filter(|r| r.config.to_string() == config && r.lane == lane)
            .copied()
            .collect();
        let stem = format!("{}_{lane}", config.replace('/', "g") + "r");
        written += crate::plot::velocity_and_acceleration(
            dir,
            &stem,
            &format!("light {config} s, lane {lane}"),
            &these,
        )?
        .len();
    }
    Ok(written)
}

/// The Pareto plot of `points` in `dir`; how many files were written.
pub fn write_pareto(dir: &Path, points: &[crate::plot::ParetoPoint]) -> Result<usize> {
    Ok(crate::plot::pareto(
        dir,
        "pareto",
        "Comfort against speed (fair end of run, every config and lane)",
        points,
    )?
    .len())
}
