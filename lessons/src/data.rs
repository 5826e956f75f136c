//! The paper's real data: where `REU2024_DIR` says (a clone of the
//! paper's repository, MMachado05/REU-2024, or a folder laid out as
//! `../shared/reference/reu2024`), else `../shared/reference/reu2024`
//! beside the checkout. Never copied into the tree (GPL-3.0).

use std::path::PathBuf;

/// How to get the paper's data, for a message.
pub const HOW_TO_GET_IT: &str = "git clone https://github.com/MMachado05/REU-2024 && git -C REU-2024 checkout d38e175b850217e5a14b7a434078ce0909314912, then set REU2024_DIR to the clone";

/// The folder of the paper's data.
#[must_use]
pub fn reference_dir() -> PathBuf {
    std::env::var_os("REU2024_DIR").map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/reference/reu2024"),
        PathBuf::from,
    )
}

/// One of the paper's drives (`human_25green_25red`, ...): in the
/// `../shared` layout, or where a clone of the paper's repository has it.
#[must_use]
pub fn paper_drive(stem: &str) -> PathBuf {
    let dir = reference_dir();
    let shared = dir.join("drives").join(format!("{stem}.csv"));
    if shared.is_file() {
        shared
    } else {
        dir.join("comfort_bags/michaels_bags/csv")
            .join(format!("{stem}.csv"))
    }
}
