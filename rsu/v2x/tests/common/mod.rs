//! The lot's broadcast for the tests: snapshots from the real controller.
// Each test file uses its own part of this.
#![allow(dead_code)]

use std::time::Duration;

use rsu::{Controller, Mode, SignalPlan};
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
    pub signer: rsu::auth::Signer,
    pub key: ed25519_dalek::SigningKey,
}

impl Lot {
    pub fn new(mode: Mode, green_s: f64, red_s: f64) -> Self {
        let course = waypoints::builtin::campus_lot();
        let route = waypoints::Route::new(&course).expect("route");
        let layout = Layout::of(&course, 1);
        let names: Vec<&str> = layout.groups.iter().map(String::as_str).collect();
        let plan = SignalPlan::fixed(&names, mode, green_s, red_s).expect("plan");
        let key = ed25519_dalek::SigningKey::from_bytes(&[5; 32]);
        Self {
            station: Station {
                station_id: 1,
                position: course.origin_deg,
            },
            course,
            route,
            layout,
            controller: Controller::new(plan, Duration::ZERO),
            signer: rsu::auth::Signer::new(key.clone(), 1),
            key,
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

    pub fn seal(&mut self, packet: Vec<u8>, stamp_s: f64) -> Vec<u8> {
        let (id, seq) = (self.signer.key_id_bytes(), self.signer.next_seq());
        let signer = &self.signer;
        wire::seal(packet, id, seq, stamp_s, |b| signer.sign(b))
    }
}
