//! Typical mistakes, each made in a lesson's solution: `station lesson
//! check` proves the station's verdict fails every one of them (and so
//! that its cases reach what students get wrong: NaN and infinite inputs,
//! a value exactly at a floor, two bad fields at once, the first message a
//! fresh trust sees, `%` where a negative time needs `rem_euclid`, a
//! message a hair in the future, a missing `timeStamp`, movement states
//! the capture does not hold, following without its clamp).

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use lessons::catalogue::lesson_by_number;

/// One mistake: in lesson `lesson`'s solution, `find` made `replace`.
#[derive(Debug, Clone, Copy)]
pub struct Mistake {
    pub lesson: u8,
    pub what: &'static str,
    pub find: &'static str,
    pub replace: &'static str,
}

const fn m(lesson: u8, what: &'static str, find: &'static str, replace: &'static str) -> Mistake {
    Mistake {
        lesson,
        what,
        find,
        replace,
    }
}

/// The mistakes, lesson by lesson.
pub const MISTAKES: &[Mistake] = &[
    m(1, "degrees into sin and cos", "let (phi1, phi2) = (a.lat_deg.to_radians(), b.lat_deg.to_radians());\n    let d_phi", "let (phi1, phi2) = (a.lat_deg, b.lat_deg);\n    let d_phi"),
    m(1, "no clamp under the root (NaN at the antipode)", "h.sqrt().min(1.0).asin()", "h.sqrt().asin()"),
    m(1, "`%` for the bearing's range", "y.atan2(x).to_degrees().rem_euclid(360.0)", "y.atan2(x).to_degrees() % 360.0"),
    m(1, "the equatorial radius", "pub const EARTH_RADIUS_M: f64 = 6_371_008.8;", "pub const EARTH_RADIUS_M: f64 = 6_378_137.0;"),
    m(2, "east not scaled by the latitude", "EARTH_RADIUS_M * d_lambda * origin.lat_deg.to_radians().cos()", "EARTH_RADIUS_M * d_lambda"),
    m(2, "the point's latitude for the scale", "origin.lat_deg.to_radians().cos()", "p.lat_deg.to_radians().cos()"),
    m(2, "east and north swapped", "        EARTH_RADIUS_M * d_lambda * origin.lat_deg.to_radians().cos(),\n        EARTH_RADIUS_M * d_phi,", "        EARTH_RADIUS_M * d_phi,\n        EARTH_RADIUS_M * d_lambda * origin.lat_deg.to_radians().cos(),"),
    m(3, "no clamp to the segment", ".clamp(0.0, 1.0)", ""),
    m(3, "a segment of no length divides by zero", "let s = if len2 > 0.0 {", "let s = if len2 >= 0.0 {"),
    m(3, "the stop's own segment counted as past it", "if seg >= stop {", "if seg > stop {"),
    m(4, "the standing floor itself kept", "if speed < STANDING_MPS {", "if speed <= STANDING_MPS {"),
    m(4, "the spacing itself too close", "Some(k) if k.distance_m(fix.at) < spacing_m", "Some(k) if k.distance_m(fix.at) <= spacing_m"),
    m(4, "time going back read as a speed", "if dt > 0.0 {", "if dt != 0.0 {"),
    m(5, "`%` where a negative time needs rem_euclid", "t_s.rem_euclid(cycle)", "t_s % cycle"),
    m(5, "green's end counted as green", "if in_cycle < green_s {", "if in_cycle <= green_s {"),
    m(5, "red's time left from the cycle's start", "(LightState::Red, cycle - in_cycle)", "(LightState::Red, red_s - in_cycle)"),
    m(6, "`%` where a negative time needs rem_euclid", "t_s.rem_euclid(turn * groups as f64)", "t_s % (turn * groups as f64)"),
    m(6, "the clearance counted as green", "in_cycle - who as f64 * turn < green_s", "in_cycle - who as f64 * turn <= green_s + clearance_s"),
    m(6, "green's end counted as green", "in_cycle - who as f64 * turn < green_s", "in_cycle - who as f64 * turn <= green_s"),
    m(7, "`%` where a negative time needs rem_euclid", "let mut at = t_s.rem_euclid(cycle);", "let mut at = t_s % cycle;"),
    m(7, "a phase's end counted in it", "while i + 1 < n && at >= secs[i] {", "while i + 1 < n && at > secs[i] {"),
    m(7, "the time left of this phase only", "while state_in(j) == state && j < i + n {", "while state_in(j) == state && j < i + 1 {"),
    m(8, "the red's time left not used", "SignalGroup::RED if g.time_left_s > 0.0 => (distance_m / g.time_left_s).min(limit_mps),", "SignalGroup::RED if g.time_left_s > 0.0 => limit_mps,"),
    m(8, "another approach's light", "countdown(&msg, \"northbound\")", "countdown(&msg, \"eastbound\")"),
    m(8, "no advice sent", "let _ = advice.send(Float64 { data: v });", "let _ = (&advice, v);"),
    m(9, "a spike of two samples kept", "for len in 1..=2 {", "for len in 1..=1 {"),
    m(9, "the standing threshold itself a stop", "} else if x < STAND_MPS && moving {", "} else if x <= STAND_MPS && moving {"),
    m(9, "the average from the first sample", "let Some(start) = (0..n).find(|&i| v[i] > MOVING_MPS) else {", "let Some(start) = (0..n).find(|_| true) else {"),
    m(10, "the zone left out of a green", "if (dx_m + ZONE_M) / v_mps <= left {", "if dx_m / v_mps <= left {"),
    m(10, "no tolerance added to Δt", "(dx_m / (dt + TOLERANCE_S)).min(target_mps)", "(dx_m / dt).min(target_mps)"),
    m(10, "the target not a ceiling", "let average = |dt: f64| (dx_m / (dt + TOLERANCE_S)).min(target_mps);", "let average = |dt: f64| dx_m / (dt + TOLERANCE_S);"),
    m(11, "a red met at the limit", "            _ => left,\n        };\n        (dx / (opens_in + self.after_open_s)).min(limit)", "            _ => return limit,\n        };\n        (dx / (opens_in + self.after_open_s)).min(limit)"),
    m(11, "the current speed where the target is meant", "        let limit = p.speed_limit_mps;\n        let (Some(stop), Some(sig)) = (p.stop, p.signal.or(p.predicted)) else {", "        let limit = p.v_mps.max(0.1);\n        let (Some(stop), Some(sig)) = (p.stop, p.signal.or(p.predicted)) else {"),
    m(11, "arriving as the green opens, no margin, at a red", "(dx / (opens_in + self.after_open_s)).min(limit)", "(dx / (opens_in - 3.0).max(0.1)).min(limit)"),
    m(12, "an age of NaN trusted", "(Some(light), Some(age)) if (0.0..=timeout_s).contains(&age) => Some(light),", "(Some(light), Some(age)) if !(age > timeout_s) => Some(light),"),
    m(12, "the timeout itself lost", "(0.0..=timeout_s).contains(&age)", "(0.0..timeout_s).contains(&age)"),
    m(12, "a negative age trusted", "(0.0..=timeout_s).contains(&age)", "age <= timeout_s"),
    m(13, "NaN let through", ".filter(|(_, v)| !v.is_finite() || *v < 0.0)", ".filter(|(_, v)| *v < 0.0)"),
    m(13, "a green exactly at the floor refused", "if green_s < MIN_GREEN_S {", "if green_s <= MIN_GREEN_S {"),
    m(13, "only the first bad field", "    if !problems.is_empty() {\n        return problems;\n    }", "    if !problems.is_empty() {\n        problems.truncate(1);\n        return problems;\n    }"),
    m(13, "the four-way clearance ignored", "Mode::FourWay => clearance_needed_s.max(MIN_CLEARANCE_S),", "Mode::FourWay => MIN_CLEARANCE_S,"),
    m(14, "a message a hair in the future", "if age.is_nan() || -age > MAX_AHEAD_S {", "if age.is_nan() || -age > MAX_AHEAD_S + 0.01 {"),
    m(14, "the first message of a fresh trust refused at seq 0", "if self.last_seq.is_some_and(|last| m.seq <= last) {", "if m.seq <= self.last_seq.unwrap_or(0) {"),
    m(14, "a stamp of NaN believed", "if age.is_nan() || -age > MAX_AHEAD_S {", "if -age > MAX_AHEAD_S {"),
    m(14, "the seq moved on before the signature", "        if !verifies(key, &m.signed_bytes(), &m.signature) {\n            return Err(Refused::Forged);\n        }\n        if self.last_seq.is_some_and(|last| m.seq <= last) {\n            return Err(Refused::Replayed);\n        }\n        self.last_seq = Some(m.seq);", "        if self.last_seq.is_some_and(|last| m.seq <= last) {\n            return Err(Refused::Replayed);\n        }\n        self.last_seq = Some(m.seq);\n        if !verifies(key, &m.signed_bytes(), &m.signature) {\n            return Err(Refused::Forged);\n        }"),
    m(15, "following without its clamp", "self.s0_m + (v * self.time_gap_s + braking).max(0.0)", "self.s0_m + v * self.time_gap_s + braking"),
    m(15, "the closing speed's sign", "self.desired_gap_m(v, v - l.v_mps)", "self.desired_gap_m(v, l.v_mps - v)"),
    m(15, "the free term squared, not to the fourth", "(v / self.v0_mps).powi(4)", "(v / self.v0_mps).powi(2)"),
    m(16, "an advice of NaN at the line (0/0)", "(dx / (opens_in + 1.0)).min(limit)", "(dx / (opens_in - opens_in)).min(limit) * 0.0"),
    m(16, "a localisation that reports the raw distance past the line", "            None => (measured_m, 0.0),\n        };", "            None => (measured_m, 0.0),\n        };\n        let estimate = (estimate.0 - 30.0, estimate.1);"),
    m(16, "the margin's sign", "estimate.0 - MARGIN_M", "estimate.0 + 3.0 * MARGIN_M"),
    m(17, "a missing timeStamp read as 0", "let ms = u64::from(i.time_stamp.as_ref()?.0);", "let ms = i.time_stamp.as_ref().map_or(0, |t| u64::from(t.0));"),
    m(17, "only the protected green is green", "        MovementPhaseState::protected_Movement_Allowed\n        | MovementPhaseState::permissive_Movement_Allowed => Light::Green,", "        MovementPhaseState::protected_Movement_Allowed => Light::Green,"),
    m(17, "`%` of a negative time left", "let left_ms = (u64::from(end) * 100 + HOUR_MS - made) % HOUR_MS;", "let left_ms = (u64::from(end) * 100).abs_diff(made) % HOUR_MS;"),
    m(17, "a leap second's mark read as a time", "if end >= 36_000 {", "if end > 36_000 {"),
];

/// Write every mistake's source into `dir`: (its binary, its file, it).
///
/// # Errors
/// A mistake whose text is not in its solution (the list drifted).
pub fn write_all(dir: &Path) -> Result<Vec<(String, PathBuf, Mistake)>> {
    let mut out = Vec::new();
    for (k, m) in MISTAKES.iter().enumerate() {
        let Some(l) = lesson_by_number(m.lesson) else {
            bail!("mistake {k}: no lesson {}", m.lesson);
        };
        if !l.solution.contains(m.find) {
            bail!(
                "mistake {k} of lesson {} ({}): {:?} is not in its solution",
                m.lesson,
                m.what,
                m.find
            );
        }
        let bin = format!("k{:02}-{k:02}", m.lesson);
        let file = dir.join(format!("{bin}.rs"));
        let text = super::decide::as_built(l, &l.solution.replacen(m.find, m.replace, 1));
        super::work::write_if_changed(&file, &text)
            .with_context(|| format!("writing {}", file.display()))?;
        out.push((bin, file, *m));
    }
    Ok(out)
}
