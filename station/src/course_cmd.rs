//! `station course check`, `import` and `merge`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use waypoints::validate::{describe, gaps_m, median};
use waypoints::yaml::{self, Format};
use waypoints::{Course, Route};

/// Load a course by path, or the built-in one by its name.
pub fn load(arg: &Path) -> Result<(Format, Course)> {
    Ok(waypoints::load_course_or_builtin(&arg.to_string_lossy())?)
}

/// A human summary of a valid course.
pub fn summary(source: &str, format: Format, course: &Course) -> Result<String> {
    let route = Route::new(course).map_err(|p| anyhow::anyhow!("{source}: {}", describe(&p)))?;
    let mut s = String::new();
    let fmt = match format {
        Format::Course => "course file",
        Format::Paper => "paper waypoint file",
    };
    let o = course.origin_deg;
    writeln!(s, "{source}: ok ({fmt})")?;
    writeln!(
        s,
        "course {:?}: origin {:.7}, {:.7}; speed limit {:.2} m/s",
        course.name, o.lat_deg, o.lon_deg, course.speed_limit_mps
    )?;
    writeln!(
        s,
        "{:<14} {:>5} {:>7} {:>10}   spacing min / median / max (m)",
        "lane", "shape", "points", "length_m"
    )?;
    for lane in &course.lanes {
        let gaps = gaps_m(&lane.points_deg, lane.closed);
        let min = gaps.iter().copied().fold(f64::INFINITY, f64::min);
        let max = gaps.iter().copied().fold(0.0, f64::max);
        let len = route
            .lane(&lane.name)
            .map_or(0.0, waypoints::LaneRoute::length_m);
        writeln!(
            s,
            "{:<14} {:>5} {:>7} {:>10.2}   {:.2} / {:.2} / {:.2}",
            lane.name,
            if lane.closed { "loop" } else { "open" },
            lane.points_deg.len(),
            len,
            min,
            median(&gaps).unwrap_or(0.0),
            max
        )?;
    }
    if course.intersections.is_empty() {
        writeln!(s, "no intersection")?;
    }
    for inter in &course.intersections {
        writeln!(s, "intersection {:?}:", inter.id)?;
        for lane in route.lanes() {
            for stop in lane
                .stops()
                .iter()
                .filter(|st| st.intersection_id == inter.id)
            {
                writeln!(
                    s,
                    "  {:<14} group {:<12} stop point {:>7.2} m from the lane's first point, zone {:.2} m",
                    lane.name, stop.signal_group, stop.stop_m, stop.zone_m
                )?;
            }
        }
    }
    Ok(s)
}

/// Check each file; print a summary or every error. `Ok(false)` if any
/// file had errors.
pub fn check(files: &[PathBuf]) -> Result<bool> {
    let mut all_ok = true;
    for f in files {
        let source = f.display().to_string();
        match load(f).and_then(|(format, course)| summary(&source, format, &course)) {
            Ok(text) => {
                use std::io::Write as _;
                // A reader that went away (`| head`) is not an error.
                let _ = std::io::stdout().lock().write_all(text.as_bytes());
            }
            Err(e) => {
                eprintln!("{e:#}");
                all_ok = false;
            }
        }
    }
    Ok(all_ok)
}

/// Merge paper waypoint files (one lane each) into one course file.
pub fn import(name: &str, files: &[PathBuf], out: &Path) -> Result<String> {
    if files.is_empty() {
        bail!("import needs at least one paper waypoint file");
    }
    let mut lanes = Vec::new();
    for f in files {
        lanes.push((yaml::stem(f), yaml::load_paper(f)?));
    }
    let course = yaml::course_from_paper(name, &lanes).map_err(|p| {
        anyhow::anyhow!(
            "{}",
            p.iter()
                .map(ToString::to_string)
                .collect::<Vec<_>>()
                .join("\n")
        )
    })?;
    let problems = waypoints::validate(&course);
    if !problems.is_empty() {
        bail!(
            "the merged course has problems:\n{}",
            problems
                .iter()
                .map(|p| format!("  {p}"))
                .collect::<Vec<_>>()
                .join("\n")
        );
    }
    yaml::save_course(&course, out).with_context(|| format!("writing {}", out.display()))?;
    summary(&out.display().to_string(), Format::Course, &course)
}

/// Merge course files (the console's one-lane files, or any) into one
/// course file, checked as `check` checks it; nothing is written unless
/// it passes.
pub fn merge(name: &str, files: &[PathBuf], out: &Path) -> Result<String> {
    let mut courses = Vec::new();
    for f in files {
        let (format, course) = load(f)?;
        if format == Format::Paper {
            bail!(
                "{}: a paper waypoint file (no intersection): use `station course import` for those",
                f.display()
            );
        }
        courses.push((f.display().to_string(), course));
    }
    let course = waypoints::merge::merge(name, &courses).map_err(|e| anyhow::anyhow!("{e}"))?;
    let source = out.display().to_string();
    // What `check` says of it, before anything is written.
    let text = summary(&source, Format::Course, &course)?;
    yaml::save_course(&course, out).with_context(|| format!("writing {}", out.display()))?;
    Ok(text)
}
