//! A session's bag judged when its console has ended: `rosbag info`
//! reads it, no red crossing (an entry braking to the all-stop told
//! apart), no collision, and on the day (`drive`), the all-stop kept.

use super::checks::{self, Check};
use super::day::{tail, Day};
use std::process::Command;

/// A session's bag: readable by `rosbag info`, no red crossing, no
/// collision, and on the day, the all-stop kept.
pub(super) fn check_bag(
    day: &mut Day,
    bag: &std::path::Path,
    drive: bool,
    lanes: &std::collections::BTreeMap<String, String>,
) {
    let name = bag
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    let info = Command::new("rosbag").arg("info").arg(bag).output();
    day.check(Check::new(
        format!("{name}: rosbag info reads it"),
        info.as_ref().is_ok_and(|o| o.status.success()),
        info.map_or_else(
            |e| format!("rosbag: {e}"),
            |o| tail(&String::from_utf8_lossy(&o.stdout), 1),
        ),
    ));
    let read = checks::read(bag).and_then(|b| {
        let s = crate::session::Session::from_bag(&b, &name)?;
        Ok((b, s))
    });
    let (b, s) = match read {
        Ok(x) => x,
        Err(e) => {
            day.check(Check::new(format!("{name}: read"), false, format!("{e:#}")));
            return;
        }
    };
    let orders = checks::orders(&b);
    day.check(red_crossings(&name, &s, &orders));
    let odom = checks::odometry(&b);
    let length = vehicle::params::GEM_E2.length_m;
    // One behind another on a lane: closer than a car's length is a
    // collision; on two lanes (passing at the crossing), closer than its
    // width.
    let same = |a: &str, b: &str| lanes.get(a).is_some_and(|l| lanes.get(b) == Some(l));
    for (on_one, limit, what) in [
        (true, length, "length"),
        (false, checks::CAR_WIDTH_M, "width"),
    ] {
        if let Some((d, a, c)) = checks::closest(&odom, |a, b| same(a, b) == on_one) {
            day.check(Check::new(
                format!(
                    "{name}: no collision ({})",
                    if on_one { "one lane" } else { "two lanes" }
                ),
                d > limit,
                format!(
                    "closest {a} and {c}: {d:.1} m centre to centre (a car is {limit} m in {what})"
                ),
            ));
        }
    }
    if drive {
        for c in checks::all_stop(&odom, &orders, &vehicle::params::GEM_E2, 40.0) {
            day.check(c);
        }
    }
}

/// The bag's red crossings; an entry braking to the all-stop is told
/// apart, not counted.
fn red_crossings(name: &str, s: &crate::session::Session, orders: &[(f64, bool)]) -> Check {
    // A car that cannot stop short of the line when the all-stop comes
    // enters on the all-red it brings, braking: that is the order obeyed.
    let held = |t: f64| checks::under_all_stop(orders, t + s.t0_s);
    let mut red = Vec::new();
    let mut braking = Vec::new();
    for c in &s.cars {
        for &(t, v) in &c.red_entries {
            if held(t) {
                braking.push(format!("{} at {v:.2} m/s", c.name));
            } else {
                red.push(format!("{} at {t:.1} s", c.name));
            }
        }
    }
    Check::new(
        format!("{name}: no red crossing"),
        red.is_empty(),
        if braking.is_empty() {
            format!("{red:?}")
        } else {
            format!(
                "{red:?}; entered braking to the all-stop (not counted): {}",
                braking.join(", ")
            )
        },
    )
}
