//! All YAML of the project goes through this module: course files in our
//! format and the paper's, and any other serde struct (launch files, plans).
//!
//! Syntax and schema errors carry the file, line and column.

use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use crate::course::{Approach, Course, Intersection, Lane, DEFAULT_SPEED_LIMIT_MPS};
use crate::geodesy::LatLon;
use crate::validate::{validate, Problem};

/// Why a YAML file could not be turned into a value.
#[derive(Debug, thiserror::Error)]
pub enum YamlError {
    // The reason is in the message (not a `source` too, which would say
    // it twice in an error chain).
    #[error("{path}: cannot read: {error}")]
    Io { path: String, error: std::io::Error },
    #[error("{path}:{line}:{column}: {message}")]
    Syntax {
        path: String,
        line: usize,
        column: usize,
        message: String,
    },
    #[error("{path}: {message}")]
    Other { path: String, message: String },
}

/// Why a course could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum CourseError {
    #[error(transparent)]
    Yaml(#[from] YamlError),
    #[error("{}", render_problems(path, problems))]
    Invalid {
        path: String,
        problems: Vec<Problem>,
    },
}

fn render_problems(path: &str, problems: &[Problem]) -> String {
    use std::fmt::Write as _;
    let mut s = format!("{path}: {} problem(s) in the course", problems.len());
    for p in problems {
        let _ = write!(s, "\n  {path}: {p}");
    }
    s
}

fn yaml_error(path: &str, e: &serde_norway::Error) -> YamlError {
    match e.location() {
        Some(loc) => YamlError::Syntax {
            path: path.to_owned(),
            line: loc.line(),
            column: loc.column(),
            // serde_norway appends "at line L column C"; we already say it.
            message: e
                .to_string()
                .split(" at line ")
                .next()
                .unwrap_or_default()
                .to_owned(),
        },
        None => YamlError::Other {
            path: path.to_owned(),
            message: e.to_string(),
        },
    }
}

/// Parse `text` (from `path`, for messages) into any serde type.
pub fn from_str<T: DeserializeOwned>(text: &str, path: &str) -> Result<T, YamlError> {
    serde_norway::from_str(text).map_err(|e| yaml_error(path, &e))
}

/// Serialize any serde type as YAML.
pub fn to_string<T: Serialize>(value: &T) -> Result<String, YamlError> {
    serde_norway::to_string(value).map_err(|e| YamlError::Other {
        path: "<memory>".into(),
        message: e.to_string(),
    })
}

/// Read a file as text, naming it on failure.
pub fn read(path: &Path) -> Result<String, YamlError> {
    std::fs::read_to_string(path).map_err(|error| YamlError::Io {
        path: path.display().to_string(),
        error,
    })
}

/// Write `text` to `path` atomically: a temporary file beside it, synced,
/// then renamed over the target, so a crash leaves the old file or the new.
pub fn write_atomic(path: &Path, text: &str) -> Result<(), YamlError> {
    use std::io::Write;
    let io = |error| YamlError::Io {
        path: path.display().to_string(),
        error,
    };
    let mut tmp = PathBuf::from(path);
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(format!(".{}.tmp", std::process::id()));
    tmp.set_file_name(name);
    let mut f = std::fs::File::create(&tmp).map_err(io)?;
    f.write_all(text.as_bytes()).map_err(io)?;
    f.sync_all().map_err(io)?;
    drop(f);
    std::fs::rename(&tmp, path).map_err(io)
}

/// The paper's waypoint file: one lane, one intersection's begin and end.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaperLane {
    pub intersections: Vec<LatLon>,
    pub waypoints: Vec<LatLon>,
}

/// Which format a course file is in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// This project's course file.
    Course,
    /// The paper's two-key file (`intersections`, `waypoints`), one lane.
    Paper,
}

/// Tell our format from the paper's by the top-level keys.
fn detect(text: &str, path: &str) -> Result<Format, YamlError> {
    let value: serde_norway::Value = from_str(text, path)?;
    let paper = value.as_mapping().is_some_and(|m| {
        m.contains_key("waypoints") && !m.contains_key("lanes") && !m.contains_key("name")
    });
    Ok(if paper { Format::Paper } else { Format::Course })
}

/// Turn paper lanes into one course: each file a closed lane named after
/// it, all entering one intersection with a signal group per lane.
///
/// The first point of `intersections` is the stop point, the second the
/// end of the crossing zone; a list of another length is reported.
pub fn course_from_paper(
    name: &str,
    lanes: &[(String, PaperLane)],
) -> Result<Course, Vec<Problem>> {
    let mut problems = Vec::new();
    let mut approaches = Vec::new();
    for (lane, paper) in lanes {
        if let [stop, end] = paper.intersections[..] {
            approaches.push(Approach {
                lane: lane.clone(),
                stop_deg: stop,
                end_deg: end,
                signal_group: lane.clone(),
            });
        } else {
            problems.push(Problem::new(
                format!("lane {lane:?} intersections"),
                format!(
                    "expected 2 points (begin and end of the crossing zone), found {}",
                    paper.intersections.len()
                ),
            ));
        }
    }
    if !problems.is_empty() {
        return Err(problems);
    }
    let origin = approaches
        .first()
        .map(|a| a.stop_deg)
        .or_else(|| {
            lanes
                .first()
                .and_then(|(_, p)| p.waypoints.first().copied())
        })
        .unwrap_or(LatLon::new(0.0, 0.0));
    Ok(Course {
        name: name.to_owned(),
        origin_deg: origin,
        speed_limit_mps: DEFAULT_SPEED_LIMIT_MPS,
        lanes: lanes
            .iter()
            .map(|(lane, p)| Lane {
                name: lane.clone(),
                closed: true,
                points_deg: p.waypoints.clone(),
            })
            .collect(),
        intersections: vec![Intersection {
            id: "intersection".into(),
            approaches,
        }],
    })
}

/// The lane name a paper file gets: its file stem.
#[must_use]
pub fn stem(path: &Path) -> String {
    path.file_stem()
        .map_or_else(|| "lane".to_owned(), |s| s.to_string_lossy().into_owned())
}

/// Parse course text in either format, without validating it.
pub fn parse_course(text: &str, path: &str) -> Result<(Format, Course), CourseError> {
    match detect(text, path)? {
        Format::Course => Ok((Format::Course, from_str(text, path)?)),
        Format::Paper => {
            let paper: PaperLane = from_str(text, path)?;
            let lane = stem(Path::new(path));
            let course =
                course_from_paper(&lane, &[(lane.clone(), paper)]).map_err(|problems| {
                    CourseError::Invalid {
                        path: path.to_owned(),
                        problems,
                    }
                })?;
            Ok((Format::Paper, course))
        }
    }
}

/// Parse and validate course text in either format.
pub fn course_from_str(text: &str, path: &str) -> Result<(Format, Course), CourseError> {
    let (format, course) = parse_course(text, path)?;
    let problems = validate(&course);
    if problems.is_empty() {
        Ok((format, course))
    } else {
        Err(CourseError::Invalid {
            path: path.to_owned(),
            problems,
        })
    }
}

/// Load and validate a course file in either format.
pub fn load_course(path: &Path) -> Result<(Format, Course), CourseError> {
    let text = read(path)?;
    course_from_str(&text, &path.display().to_string())
}

/// Load a paper file (for merging several lanes into one course).
pub fn load_paper(path: &Path) -> Result<PaperLane, YamlError> {
    from_str(&read(path)?, &path.display().to_string())
}

/// A YAML scalar for a string, quoted when plain style would change it.
fn scalar(text: &str) -> Result<String, YamlError> {
    Ok(to_string(&text)?.trim_end().to_owned())
}

/// `[lat, lon]` in flow style: one waypoint per line reads like the paper's
/// files. `{}` prints the shortest decimal that reads back to the same f64.
fn point(p: LatLon) -> String {
    format!("[{}, {}]", p.lat_deg, p.lon_deg)
}

/// The course as YAML in our format, with a header comment.
///
/// Written by hand rather than by serde so that points stay one per line;
/// the tests read every written course back through serde.
pub fn course_to_string(course: &Course) -> Result<String, YamlError> {
    use std::fmt::Write as _;
    let mut s =
        String::from("# Course file: lanes of [lat, lon] waypoints (degrees) in driving order.\n");
    let w = &mut s;
    // Writing to a String cannot fail.
    let _ = writeln!(w, "name: {}", scalar(&course.name)?);
    let _ = writeln!(w, "origin_deg: {}", point(course.origin_deg));
    let _ = writeln!(w, "speed_limit_mps: {}", course.speed_limit_mps);
    let _ = writeln!(w, "lanes:");
    for lane in &course.lanes {
        let _ = writeln!(w, "  - name: {}", scalar(&lane.name)?);
        let _ = writeln!(w, "    closed: {}", lane.closed);
        let _ = writeln!(w, "    points_deg:");
        for &p in &lane.points_deg {
            let _ = writeln!(w, "      - {}", point(p));
        }
    }
    let _ = writeln!(
        w,
        "intersections:{}",
        if course.intersections.is_empty() {
            " []"
        } else {
            ""
        }
    );
    for inter in &course.intersections {
        let _ = writeln!(w, "  - id: {}", scalar(&inter.id)?);
        let _ = writeln!(w, "    approaches:");
        for a in &inter.approaches {
            let _ = writeln!(w, "      - lane: {}", scalar(&a.lane)?);
            let _ = writeln!(w, "        stop_deg: {}", point(a.stop_deg));
            let _ = writeln!(w, "        end_deg: {}", point(a.end_deg));
            let _ = writeln!(w, "        signal_group: {}", scalar(&a.signal_group)?);
        }
    }
    Ok(s)
}

/// Save a course atomically in our format.
pub fn save_course(course: &Course, path: &Path) -> Result<(), YamlError> {
    write_atomic(path, &course_to_string(course)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = "\
name: t
origin_deg: [42.472, -83.25]
speed_limit_mps: 2.24
lanes:
  - name: a
    closed: false
    points_deg: [[42.472, -83.25], [42.47203, -83.25], [42.47206, -83.25]]
";

    #[test]
    fn our_format_parses() {
        let (format, course) = course_from_str(GOOD, "t.yaml").unwrap();
        assert_eq!(format, Format::Course);
        assert_eq!(course.lanes[0].points_deg.len(), 3);
    }

    #[test]
    fn unknown_key_names_line_and_column() {
        let text = GOOD.replace("closed: false", "closed: false\n    colour: red");
        let err = course_from_str(&text, "t.yaml").unwrap_err().to_string();
        assert!(err.starts_with("t.yaml:7:"), "{err}");
        assert!(err.contains("unknown field `colour`"), "{err}");
    }

    #[test]
    fn syntax_error_names_line() {
        let err = course_from_str("name: [unclosed\n", "bad.yaml")
            .unwrap_err()
            .to_string();
        assert!(err.starts_with("bad.yaml:"), "{err}");
    }

    #[test]
    fn awkward_names_survive_the_round_trip() {
        let (_, mut course) = course_from_str(GOOD, "t.yaml").unwrap();
        course.name = "yes: # [odd] 'name'".into();
        course.lanes[0].name = "0x10".into();
        let text = course_to_string(&course).unwrap();
        assert_eq!(parse_course(&text, "t.yaml").unwrap().1, course);
    }

    #[test]
    fn round_trip_through_yaml() {
        let (_, course) = course_from_str(GOOD, "t.yaml").unwrap();
        let text = course_to_string(&course).unwrap();
        let (_, again) = course_from_str(&text, "again.yaml").unwrap();
        assert_eq!(course, again);
    }

    #[test]
    fn paper_file_with_three_intersection_points_is_refused() {
        let text = "intersections: [[1, 1], [1, 1.00001], [1, 1.00002]]\nwaypoints: [[1, 1], [1, 1.00003]]\n";
        let err = course_from_str(text, "x/lane.yaml")
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("lane \"lane\" intersections: expected 2 points"),
            "{err}"
        );
    }

    #[test]
    fn atomic_write_replaces_file() {
        let dir = std::env::temp_dir().join(format!("wp-atomic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("c.yaml");
        write_atomic(&path, "one").unwrap();
        write_atomic(&path, "two").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "two");
        assert_eq!(
            std::fs::read_dir(&dir).unwrap().count(),
            1,
            "no temp file left"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
