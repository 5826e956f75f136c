//! System tests, one module per topic.

mod all_stop;
mod book;
mod modules;
mod paper_courses;
mod real_drives;
mod restarts;
mod ros;
mod simulation;
mod v2x_broadcast;
