//! A course by what a user typed: the built-in course's name or a file's
//! path. Above both [`builtin`](crate::builtin) and [`yaml`](crate::yaml),
//! so neither needs the other's names.

use std::path::Path;

use crate::course::Course;
use crate::yaml::{load_course, CourseError, Format};

/// The built-in course for its name (`builtin:campus-lot`,
/// `builtin:lot-and-corridor`), else the course file at that path, loaded
/// and validated.
pub fn load_course_or_builtin(arg: &str) -> Result<(Format, Course), CourseError> {
    if arg == crate::builtin::CAMPUS_LOT {
        return Ok((Format::Course, crate::builtin::campus_lot()));
    }
    if arg == crate::builtin::LOT_AND_CORRIDOR {
        return Ok((Format::Course, crate::builtin::lot_and_corridor()));
    }
    load_course(Path::new(arg))
}
