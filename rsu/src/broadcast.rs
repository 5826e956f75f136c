//! The standard's broadcast beside `/spat` (`rsu --v2x GROUP:PORT`): a
//! SPATEM whenever `/spat` goes out (10 Hz and at every phase boundary),
//! the course's MAPEMs once a second, each in a GeoNetworking single-hop
//! broadcast over UDP multicast, sealed with `--spat-key`'s key when the
//! RSU signs ([`v2x::wire`]).

use std::net::{Ipv4Addr, SocketAddrV4};
use std::time::Duration;

use anyhow::{anyhow, Context, Result};
use v2x::spatem::Layout;
use v2x::{wire, Message, Station};

use crate::auth::Signer;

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
        tracing::info!(broadcast = %describe(&station, group, maps.len()), "V2X broadcast");
        Ok(Self {
            sender,
            station,
            layout,
            maps,
            last_map: None,
            failures: 0,
        })
    }

    fn send(&mut self, msg: &Message, at_s: f64, signer: Option<&mut Signer>) {
        let sent = wire::packet(msg, &self.station, at_s)
            .map_err(|e| e.to_string())
            .map(|p| match signer {
                Some(s) => {
                    let (id, seq) = (s.key_id_bytes(), s.next_seq());
                    wire::seal(p, id, seq, at_s, |b| s.sign(b))
                }
                None => p,
            })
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
    pub fn tick(
        &mut self,
        spat: &crate::Spat,
        at_s: f64,
        now: Duration,
        mut signer: Option<&mut Signer>,
    ) {
        match v2x::spatem::from_snapshot(&spat.v2x(), at_s, &self.layout) {
            Ok(m) => self.send(&Message::Spatem(Box::new(m)), at_s, signer.as_deref_mut()),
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
                self.send(&m, at_s, signer.as_deref_mut());
            }
        }
    }
}
