//! The lot's broadcast for the tests: snapshots from the real controller.
// Each test file uses its own part of this.
#![allow(dead_code)]

use std::time::Duration;

use rsu::{Controller, Mode, SignalPlan};
use v2x::security::seal::{seal, Naming};
use v2x::security::{Credential, Subject};
use v2x::spatem::Layout;
use v2x::{wire, Message, Station};

/// 2026-12-18 14:42:07.25 UTC: the controller's time 0 on the RSU's clock.
pub const AT: f64 = 1_797_604_927.25;

pub struct Lot {
    pub course: waypoints::Course,
    pub route: waypoints::Route,
    pub layout: Layout,
    pub station: Station,
    pub controller: Controller,
    /// The lot's root, and the RSU's ticket (station 1, intersection 1,
    /// SPATEM and MAPEM, valid a day from an hour before `AT`).
    pub root: Credential,
    pub ticket: Credential,
    /// The last generation time signed (Time64).
    pub generated_us: u64,
}

/// A P-256 key of the tests (never random: the tests are repeatable).
pub fn key(seed: u8) -> p256::ecdsa::SigningKey {
    v2x::security::key_from_bytes(&[seed; 32]).expect("a key")
}

/// A root named `name` of key `seed`, valid a year from a day before `AT`.
pub fn root(name: &str, seed: u8) -> Credential {
    Credential::root(name, key(seed), AT - 86_400.0, 24 * 365).expect("root")
}

/// A ticket of `root` for station 1, intersection 1, under `psids`.
pub fn ticket(root: &Credential, seed: u8, psids: &[u64], start_s: f64, hours: u16) -> Credential {
    let subject = Subject {
        station_id: 1,
        intersections: vec![1],
        psids: psids.to_vec(),
    };
    root.issue(&subject, key(seed), start_s, hours)
        .expect("ticket")
}

impl Lot {
    pub fn new(mode: Mode, green_s: f64, red_s: f64) -> Self {
        let course = waypoints::builtin::campus_lot();
        let route = waypoints::Route::new(&course).expect("route");
        let layout = Layout::of(&course, 1);
        let names: Vec<&str> = layout.groups.iter().map(String::as_str).collect();
        let plan = SignalPlan::fixed(&names, mode, green_s, red_s).expect("plan");
        let root = root("lot-root.test", 1);
        let ticket = ticket(&root, 2, &[137, 138], AT - 3600.0, 24);
        Self {
            station: Station {
                station_id: 1,
                position: course.origin_deg,
            },
            course,
            route,
            layout,
            controller: Controller::new(plan, Duration::ZERO),
            root,
            ticket,
            generated_us: 0,
        }
    }

    pub fn spat(&mut self, t: f64) -> rsu::Spat {
        self.controller.snapshot(Duration::from_secs_f64(t))
    }

    /// The SPATEM at controller time `t`, and the packet that carries it.
    pub fn spatem(&mut self, t: f64) -> (Message, Vec<u8>) {
        let spat = self.spat(t);
        let m = v2x::spatem::from_snapshot(&spat.v2x(), AT + t, &self.layout).expect("spatem");
        let m = Message::Spatem(Box::new(m));
        let p = wire::packet(&m, &self.station, AT + t).expect("packet");
        (m, p)
    }

    pub fn mapems(&self) -> Vec<(Message, Vec<u8>)> {
        v2x::mapem::from_course(&self.course, &self.route, &self.layout, 1)
            .expect("mapem")
            .into_iter()
            .map(|m| {
                let m = Message::Mapem(Box::new(m));
                let p = wire::packet(&m, &self.station, AT).expect("packet");
                (m, p)
            })
            .collect()
    }

    /// `packet` (of a message of `kind`) secured with the ticket, generated
    /// at `stamp_s`, the signer named as `naming` says.
    pub fn seal(&mut self, packet: &[u8], kind: &str, stamp_s: f64, naming: Naming) -> Vec<u8> {
        let g = v2x::security::time64(stamp_s).max(self.generated_us + 1);
        self.generated_us = g;
        let psid = v2x::security::psid_of(kind).expect("a PSID");
        seal(packet, psid, g, &self.ticket, naming).expect("sealed")
    }
}
