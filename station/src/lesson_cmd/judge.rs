//! The ROS lesson's judge: a node of the station's own, beside the RSU and
//! the student's node, that hears what the student's node publishes.
//!
//! `station node judge` subscribes `/spat` and `/advised_speed` and prints
//! one line per message with its arrival on one clock (`spat 1.234 1 4.5`:
//! seconds since it started, the approach's state code, its time left;
//! `advice 1.250 3.2`). The station reads those lines, never the student's
//! node's, to decide whether the node publishes the right advice:
//! [`advice_follows`] is that rule, pure.

use std::io::Write as _;
use std::sync::{Arc, Mutex};
use std::time::Instant;

use anyhow::{Context, Result};
use ros_glue::msg::intersection_msgs::{SignalGroup, Spat};
use ros_glue::msg::std_msgs::Float64;

/// The approach the lesson's node advises for.
pub const GROUP: &str = "northbound";
/// The topic the lesson's node publishes its advice on.
pub const TOPIC: &str = "/advised_speed";
/// Advice this close (m/s) to the rule's is the rule's.
const TOLERANCE_MPS: f64 = 0.02;
/// Advice may answer a SPaT heard this long (s) before or after it
/// arrived (the judge and the student's node hear each message apart).
const WINDOW_S: f64 = 0.35;
/// Advice messages the judge must hear, and match, to pass.
pub const ADVICE_WANTED: usize = 10;

/// One line the judge printed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JudgeLine {
    /// `/spat` for [`GROUP`]: its state code and time left.
    Spat { at_s: f64, state: u8, left_s: f64 },
    /// `/advised_speed`.
    Advice { at_s: f64, mps: f64 },
}

impl JudgeLine {
    /// A line as [`run`] prints it; `None` for anything else.
    #[must_use]
    pub fn parse(line: &str) -> Option<Self> {
        let mut w = line.split_whitespace();
        let kind = w.next()?;
        let at_s: f64 = w.next()?.parse().ok()?;
        match kind {
            "spat" => Some(Self::Spat {
                at_s,
                state: w.next()?.parse().ok()?,
                left_s: w.next()?.parse().ok()?,
            }),
            "advice" => Some(Self::Advice {
                at_s,
                mps: w.next()?.parse().ok()?,
            }),
            _ => None,
        }
    }
}

/// The lesson's rule: the limit on green; on red the speed that reaches
/// the line as it turns green (`distance / time left`, at most the limit);
/// nothing to plan on (0) on yellow or a dark light.
#[must_use]
pub fn advice(state: u8, left_s: f64, distance_m: f64, limit_mps: f64) -> f64 {
    match state {
        SignalGroup::RED if left_s > 0.0 => (distance_m / left_s).min(limit_mps),
        SignalGroup::GREEN | SignalGroup::RED => limit_mps,
        _ => 0.0,
    }
}

/// Whether the advice heard follows the SPaT heard: every advice message
/// is the rule's for a SPaT heard within [`WINDOW_S`] of it, at least
/// [`ADVICE_WANTED`] of them, on a red (below the limit) and on a green.
/// The count matched, or what was wrong, in the student's terms.
pub fn advice_follows(
    heard: &[JudgeLine],
    distance_m: f64,
    limit_mps: f64,
) -> Result<usize, String> {
    let spats: Vec<(f64, u8, f64)> = heard
        .iter()
        .filter_map(|h| match *h {
            JudgeLine::Spat {
                at_s,
                state,
                left_s,
            } => Some((at_s, state, left_s)),
            JudgeLine::Advice { .. } => None,
        })
        .collect();
    let (mut matched, mut on_red, mut on_green) = (0, false, false);
    for h in heard {
        let JudgeLine::Advice { at_s, mps } = *h else {
            continue;
        };
        let near: Vec<&(f64, u8, f64)> = spats
            .iter()
            .filter(|(t, _, _)| (t - at_s).abs() <= WINDOW_S)
            .collect();
        let Some((_, state, left_s)) = near.iter().copied().find(|(_, state, left_s)| {
            (advice(*state, *left_s, distance_m, limit_mps) - mps).abs() <= TOLERANCE_MPS
        }) else {
            let wanted = near.last().map_or_else(
                || "no SPaT around it".to_owned(),
                |(_, state, left_s)| {
                    format!(
                        "{:.2} m/s for {} with {left_s:.1} s left",
                        advice(*state, *left_s, distance_m, limit_mps),
                        state_name(*state)
                    )
                },
            );
            return Err(format!(
                "advised {mps} m/s at {at_s:.1} s; the rule gives {wanted} ({distance_m} m away, limit {limit_mps} m/s)"
            ));
        };
        matched += 1;
        on_red |= *state == SignalGroup::RED && *left_s > distance_m / limit_mps;
        on_green |= *state == SignalGroup::GREEN;
    }
    if matched < ADVICE_WANTED {
        return Err(format!(
            "{matched} advice message(s) heard on {TOPIC}, expected at least {ADVICE_WANTED}: publish one for each SPaT"
        ));
    }
    if !(on_red && on_green) {
        return Err(format!(
            "advice heard only on {}: publish on every SPaT, green and red",
            if on_green { "green" } else { "red" }
        ));
    }
    Ok(matched)
}

fn state_name(state: u8) -> &'static str {
    match state {
        SignalGroup::GREEN => "green",
        SignalGroup::YELLOW => "yellow",
        SignalGroup::DARK => "dark",
        _ => "red",
    }
}

/// The variable naming the file the judge creates once it is ready: the
/// master answers, and the first SPaT from the RSU has reached it. The
/// student's node starts only then.
pub const READY_FILE: &str = "STATION_JUDGE_READY";

/// The longest the judge waits for the master, and then for the RSU's
/// first SPaT.
const READY_WITHIN: std::time::Duration = std::time::Duration::from_secs(15);

/// `station node judge`: print what `/spat` and [`TOPIC`] carry, a line per
/// message, until ended.
pub fn run() -> Result<()> {
    ros_glue::master::default_to_loopback();
    let uri = ros_glue::master::master_uri();
    let addr = ros_glue::master::socket_addr(&uri)?;
    let waited = Instant::now();
    while !ros_glue::master::answers(&addr) {
        if waited.elapsed() > READY_WITHIN {
            anyhow::bail!("no ROS master answers at {uri}");
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    rosrust::try_init_with_options("lesson_judge", false)
        .map_err(|e| anyhow::anyhow!("joining ROS: {e}"))?;
    let ready = std::env::var_os(READY_FILE).map(std::path::PathBuf::from);
    let start = Instant::now();
    let out = Arc::new(Mutex::new(std::io::stdout()));
    let print = move |out: &Mutex<std::io::Stdout>, line: String| {
        if let Ok(mut o) = out.lock() {
            let _ = writeln!(o, "{line}");
            let _ = o.flush();
        }
    };
    let o = Arc::clone(&out);
    let _spat = rosrust::subscribe("/spat", 100, move |m: Spat| {
        if let Some(file) = &ready {
            if !file.exists() {
                if let Some(dir) = file.parent() {
                    let _ = std::fs::create_dir_all(dir);
                }
                let _ = std::fs::write(file, b"ready\n");
            }
        }
        if let Some(g) = m.groups.iter().find(|g| g.name == GROUP) {
            print(
                &o,
                format!(
                    "spat {:.3} {} {}",
                    start.elapsed().as_secs_f64(),
                    g.state,
                    g.time_left_s
                ),
            );
        }
    })
    .map_err(|e| anyhow::anyhow!("subscribing /spat: {e}"))
    .context("the judge")?;
    let o = Arc::clone(&out);
    let _advice = rosrust::subscribe(TOPIC, 100, move |m: Float64| {
        print(
            &o,
            format!("advice {:.3} {}", start.elapsed().as_secs_f64(), m.data),
        );
    })
    .map_err(|e| anyhow::anyhow!("subscribing {TOPIC}: {e}"))?;
    rosrust::spin();
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A light 5 s green then 7 s red heard at 10 Hz, and a node that
    /// answers each SPaT `lag_s` later with `rule`.
    fn heard(lag_s: f64, rule: impl Fn(u8, f64) -> f64) -> Vec<JudgeLine> {
        let mut out = Vec::new();
        for k in 0..150 {
            let at_s = f64::from(k) / 10.0;
            let t = at_s % 12.0;
            let (state, left_s) = if t < 5.0 {
                (SignalGroup::GREEN, 5.0 - t)
            } else {
                (SignalGroup::RED, 12.0 - t)
            };
            out.push(JudgeLine::Spat {
                at_s,
                state,
                left_s,
            });
            out.push(JudgeLine::Advice {
                at_s: at_s + lag_s,
                mps: rule(state, left_s),
            });
        }
        out
    }

    #[test]
    fn the_rule_on_every_state() {
        assert_eq!(advice(SignalGroup::GREEN, 3.0, 40.0, 5.0), 5.0);
        assert_eq!(advice(SignalGroup::RED, 20.0, 40.0, 5.0), 2.0);
        assert_eq!(advice(SignalGroup::RED, 4.0, 40.0, 5.0), 5.0, "capped");
        assert_eq!(advice(SignalGroup::RED, 0.0, 40.0, 5.0), 5.0);
        assert_eq!(advice(SignalGroup::YELLOW, 2.0, 40.0, 5.0), 0.0);
        assert_eq!(advice(SignalGroup::DARK, 2.0, 40.0, 5.0), 0.0);
    }

    #[test]
    fn advice_that_follows_the_spat_passes_early_or_late() {
        let rule = |s, l| advice(s, l, 20.0, 4.0);
        for lag in [-0.05, 0.0, 0.08, 0.3] {
            assert_eq!(advice_follows(&heard(lag, rule), 20.0, 4.0), Ok(150));
        }
    }

    #[test]
    fn wrong_missing_or_one_sided_advice_fails_saying_why() {
        let d = 20.0;
        // Distance over the whole cycle, not the time left.
        let wrong = advice_follows(&heard(0.0, |s, _| advice(s, 12.0, d, 4.0)), d, 4.0);
        assert!(wrong.unwrap_err().contains("the rule gives"));
        // Not capped at the limit.
        let uncapped = advice_follows(
            &heard(0.0, |s, l| if s == SignalGroup::RED { d / l } else { 4.0 }),
            d,
            4.0,
        );
        assert!(uncapped.is_err());
        // Green only.
        let greens: Vec<JudgeLine> = heard(0.0, |s, l| advice(s, l, d, 4.0))
            .into_iter()
            .filter(|h| match h {
                JudgeLine::Advice { mps, .. } => *mps == 4.0,
                JudgeLine::Spat { .. } => true,
            })
            .collect();
        assert!(advice_follows(&greens, d, 4.0)
            .unwrap_err()
            .contains("only on green"));
        // Nothing published.
        let none: Vec<JudgeLine> = heard(0.0, |_, _| 0.0)
            .into_iter()
            .filter(|h| matches!(h, JudgeLine::Spat { .. }))
            .collect();
        assert!(advice_follows(&none, d, 4.0)
            .unwrap_err()
            .contains("0 advice message(s)"));
        // Advice long after any SPaT.
        assert!(advice_follows(&heard(1.0, |s, l| advice(s, l, d, 4.0)), d, 4.0).is_err());
    }

    #[test]
    fn lines_parse_as_printed_and_nothing_else() {
        assert_eq!(
            JudgeLine::parse("spat 1.250 1 4.5"),
            Some(JudgeLine::Spat {
                at_s: 1.25,
                state: 1,
                left_s: 4.5
            })
        );
        assert_eq!(
            JudgeLine::parse("advice 2 3.5"),
            Some(JudgeLine::Advice {
                at_s: 2.0,
                mps: 3.5
            })
        );
        for bad in [
            "",
            "spat",
            "spat x 1 2",
            "advice 1",
            "northbound green 3.0 s",
        ] {
            assert_eq!(JudgeLine::parse(bad), None, "{bad:?}");
        }
    }
}
