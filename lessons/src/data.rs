//! The paper's real data beside the checkout (`../shared/reference/reu2024`),
//! or where `REU2024_DIR` says. Never copied into the tree.

use std::path::PathBuf;

/// The folder of the paper's data.
#[must_use]
pub fn reference_dir() -> PathBuf {
    std::env::var_os("REU2024_DIR").map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/reference/reu2024"),
        PathBuf::from,
    )
}

/// One of the paper's drives (`human_25green_25red`, ...).
#[must_use]
pub fn paper_drive(stem: &str) -> PathBuf {
    reference_dir().join("drives").join(format!("{stem}.csv"))
}
