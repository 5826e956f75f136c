//! The lot's clocks. Signed SPaT is refused by a car whose clock is too
//! far from the RSU's (the RSU runs beside this station): a car behind
//! sees every message "stamped in its future", a car ahead sees them old.
//! The station learns each car's offset twice: from the clock a remote
//! machine tells as its node starts over ssh, and from every status's
//! stamp; it warns before the offset reaches the window.

/// A car whose clock is this much behind the station's (s) is warned of:
/// it refuses SPaT stamped more than [`rsu::auth::MAX_AHEAD_S`] after its
/// own clock.
pub const WARN_BEHIND_S: f64 = 0.15;
/// A car whose clock is this much ahead (s) is warned of: it refuses SPaT
/// stamped more than [`rsu::auth::MAX_AGE_S`] before its clock.
pub const WARN_AHEAD_S: f64 = 1.5;

/// Whether an offset (a car's clock less this station's, s) is outside
/// the margin the warnings keep.
#[must_use]
pub fn off(offset_s: f64) -> bool {
    !(-WARN_BEHIND_S..=WARN_AHEAD_S).contains(&offset_s)
}

/// What to say of `name`'s clock at `offset_s`, where it is off.
#[must_use]
pub fn concern(name: &str, offset_s: f64) -> Option<String> {
    if offset_s < -WARN_BEHIND_S {
        Some(format!(
            "{name}'s clock is {:.1} s behind this laptop's",
            -offset_s
        ))
    } else if offset_s > WARN_AHEAD_S {
        Some(format!(
            "{name}'s clock is {offset_s:.1} s ahead of this laptop's"
        ))
    } else {
        None
    }
}

/// The reason a car at `offset_s` gives when it refuses signed SPaT.
#[must_use]
pub fn refusal(offset_s: f64) -> &'static str {
    if offset_s < 0.0 {
        "stamped in its future"
    } else {
        "as too old"
    }
}

/// What the lot's operator is told to do about clocks that are off.
pub const ADVICE: &str = "the lot's clocks must agree (chrony: the lot chapter)";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_margins_sit_inside_the_window_signed_spat_allows() {
        const {
            assert!(WARN_BEHIND_S < rsu::auth::MAX_AHEAD_S);
            assert!(WARN_AHEAD_S < rsu::auth::MAX_AGE_S);
        }
        assert!(!off(0.0) && !off(-0.1) && !off(1.4));
        assert!(off(-0.2) && off(1.6) && off(-3.0));
        assert_eq!(
            concern("car1", -3.04).as_deref(),
            Some("car1's clock is 3.0 s behind this laptop's")
        );
        assert_eq!(
            concern("car2", 1.75).as_deref(),
            Some("car2's clock is 1.8 s ahead of this laptop's")
        );
        assert_eq!(concern("car3", 0.05), None);
        assert_eq!(refusal(-3.0), "stamped in its future");
        assert_eq!(refusal(2.5), "as too old");
    }
}
