//! Merging the lanes recorded in a session into one course.
//!
//! The console saves each recorded lane as a course of its own (one lane,
//! and with its zone marked, one intersection called `intersection` whose
//! approach is the lane, its signal group named after it). A lot day needs
//! them as one course: every lane, and the approaches of an intersection
//! one intersection. [`merge`] does that: lanes keep their names (two
//! files with the same lane name clash), intersections of the same id
//! become one (the console's all share `intersection`, so a session's
//! lanes meet at one), and files whose origins are further apart than a
//! lot is ([`LOT_SPAN_M`]) are not the same lot. The result is checked as
//! `course check` checks a file ([`crate::validate`]).

use std::fmt;

use crate::course::{Course, Intersection};
use crate::geodesy::{haversine_m, LatLon};
use crate::validate::{validate, Problem};

/// Origins further apart than this are not one lot, m.
pub const LOT_SPAN_M: f64 = 1_000.0;

/// Why files cannot be one course; each names the files (and the lane or
/// intersection) concerned.
#[derive(Debug, Clone, PartialEq)]
pub enum MergeError {
    /// Nothing to merge.
    Empty,
    /// Two files have a lane of the same name.
    SameLane {
        lane: String,
        first: String,
        second: String,
    },
    /// A file's origin is too far from the first file's.
    TooFar {
        file: String,
        first: String,
        distance_m: f64,
    },
    /// Two approaches of one intersection are on the same lane.
    SameApproach {
        intersection: String,
        lane: String,
        file: String,
    },
    /// The merged course does not pass the course checks.
    Invalid(Vec<Problem>),
}

impl fmt::Display for MergeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Empty => write!(f, "no course files to merge"),
            Self::SameLane {
                lane,
                first,
                second,
            } => write!(
                f,
                "{second}: lane {lane:?} is also in {first}: rename one (its `name:` under `lanes:`) or leave one file out"
            ),
            Self::TooFar {
                file,
                first,
                distance_m,
            } => write!(
                f,
                "{file}: its origin is {:.1} km from {first}'s (more than {:.0} km): not the same lot",
                distance_m / 1000.0,
                LOT_SPAN_M / 1000.0
            ),
            Self::SameApproach {
                intersection,
                lane,
                file,
            } => write!(
                f,
                "{file}: intersection {intersection:?} already has an approach on lane {lane:?}"
            ),
            Self::Invalid(problems) => {
                write!(f, "the merged course has problems:")?;
                for p in problems {
                    write!(f, "\n  {p}")?;
                }
                Ok(())
            }
        }
    }
}

impl std::error::Error for MergeError {}

/// One course named `name` from `files` (each a file's name, for the
/// errors, and its course), in their order: the first file's origin, the
/// lowest speed limit, every lane, intersections of one id merged.
pub fn merge(name: &str, files: &[(String, Course)]) -> Result<Course, MergeError> {
    let Some((first_file, first)) = files.first() else {
        return Err(MergeError::Empty);
    };
    let origin: LatLon = first.origin_deg;
    let mut out = Course {
        name: name.to_owned(),
        origin_deg: origin,
        speed_limit_mps: first.speed_limit_mps,
        lanes: Vec::new(),
        intersections: Vec::new(),
    };
    // Which file each lane came from.
    let mut lane_from: Vec<(String, String)> = Vec::new();
    for (file, course) in files {
        let d = haversine_m(origin, course.origin_deg);
        // A NaN origin is no closer than a far one.
        if d.is_nan() || d > LOT_SPAN_M {
            return Err(MergeError::TooFar {
                file: file.clone(),
                first: first_file.clone(),
                distance_m: d,
            });
        }
        out.speed_limit_mps = out.speed_limit_mps.min(course.speed_limit_mps);
        for lane in &course.lanes {
            if let Some((_, before)) = lane_from.iter().find(|(l, _)| *l == lane.name) {
                return Err(MergeError::SameLane {
                    lane: lane.name.clone(),
                    first: before.clone(),
                    second: file.clone(),
                });
            }
            lane_from.push((lane.name.clone(), file.clone()));
            out.lanes.push(lane.clone());
        }
        for inter in &course.intersections {
            let at = if let Some(at) = out.intersections.iter().position(|i| i.id == inter.id) {
                at
            } else {
                out.intersections.push(Intersection {
                    id: inter.id.clone(),
                    approaches: Vec::new(),
                });
                out.intersections.len() - 1
            };
            let merged = &mut out.intersections[at];
            for a in &inter.approaches {
                if merged.approaches.iter().any(|b| b.lane == a.lane) {
                    return Err(MergeError::SameApproach {
                        intersection: inter.id.clone(),
                        lane: a.lane.clone(),
                        file: file.clone(),
                    });
                }
                merged.approaches.push(a.clone());
            }
        }
    }
    let problems = validate(&out);
    if problems.is_empty() {
        Ok(out)
    } else {
        Err(MergeError::Invalid(problems))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::builtin::campus_lot;
    use crate::course::Lane;

    /// The built-in lot's lanes as the console saves them: a course per
    /// lane, its approach in an intersection called `intersection`.
    fn as_recorded() -> Vec<(String, Course)> {
        let lot = campus_lot();
        lot.lanes
            .iter()
            .map(|lane| {
                let approach = lot.intersections[0]
                    .approaches
                    .iter()
                    .find(|a| a.lane == lane.name)
                    .expect("an approach per lane")
                    .clone();
                let course = Course {
                    name: lane.name.clone(),
                    origin_deg: approach.stop_deg,
                    speed_limit_mps: lot.speed_limit_mps,
                    lanes: vec![lane.clone()],
                    intersections: vec![Intersection {
                        id: "intersection".into(),
                        approaches: vec![approach],
                    }],
                };
                (format!("{}.yaml", lane.name), course)
            })
            .collect()
    }

    #[test]
    fn recorded_lanes_become_one_course_with_one_intersection() {
        let files = as_recorded();
        let lot = merge("lot", &files).expect("merges");
        let built = campus_lot();
        assert_eq!(lot.name, "lot");
        assert_eq!(lot.origin_deg, files[0].1.origin_deg);
        assert_eq!(lot.lanes, built.lanes);
        assert_eq!(lot.intersections.len(), 1);
        assert_eq!(lot.intersections[0].id, "intersection");
        assert_eq!(
            lot.intersections[0].approaches,
            built.intersections[0].approaches
        );
        assert!(validate(&lot).is_empty());
    }

    #[test]
    fn the_lowest_speed_limit_and_named_intersections_are_kept() {
        let mut files = as_recorded();
        files[1].1.speed_limit_mps = 2.0;
        files[1].1.intersections[0].id = "gate".into();
        let lot = merge("lot", &files).expect("merges");
        assert_eq!(lot.speed_limit_mps, 2.0);
        let ids: Vec<&str> = lot.intersections.iter().map(|i| i.id.as_str()).collect();
        assert_eq!(ids, ["intersection", "gate"]);
    }

    #[test]
    fn clashing_lanes_far_origins_and_nothing_are_refused_naming_the_files() {
        let files = as_recorded();
        let twice = vec![files[0].clone(), files[0].clone()];
        let e = merge("lot", &twice).unwrap_err();
        assert!(matches!(e, MergeError::SameLane { .. }));
        assert!(
            e.to_string()
                .contains("lane \"northbound\" is also in northbound.yaml"),
            "{e}"
        );

        let mut far = files.clone();
        far[1].1.origin_deg = LatLon::new(42.5, -83.25);
        far[1].1.lanes[0]
            .points_deg
            .iter_mut()
            .for_each(|p| p.lat_deg += 0.028);
        let e = merge("lot", &far).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("southbound.yaml: its origin is 3.1 km from northbound.yaml's"),
            "{e}"
        );

        let mut nan = files.clone();
        nan[1].1.origin_deg = LatLon::new(f64::NAN, 0.0);
        assert!(matches!(merge("lot", &nan), Err(MergeError::TooFar { .. })));

        assert_eq!(merge("lot", &[]), Err(MergeError::Empty));
    }

    #[test]
    fn two_approaches_on_one_lane_and_an_invalid_result_are_refused() {
        let mut files = as_recorded();
        let extra = files[0].1.intersections[0].approaches[0].clone();
        files[1].1.intersections[0].approaches.push(extra);
        let e = merge("lot", &files).unwrap_err();
        assert!(
            e.to_string()
                .contains("already has an approach on lane \"northbound\""),
            "{e}"
        );

        let mut files = as_recorded();
        let at = files[1].1.origin_deg;
        files[1].1.lanes.push(Lane {
            name: "stub".into(),
            closed: false,
            points_deg: vec![at],
        });
        let e = merge("lot", &files).unwrap_err();
        assert!(matches!(e, MergeError::Invalid(_)), "{e}");
        assert!(e.to_string().contains("lanes[2]"), "{e}");
    }
}
