//! `station experiment`: the paper's matrix in the simulator, its two
//! tables with our figures beside the paper's, per-run CSV trajectories,
//! plots, a sweep over the light's phase at the start, and a JSON export.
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
use std::path::{Path, PathBuf};
use std::time::Duration;

use anyhow::{Context, Result};
use serde::Serialize;
use vehicle::experiment::{
    self, paper, reductions, LaneQueue, LightConfig, Reductions, Run, Traffic, PAPER_CONFIGS,
};
use vehicle::metrics::median;
use vehicle::{DriverKind, SimConfig};
use waypoints::Course;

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

/// Every run of an experiment and each lane's queue.
#[derive(Debug, Clone, Default)]
pub struct Results {
    pub runs: Vec<Run>,
    pub queues: Vec<LaneQueue>,
    /// Glide's weight in these runs.
    pub glide_weight: f64,
}

impl Results {
    fn queue_of(&self, r: &Run) -> Option<&LaneQueue> {
        self.queues.iter().find(|q| {
            q.config == r.config
                && q.driver == r.driver
                && q.lane == r.lane
                && q.cars_per_lane == r.cars_per_lane
                && q.light_offset_s.to_bits() == r.light_offset_s.to_bits()
        })
    }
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

/// The world's settings for one run of the matrix.
fn sim_config(opts: &Options, offset: f64, glide_weight: f64) -> SimConfig {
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
fn main_runs(runs: &[Run]) -> Vec<&Run> {
    runs.iter()
        .filter(|r| r.light_offset_s.abs() < 1e-9)
        .collect()
}

fn fmt_opt(x: Option<f64>) -> String {
    x.map_or_else(|| "-".into(), |v| format!("{v:.1}"))
}

/// What the tables are drawn from: the runs starting at green, their
/// lanes and configs in order.
struct Tables<'a> {
    res: &'a Results,
    all: &'a [Run],
    /// The paper's tables: one car per lane (the smallest platoon run, its
    /// first car), starting at green.
    main: Vec<&'a Run>,
    /// Every car of every platoon size, starting at green.
    start: Vec<&'a Run>,
    lanes: Vec<String>,
    configs: Vec<LightConfig>,
}

const DRIVERS: [DriverKind; 4] = [
    DriverKind::Human,
    DriverKind::NonAdaptive,
    DriverKind::Paper,
    DriverKind::Glide,
];

impl<'a> Tables<'a> {
    fn new(res: &'a Results) -> Self {
        let all = &res.runs;
        let start = main_runs(all);
        let smallest = start.iter().map(|r| r.cars_per_lane).min().unwrap_or(1);
        let main: Vec<&Run> = start
            .iter()
            .filter(|r| r.cars_per_lane == smallest && r.position == 0)
            .copied()
            .collect();
        let mut lanes: Vec<String> = main.iter().map(|r| r.lane.clone()).collect();
        lanes.sort();
        lanes.dedup();
        let mut configs: Vec<LightConfig> = Vec::new();
        for r in &main {
            if !configs.contains(&r.config) {
                configs.push(r.config);
            }
        }
        Self {
            res,
            all,
            main,
            start,
            lanes,
            configs,
        }
    }

    /// The fair end of run: every car of every platoon, its figures to the
    /// crossing after its last lap, against the human in the same place.
    fn fair(&self, s: &mut String) {
        let cap = self.start.first().and_then(|r| r.max_speed_mps);
        let _ = writeln!(
            s,
            "\nTable 3. Fair end of run (after the last lap's crossing), every driver capped at {}",
            cap.map_or_else(|| "its own speed".into(), |c| format!("{c:.2} m/s"))
        );
        let _ = writeln!(
            s,
            "{:<6} {:>3} {:<12} {:<14} {:>7} {:>6} {:>6} {:>7} {:>5} {:>6} {:>5} {:>5} {:>5}",
            "light",
            "n",
            "driver",
            "car",
            "end",
            "window",
            "run",
            "-hum.w",
            "v",
            "v/hum",
            "stops",
            "viol",
            "coll"
        );
        for r in &self.start {
            let red = reductions(r, self.all);
            let f = &r.figures_fair;
            let _ = writeln!(
                s,
                "{:<6} {:>3} {:<12} {:<14} {:>7} {:>6.2} {:>6.2} {:>7} {:>5.2} {:>6} {:>5} {:>5} {:>5}",
                r.config.to_string(),
                r.cars_per_lane,
                r.driver.name(),
                short_name(r),
                r.end_fair_s.map_or_else(|| "-".into(), |e| format!("{e:.1}")),
                f.abs_accel_window,
                f.abs_accel_run,
                fmt_opt(red.and_then(|x| x.vs_human_window_fair_pct)),
                f.avg_velocity_mps,
                fmt_opt(red.and_then(|x| x.speed_vs_human_fair_pct)),
                f.stops,
                r.red_light_violations,
                r.collisions
            );
        }
    }

    /// Each lane's queue per platoon size, config and driver.
    fn queues(&self, s: &mut String) {
        let qs: Vec<&LaneQueue> = self
            .res
            .queues
            .iter()
            .filter(|q| q.cars_per_lane > 1 && q.light_offset_s.abs() < 1e-9)
            .collect();
        if qs.is_empty() {
            return;
        }
        let _ = writeln!(
            s,
            "\nQueues at the light (cars standing before the line; discharge of queued cars, s)"
        );
        let _ = writeln!(
            s,
            "{:<6} {:>3} {:<12} {:<11} {:>9} {:>9} {:>14}",
            "light", "n", "driver", "lane", "max queue", "headway", "first crossing"
        );
        for q in qs {
            let _ = writeln!(
                s,
                "{:<6} {:>3} {:<12} {:<11} {:>9} {:>9} {:>14}",
                q.config.to_string(),
                q.cars_per_lane,
                q.driver.name(),
                q.lane,
                q.max_queue,
                fmt_opt(q.discharge_headway_s),
                fmt_opt(q.first_crossing_s)
            );
        }
    }

    /// The issue's targets for glide against the human over every run
    /// (sweep included), one line per platoon size.
    fn targets(&self, s: &mut String) {
        let mut sizes: Vec<usize> = self.all.iter().map(|r| r.cars_per_lane).collect();
        sizes.sort_unstable();
        sizes.dedup();
        let glide: Vec<&Run> = self
            .all
            .iter()
            .filter(|r| r.driver == DriverKind::Glide)
            .collect();
        if glide.is_empty() {
            return;
        }
        let _ = writeln!(
            s,
            "\nGlide against the human, every run (fair end; window = the paper's 35–65 s)"
        );
        let _ = writeln!(
            s,
            "{:>3} {:>5} {:>13} {:>13} {:>13} {:>13} {:>5} {:>5} {:>5}",
            "n",
            "runs",
            "-hum.w median",
            "-hum.w worst",
            "v/hum median",
            "v/hum worst",
            "stops",
            "viol",
            "coll"
        );
        for n in sizes {
            let these: Vec<&&Run> = glide.iter().filter(|r| r.cars_per_lane == n).collect();
            let red: Vec<Reductions> = these
                .iter()
                .filter_map(|r| reductions(r, self.all))
                .collect();
            let mut win: Vec<f64> = red
                .iter()
                .filter_map(|x| x.vs_human_window_fair_pct)
                .collect();
            let mut speed: Vec<f64> = red
                .iter()
                .filter_map(|x| x.speed_vs_human_fair_pct)
                .collect();
            let worst = |xs: &[f64]| xs.iter().copied().reduce(f64::min);
            let _ = writeln!(
                s,
                "{:>3} {:>5} {:>13} {:>13} {:>13} {:>13} {:>5} {:>5} {:>5}",
                n,
                these.len(),
                fmt_opt(median(&mut win)),
                fmt_opt(worst(&win)),
                fmt_opt(median(&mut speed)),
                fmt_opt(worst(&speed)),
                these.iter().map(|r| r.figures_fair.stops).sum::<u32>(),
                these.iter().map(|r| r.red_light_violations).sum::<u32>(),
                these.iter().map(|r| r.collisions).sum::<u32>()
            );
        }
    }

    fn get(&self, c: &LightConfig, d: DriverKind, lane: &str) -> Option<&'a Run> {
        self.main
            .iter()
            .find(|r| r.config == *c && r.driver == d && r.lane == lane)
            .copied()
    }

    fn table1(&self, s: &mut String) {
        let _ = writeln!(s, "Table 1. Reduction of ∫|a|dt against the human driver, t = 35–65 s after the start (%)");
        let _ = write!(s, "{:<7} {:>7}", "light", "paper");
        for lane in &self.lanes {
            let _ = write!(
                s,
                " {:>18} {:>18}",
                format!("paper-rule {lane}"),
                format!("glide {lane}")
            );
        }
        let _ = writeln!(s);
        for c in &self.configs {
            let pv = paper_index(c).map(|i| paper::REDUCTION_PCT[i]);
            let _ = write!(s, "{:<7} {:>7}", c.to_string(), fmt_opt(pv));
            for lane in &self.lanes {
                for d in [DriverKind::Paper, DriverKind::Glide] {
                    let v = self
                        .get(c, d, lane)
                        .and_then(|r| reductions(r, self.all))
                        .and_then(|x| x.vs_human_window_pct);
                    let _ = write!(s, " {:>18}", fmt_opt(v));
                }
            }
            let _ = writeln!(s);
        }
    }

    fn table2(&self, s: &mut String) {
        let _ = writeln!(
            s,
            "\nTable 2. Average velocity over two laps (m/s), paper / ours per lane ({})",
            self.lanes.join(", ")
        );
        let _ = write!(s, "{:<7}", "light");
        for d in DRIVERS {
            let _ = write!(s, " {:>22}", d.name());
        }
        let _ = writeln!(s);
        for c in &self.configs {
            let _ = write!(s, "{:<7}", c.to_string());
            for (k, d) in DRIVERS.into_iter().enumerate() {
                let pv = paper_index(c).and_then(|i| paper::AVG_VELOCITY_MPS[i].get(k).copied());
                let ours: Vec<String> = self
                    .lanes
                    .iter()
                    .map(|l| {
                        self.get(c, d, l).map_or_else(
                            || "-".into(),
                            |r| format!("{:.2}", r.figures.avg_velocity_mps),
                        )
                    })
                    .collect();
                let paper = pv.map_or_else(|| "-".into(), |v| format!("{v:.2}"));
                let _ = write!(s, " {:>22}", format!("{paper} / {}", ours.join(" ")));
            }
            let _ = writeln!(s);
        }
    }

    fn per_run(&self, s: &mut String) {
        let _ = writeln!(s, "\nOur figures per run (∫|a|dt in m/s; reductions in %)");
        let _ = writeln!(
            s,
            "{:<6} {:<12} {:<11} {:>6} {:>6} {:>6} {:>7} {:>7} {:>7} {:>5} {:>5} {:>5} {:>6} {:>6} {:>6}",
            "light", "driver", "lane", "window", "run", "cruise", "-hum.w", "-hum.r", "-na.cr", "v", "stops", "viol", "idle", "Wh", "gap"
        );
        for r in &self.main {
            let red = reductions(r, self.all);
            let f = &r.figures;
            let _ = writeln!(
                s,
                "{:<6} {:<12} {:<11} {:>6.2} {:>6.2} {:>6.2} {:>7} {:>7} {:>7} {:>5.2} {:>5} {:>5} {:>6.1} {:>6.2} {:>6.1}",
                r.config.to_string(),
                r.driver.name(),
                r.lane,
                f.abs_accel_window,
                f.abs_accel_run,
                f.abs_accel_cruise,
                fmt_opt(red.and_then(|x| x.vs_human_window_pct)),
                fmt_opt(red.and_then(|x| x.vs_human_run_pct)),
                fmt_opt(red.and_then(|x| x.vs_nonadaptive_cruise_pct)),
                f.avg_velocity_mps,
                f.stops,
                r.red_light_violations,
                f.idle_s,
                f.energy_wh,
                r.min_gap_m
            );
        }
    }

    fn sweep(&self, s: &mut String) {
        if self.all.len() <= self.main.len() {
            return;
        }
        let _ = writeln!(s, "\nSweep over the light's phase at the start (all offsets), fair end of run: stops, violations, avg velocity");
        let _ = writeln!(
            s,
            "{:<6} {:>3} {:<12} {:>5} {:>6} {:>6} {:>12} {:>16}",
            "light", "n", "driver", "runs", "stops", "viol", "v min–max", "-hum.w min–max"
        );
        let mut sizes: Vec<usize> = self.all.iter().map(|r| r.cars_per_lane).collect();
        sizes.sort_unstable();
        sizes.dedup();
        for (n, c) in sizes
            .iter()
            .flat_map(|&n| self.configs.iter().map(move |c| (n, c)))
        {
            for d in DriverKind::ALL {
                let these: Vec<&Run> = self
                    .all
                    .iter()
                    .filter(|r| r.config == *c && r.driver == d && r.cars_per_lane == n)
                    .collect();
                if these.is_empty() {
                    continue;
                }
                let stops: u32 = these.iter().map(|r| r.figures_fair.stops).sum();
                let viol: u32 = these.iter().map(|r| r.red_light_violations).sum();
                let (vmin, vmax) = these
                    .iter()
                    .map(|r| r.figures_fair.avg_velocity_mps)
                    .fold((f64::INFINITY, 0.0f64), |(a, b), x| (a.min(x), b.max(x)));
                let red: Vec<f64> = these
                    .iter()
                    .filter_map(|r| reductions(r, self.all))
                    .filter_map(|x| x.vs_human_window_fair_pct)
                    .collect();
                let (rmin, rmax) = red
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                        (a.min(x), b.max(x))
                    });
                let _ = writeln!(
                    s,
                    "{:<6} {:>3} {:<12} {:>5} {:>6} {:>6} {:>12} {:>16}",
                    c.to_string(),
                    n,
                    d.name(),
                    these.len(),
                    stops,
                    viol,
                    format!("{vmin:.2}–{vmax:.2}"),
                    if red.is_empty() {
                        "-".into()
                    } else {
                        format!("{rmin:.1}–{rmax:.1}")
                    }
                );
            }
        }
    }
}

fn paper_index(c: &LightConfig) -> Option<usize> {
    PAPER_CONFIGS.iter().position(|p| p == c)
}

/// The report: the paper's two tables with ours beside (its end of run),
/// our figures per run, the fair end of run, the queues, the sweep if
/// there was one, and glide against the human over every run.
#[must_use]
pub fn report(res: &Results) -> String {
    let t = Tables::new(res);
    let mut s = String::new();
    t.table1(&mut s);
    t.table2(&mut s);
    t.per_run(&mut s);
    t.fair(&mut s);
    t.queues(&mut s);
    t.sweep(&mut s);
    t.targets(&mut s);
    s
}

/// A car's name in the tables: its lane, and its place in a platoon.
fn short_name(r: &Run) -> String {
    if r.cars_per_lane > 1 {
        format!("{}-{}", r.lane, r.position + 1)
    } else {
        r.lane.clone()
    }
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

/// The Pareto plot's points as a table, the frontier marked.
fn pareto_table(points: &[crate::plot::ParetoPoint]) -> String {
    let front = crate::plot::pareto_front(points);
    let mut s = String::from(
        "\nComfort against speed, fair end of run, mean over configs and lanes (* on the Pareto frontier)\n",
    );
    let _ = writeln!(s, "{:<14} {:>10} {:>10}", "driver", "travel s", "∫|a|dt");
    for p in points {
        let star = if front.iter().any(|f| std::ptr::eq(*f, p)) {
            "*"
        } else {
            ""
        };
        let _ = writeln!(
            s,
            "{:<14} {:>10.1} {:>10.2} {star}",
            p.label, p.travel_s, p.abs_accel
        );
    }
    s
}

/// Run everything the options ask for; returns the report.
pub fn execute(opts: &Options) -> Result<String> {
    let res = run_all(opts)?;
    let runs = &res.runs;
    let mut text = report(&res);
    if let Some(dir) = &opts.out {
        write_csvs(dir, runs)?;
        let mut written = 0;
        if opts.plots {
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
        }
        if opts.plots {
            let points = pareto_points(opts, &res)?;
            text.push_str(&pareto_table(&points));
            written += crate::plot::pareto(
                dir,
                "pareto",
                "Comfort against speed (fair end of run, every config and lane)",
                &points,
            )?
            .len();
        }
        let _ = writeln!(
            text,
            "\nwrote {} CSV trajectories and {written} plots to {}",
            main_runs(runs).len(),
            dir.display()
        );
    }
    if let Some(path) = &opts.json {
        let json = serde_json::to_string_pretty(&records(&res)).context("encoding JSON")?;
        std::fs::write(path, json).with_context(|| format!("writing {}", path.display()))?;
        let _ = writeln!(text, "wrote {} runs to {}", runs.len(), path.display());
    }
    Ok(text)
}
