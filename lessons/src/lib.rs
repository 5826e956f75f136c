//! The course's lessons, rustlings-style, on the project's real types.
//!
//! - [`catalogue`]: every lesson in order: its file, title, minutes,
//!   objectives, hints (a nudge, then the key idea), and the text of its
//!   exercise and solution (the shipped copies, for `station lesson reset`
//!   and for showing the solution once the lesson has passed).
//! - [`drive`]: the driving lessons' harness: the student's code as a car's
//!   driver in seeded simulator scenarios, scored (red-light crossings,
//!   stops, ∫|a|dt, time lost) beside the paper rule and glide, with the
//!   trajectories for the plots. The station runs it, calling the
//!   student's code across the process boundary.
//! - [`capstone`]: the last lesson's harness: the student's localisation,
//!   trust, advisor and following composed behind traits, scored with a
//!   composite against the paper rule and glide.
//! - [`data`]: where the paper's real data is, for the lesson on real drives.
//! - [`signing`]: an RSU's key pair and the signature check, for the lesson
//!   on signed SPaT.
//! - [`spatem`]: the standard's SPATEM types and a capture of the lot's
//!   broadcast, for the lesson on reading one.
//! - [`subject`]: the protocol a lesson's program answers the station on
//!   (its shipped `main` serves the student's functions and objects).
//! - [`verdict`]: the source the station builds from a student's copy.
//!
//! The exercises themselves (`exercises/NN_*.rs`) and the solutions
//! (`solutions/NN_*.rs`, the instructor's folder) are not part of this
//! crate's build: `station lesson` compiles a student's copy as its own
//! binary against this crate and the project's libraries, and `station
//! lesson check` proves every exercise fails as shipped and every solution
//! passes its tests and clippy.

pub mod capstone;
pub mod catalogue;
pub mod data;
pub mod drive;
pub mod signing;
pub mod spatem;
pub mod subject;
pub mod verdict;

pub use catalogue::{Kind, Lesson, LESSONS};

/// The checkout this crate was built from: the exercises build against its
/// crates, and the shipped exercises and solutions are in it.
#[must_use]
pub fn checkout() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map_or_else(
            || std::path::PathBuf::from("."),
            std::path::Path::to_path_buf,
        )
}
