//! A received message, field by field, for people: `station v2x decode`,
//! the console's V2X screen and the lesson's checks print this.

use std::fmt::Write as _;

use c_its_parser::standards::dsrc_2_2_1::etsi_its_dsrc as dsrc;

use crate::spatem::{STATUS_FIXED_TIME, STATUS_MANUAL};
use crate::time::{self, MARKS_PER_HOUR};
use crate::wire::{Message, Received};

/// The standard's name of a movement state.
#[must_use]
pub fn state_name(s: dsrc::MovementPhaseState) -> &'static str {
    use dsrc::MovementPhaseState as P;
    match s {
        P::unavailable => "unavailable",
        P::dark => "dark",
        P::stop_Then_Proceed => "stop-Then-Proceed",
        P::stop_And_Remain => "stop-And-Remain",
        P::pre_Movement => "pre-Movement",
        P::permissive_Movement_Allowed => "permissive-Movement-Allowed",
        P::protected_Movement_Allowed => "protected-Movement-Allowed",
        P::permissive_clearance => "permissive-clearance",
        P::protected_clearance => "protected-clearance",
        P::caution_Conflicting_Traffic => "caution-Conflicting-Traffic",
    }
}

/// A time mark as `mm:ss.t` past the hour.
#[must_use]
pub fn mark_text(m: u16) -> String {
    match m {
        MARKS_PER_HOUR => "leap second".to_owned(),
        m if m > MARKS_PER_HOUR => "unknown".to_owned(),
        m => format!("{:02}:{:02}.{}", m / 600, (m % 600) / 10, m % 10),
    }
}

fn timing_text(t: &dsrc::TimeChangeDetails, stamp_s: Option<f64>) -> String {
    let mut s = String::new();
    if let Some(st) = &t.start_time {
        let _ = write!(s, "start {} ({})  ", st.0, mark_text(st.0));
    }
    let _ = write!(
        s,
        "minEnd {} ({})",
        t.min_end_time.0,
        mark_text(t.min_end_time.0)
    );
    if let Some(m) = &t.max_end_time {
        let _ = write!(s, "  maxEnd {} ({})", m.0, mark_text(m.0));
    }
    if let Some(l) = &t.likely_time {
        let _ = write!(s, "  likely {} ({})", l.0, mark_text(l.0));
        if let Some(d) = stamp_s.and_then(|at| time::until(l.0, at)) {
            let _ = write!(s, ": {d:.1} s after the stamp");
        }
    }
    s
}

fn status_text(bits: &dsrc::IntersectionStatusObject) -> String {
    let mut names = Vec::new();
    if bits.0[STATUS_MANUAL] {
        names.push("manualControlIsEnabled");
    }
    if bits.0[STATUS_FIXED_TIME] {
        names.push("fixedTimeOperation");
    }
    if names.is_empty() {
        "none set".to_owned()
    } else {
        names.join(", ")
    }
}

fn name_of(n: Option<&dsrc::DescriptiveName>) -> String {
    n.map_or_else(String::new, |n| format!(" {:?}", n.0.to_string()))
}

fn spatem_text(
    out: &mut String,
    m: &c_its_parser::standards::spatem_2_2_1::spatem_pdu_descriptions::SPATEM,
    now_s: f64,
) {
    let stamp = crate::spatem::read(m, now_s).ok().map(|r| r.stamp_s);
    for i in &m.spat.intersections.0 {
        let _ = writeln!(
            out,
            "  intersection {}{}: revision {}, status {}",
            i.id.id.0,
            name_of(i.name.as_ref()),
            i.revision.0,
            status_text(&i.status)
        );
        let moy = i.moy.as_ref().map_or(time::MOY_UNKNOWN, |m| m.0);
        let ds = i.time_stamp.as_ref().map_or(u16::MAX, |d| d.0);
        let _ = writeln!(
            out,
            "    moy {moy} (day {}, {:02}:{:02} UTC), timeStamp {ds} ms",
            moy / 1440 + 1,
            (moy % 1440) / 60,
            moy % 60
        );
        for s in &i.states.0 {
            let _ = writeln!(
                out,
                "    signal group {}{}:",
                s.signal_group.0,
                name_of(s.movement_name.as_ref())
            );
            for e in &s.state_time_speed.0 {
                let t = e
                    .timing
                    .as_ref()
                    .map_or_else(|| "no timing (held)".to_owned(), |t| timing_text(t, stamp));
                let _ = writeln!(out, "      {:<28} {t}", state_name(e.event_state));
            }
        }
    }
}

fn mapem_text(
    out: &mut String,
    m: &c_its_parser::standards::mapem_2_2_1::mapem_pdu_descriptions::MAPEM,
) {
    let _ = writeln!(out, "  msgIssueRevision {}", m.map.msg_issue_revision.0);
    match crate::mapem::read(m) {
        Err(e) => {
            let _ = writeln!(out, "  (cannot read its lanes: {e})");
        }
        Ok(xs) => {
            for x in xs {
                let _ = writeln!(
                    out,
                    "  intersection {} {:?}: revision {}, refPoint {:.7}, {:.7}",
                    x.id, x.name, x.revision, x.reference.lat_deg, x.reference.lon_deg
                );
                let frame = waypoints::LocalFrame::new(x.reference);
                for l in &x.lanes {
                    let length: f64 = l
                        .points
                        .windows(2)
                        .map(|w| waypoints::haversine_m(w[0], w[1]))
                        .sum();
                    let first = l
                        .points
                        .first()
                        .map(|p| frame.to_local(*p))
                        .unwrap_or_default();
                    let links: Vec<String> = l
                        .connections
                        .iter()
                        .map(|(to, g)| match g {
                            Some(g) => format!("to lane {to} on signal group {g}"),
                            None => format!("to lane {to}"),
                        })
                        .collect();
                    let _ = writeln!(
                        out,
                        "    lane {} {:?}: {}, {} nodes over {length:.1} m, first at {:+.2} m east {:+.2} m north{}{}",
                        l.id,
                        l.name,
                        if l.ingress { "ingress (first node: the stop line)" } else { "egress" },
                        l.points.len(),
                        first.east_m,
                        first.north_m,
                        if links.is_empty() { "" } else { "; " },
                        links.join(", ")
                    );
                }
            }
        }
    }
}

/// `r`, received when the reader's clock said `now_s`, field by field.
#[must_use]
pub fn describe(r: &Received, now_s: f64) -> String {
    let (header, kind) = match &r.message {
        Message::Spatem(m) => (&m.header, "SPATEM"),
        Message::Mapem(m) => (&m.header, "MAPEM"),
    };
    let mut out = format!(
        "{kind}: GeoNetworking single-hop broadcast from {} (GN timestamp {}), BTP-B port {}\n",
        r.source.0,
        r.source.1,
        if kind == "SPATEM" {
            crate::wire::BTP_PORT_SPATEM
        } else {
            crate::wire::BTP_PORT_MAPEM
        }
    );
    let _ = writeln!(
        out,
        "  header: protocolVersion {}, messageId {}, stationId {}",
        header.protocol_version.0, header.message_id.0, header.station_id.0
    );
    match &r.security {
        Some(sec) => {
            let _ = writeln!(out, "  secured: {}", sec.summary());
            if let crate::security::SignerId::Certificate { cert, coer, .. } = &sec.signer {
                if let Ok(t) = crate::security::cert::read(cert, coer) {
                    let _ = writeln!(out, "  certificate: {}", t.summary());
                }
            }
        }
        None => out.push_str("  unsecured\n"),
    }
    match &r.message {
        Message::Spatem(m) => spatem_text(&mut out, m, now_s),
        Message::Mapem(m) => mapem_text(&mut out, m),
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn marks_read_as_minutes_and_seconds_past_the_hour() {
        assert_eq!(mark_text(25_273), "42:07.3");
        assert_eq!(mark_text(0), "00:00.0");
        assert_eq!(mark_text(36_000), "leap second");
        assert_eq!(mark_text(36_001), "unknown");
    }
}
