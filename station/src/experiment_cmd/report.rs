//! The experiment's report: the paper's two tables with ours beside, our
//! figures per run, the fair end of run, the queues, the sweep, glide
//! against the human, and the Pareto plot's table.

use std::fmt::Write as _;

use vehicle::experiment::{
    paper, reductions, LaneQueue, LightConfig, Reductions, Run, PAPER_CONFIGS,
};
use vehicle::metrics::median;
use vehicle::DriverKind;

use super::run::{main_runs, Results};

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

/// The Pareto plot's points as a table, the frontier marked.
pub(super) fn pareto_table(points: &[crate::plot::ParetoPoint]) -> String {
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
