//! The standard's broadcast beside `/spat` (`rsu --v2x GROUP:PORT`): a
//! SPATEM whenever `/spat` goes out (10 Hz and at every phase boundary),
//! the course's MAPEMs once a second, each in a GeoNetworking single-hop
//! broadcast over UDP multicast, secured with the RSU's authorization
//! ticket (`--v2x-ticket`) as IEEE 1609.2 signed data ([`v2x::security`]):
//! the whole ticket in the first SPATEM of each second and in every MAPEM,
//! its digest in the others; the generation time the wall clock's, in
//! microseconds, strictly increasing.

use std::net::{Ipv4Addr, SocketAddrV4};
use std::time::Duration;

use anyhow::{anyhow, bail, Context, Result};
use v2x::spatem::Layout;
use v2x::{wire, Message, Station};

use v2x::security::seal::Naming;
use v2x::security::Credential;

/// MAPEMs go out this often.
pub const MAP_EVERY: Duration = Duration::from_secs(1);

/// The node's broadcaster.
#[derive(Debug)]
pub struct Broadcast {
    sender: v2x::net::Sender,
    station: Station,
    layout: Layout,
    maps: Vec<Message>,
    last_map: Option<Duration>,
    failures: u64,
    signing: Option<Signing>,
}

/// The ticket the broadcast is signed with, and what it last signed.
#[derive(Debug)]
struct Signing {
    ticket: Credential,
    /// The last generation time (`Time64`).
    last_us: u64,
    /// Wall-clock µs of the last SPATEM that carried the whole ticket.
    last_certificate_us: Option<u64>,
}

/// The whole ticket goes out at least this often (and on every MAPEM), µs.
const CERTIFICATE_EVERY_US: u64 = 1_000_000;

impl Signing {
    /// The generation time of the next message (the wall clock's, after
    /// the last), and how to name the signer in it.
    fn next(&mut self, kind: &str) -> (u64, Naming) {
        let wall = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0.0, |d| d.as_secs_f64());
        let g = v2x::security::time64(wall).max(self.last_us + 1);
        self.last_us = g;
        let due = self
            .last_certificate_us
            .is_none_or(|t| g.saturating_sub(t) >= CERTIFICATE_EVERY_US);
        if kind == "MAPEM" {
            return (g, Naming::Certificate);
        }
        if due {
            self.last_certificate_us = Some(g);
            (g, Naming::Certificate)
        } else {
            (g, Naming::Digest)
        }
    }
}

/// Refused unless `ticket` may speak as the broadcast does: its station,
/// every intersection of the course, SPATEM and MAPEM, valid now.
fn check_ticket(ticket: &Credential, layout: &Layout, now_s: f64) -> Result<()> {
    let t = ticket.facts();
    let (station, intersections) = t.speaks_for().ok_or_else(|| {
        anyhow!(
            "--v2x-ticket: {} names no station (not a lot ticket: `station keys ticket` makes one)",
            t.name
        )
    })?;
    if station != layout.station_id {
        bail!("--v2x-ticket: the ticket speaks as station {station}, the broadcast as {} (--v2x-station-id)", layout.station_id);
    }
    for (id, name, _) in &layout.intersections {
        if !intersections.contains(id) {
            bail!(
                "--v2x-ticket: the ticket does not cover intersection {id} ({name}) of the course"
            );
        }
    }
    for (psid, kind) in [
        (v2x::security::PSID_SPATEM, "SPATEM"),
        (v2x::security::PSID_MAPEM, "MAPEM"),
    ] {
        if !t.psids.contains(&psid) {
            bail!("--v2x-ticket: the ticket may not sign a {kind} (PSID {psid})");
        }
    }
    if !t.valid_at(now_s) {
        bail!(
            "--v2x-ticket: the ticket is valid {} to {}, not now ({}): `station keys ticket` renews it",
            v2x::time::utc(t.start_s),
            v2x::time::utc(t.end_s),
            v2x::time::utc(now_s)
        );
    }
    Ok(())
}

fn describe(station: &Station, group: SocketAddrV4, maps: usize) -> String {
    format!(
        "station {} at {:.6}, {:.6}: SPATEM and {maps} MAPEM to {group}",
        station.station_id, station.position.lat_deg, station.position.lon_deg
    )
}

impl Broadcast {
    /// The broadcaster `--v2x` asks for: the course's layout and maps are
    /// made (and refused with a reason) before anything is sent.
    pub fn start(
        course_arg: &str,
        group: SocketAddrV4,
        interface: Option<Ipv4Addr>,
        station_id: u32,
        ticket: Option<Credential>,
    ) -> Result<Self> {
        let (course, route) = ros_glue::node::course(course_arg)?;
        let layout = Layout::of(&course, station_id);
        let maps = v2x::mapem::from_course(&course, &route, &layout, 1)
            .map_err(|e| anyhow!("--v2x: the course {:?} as a MAPEM: {e}", course.name))?
            .into_iter()
            .map(|m| Message::Mapem(Box::new(m)))
            .collect::<Vec<_>>();
        let station = Station {
            station_id,
            position: course
                .intersections
                .first()
                .and_then(|x| x.approaches.first())
                .map_or(course.origin_deg, |a| a.stop_deg),
        };
        let interface = interface.unwrap_or_else(v2x::net::default_interface);
        let sender = v2x::net::Sender::new(group, interface).with_context(|| {
            format!("--v2x {group}: opening the multicast socket on {interface}")
        })?;
        // A course too large for a datagram is found now, not at the first send.
        for m in &maps {
            wire::packet(m, &station, 0.0).map_err(|e| anyhow!("--v2x: {e}"))?;
        }
        let now_s = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0.0, |d| d.as_secs_f64());
        if let Some(t) = &ticket {
            check_ticket(t, &layout, now_s)?;
            tracing::info!(ticket = %t.facts().summary(), "the broadcast is secured (IEEE 1609.2)");
        } else {
            tracing::warn!("the broadcast is not secured (no --v2x-ticket): a car that holds the lot's root takes none of it");
        }
        tracing::info!(broadcast = %describe(&station, group, maps.len()), "V2X broadcast");
        Ok(Self {
            sender,
            station,
            layout,
            maps,
            last_map: None,
            failures: 0,
            signing: ticket.map(|ticket| Signing {
                ticket,
                last_us: 0,
                last_certificate_us: None,
            }),
        })
    }

    fn send(&mut self, msg: &Message, at_s: f64) {
        let sent = match &mut self.signing {
            Some(s) => {
                let (g, naming) = s.next(msg.kind());
                wire::secured(msg, &self.station, at_s, g, &s.ticket, naming)
            }
            None => wire::packet(msg, &self.station, at_s),
        }
        .map_err(|e| e.to_string())
        .and_then(|d| self.sender.send(&d).map_err(|e| e.to_string()));
        if let Err(why) = sent {
            self.failures += 1;
            if self.failures.is_power_of_two() {
                tracing::warn!(%why, times = self.failures, kind = msg.kind(), "could not broadcast");
            }
        }
    }

    /// The SPATEM of `spat` (the light at `at_s` on the RSU's clock), and
    /// the maps when they are due at controller time `now`.
    pub fn tick(&mut self, spat: &crate::Spat, at_s: f64, now: Duration) {
        match v2x::spatem::from_snapshot(&spat.v2x(), at_s, &self.layout) {
            Ok(m) => self.send(&Message::Spatem(Box::new(m)), at_s),
            Err(e) => {
                self.failures += 1;
                if self.failures.is_power_of_two() {
                    tracing::warn!(why = %e, "no SPATEM");
                }
            }
        }
        if self
            .last_map
            .is_none_or(|t| now.saturating_sub(t) >= MAP_EVERY || now < t)
        {
            self.last_map = Some(now);
            for m in self.maps.clone() {
                self.send(&m, at_s);
            }
        }
    }
}
