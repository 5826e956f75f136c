//! The standard's broadcast end to end: the rsu's SPATEM and MAPEM,
//! secured as IEEE 1609.2, on a multicast group on loopback, cars driven
//! by it alone, and an attacker on the same group.

use std::net::Ipv4Addr;
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use system_tests::{bin, free_port, Child};
use vehicle::plant::RunSummary;

use crate::ros::{quiet, ros_env, serial};

/// A group of its own for a test (its port is free for TCP too).
fn group(port: u16) -> std::net::SocketAddrV4 {
    std::net::SocketAddrV4::new(Ipv4Addr::new(239, 23, 0, 1), port)
}

/// What the attacker sent, by kind.
#[derive(Debug, Default)]
struct Sent {
    forged: u64,
    replayed: u64,
    stale: u64,
    unsigned: u64,
    rogue: u64,
    expired: u64,
    no_psid: u64,
    future: u64,
    flood: u64,
}

/// The lot's PKI for a test in `dir`: a root, and the RSU's ticket
/// (station 1, the lot's one intersection); the ticket's digest.
fn lot_pki(dir: &std::path::Path) -> [u8; 8] {
    let _ = std::fs::remove_dir_all(dir);
    let now = vehicle::node::car::wall_now_s();
    rsu::auth::pki::make_root(dir, "lot-root.test", now - 3.0 * 86_400.0, 24 * 7).expect("root");
    let subject = v2x::security::Subject {
        station_id: 1,
        intersections: vec![1],
        psids: vec![v2x::security::PSID_SPATEM, v2x::security::PSID_MAPEM],
    };
    rsu::auth::pki::issue_ticket(dir, &subject, now - 60.0, 2)
        .expect("ticket")
        .facts()
        .id
}

/// Tickets the lot's root in `dir` issued that must not be believed: one
/// that ran out a day ago, one without PSID 137; and the RSU's own ticket.
fn other_tickets(dir: &std::path::Path) -> [v2x::security::Credential; 3] {
    use rsu::auth::pki;
    let root =
        pki::load_credential(&dir.join(pki::ROOT_CERT), &dir.join(pki::ROOT_KEY)).expect("root");
    let genuine = pki::load_credential(&dir.join(pki::TICKET_CERT), &dir.join(pki::TICKET_KEY))
        .expect("ticket");
    let now = vehicle::node::car::wall_now_s();
    let key = |b| v2x::security::key_from_bytes(&[b; 32]).expect("key");
    let subject = |psids: Vec<u64>| v2x::security::Subject {
        station_id: 1,
        intersections: vec![1],
        psids,
    };
    let expired = root
        .issue(&subject(vec![137]), key(70), now - 2.0 * 86_400.0, 1)
        .expect("expired");
    let no_psid = root
        .issue(&subject(vec![138]), key(71), now - 60.0, 2)
        .expect("no 137");
    [expired, no_psid, genuine]
}

/// A rogue RSU's ticket: its own root, the lot's station and intersection.
fn rogue_ticket() -> v2x::security::Credential {
    let now = vehicle::node::car::wall_now_s();
    let key = |b| v2x::security::key_from_bytes(&[b; 32]).expect("key");
    let root = v2x::security::Credential::root("lot-root.test", key(66), now - 60.0, 24)
        .expect("rogue root");
    let subject = v2x::security::Subject {
        station_id: 1,
        intersections: vec![1],
        psids: vec![v2x::security::PSID_SPATEM],
    };
    root.issue(&subject, key(67), now - 60.0, 2)
        .expect("rogue ticket")
}

/// An all-green SPATEM for the lot, unsigned, stamped as `like` is.
fn all_green(like: &v2x::spatem::Reading) -> Vec<u8> {
    let course = waypoints::builtin::campus_lot();
    let layout = v2x::spatem::Layout::of(&course, 1);
    let snapshot = v2x::spatem::Snapshot {
        phase_count: 9,
        manual: false,
        plan_pending: false,
        cycle_s: Some(60.0),
        groups: layout
            .groups
            .iter()
            .map(|name| v2x::spatem::GroupLight {
                name: name.clone(),
                state: v2x::spatem::LightState::Green,
                time_left_s: Some(30.0),
                next_state: Some(v2x::spatem::LightState::Red),
                next_duration_s: Some(30.0),
            })
            .collect(),
    };
    let m = v2x::spatem::from_snapshot(&snapshot, like.stamp_s, &layout).expect("spatem");
    let station = v2x::Station {
        station_id: 1,
        position: course.origin_deg,
    };
    v2x::wire::packet(&v2x::Message::Spatem(Box::new(m)), &station, like.stamp_s).expect("packet")
}

/// On the group until `stop`: for every fifth genuine SPATEM (the RSU's:
/// not one this attacker sent), one forged (a byte of the message changed
/// under its signature), the same one again (a replay), one heard more
/// than 2.5 s before (stale: its generation time is the wall clock's), an
/// unsecured all-green one, one all-green from a rogue RSU with a root
/// of its own, one signed by an expired ticket of the lot's root, one by
/// its ticket without PSID 137, and one signed with the RSU's own ticket
/// (a stolen key, or a clock gone wrong) generated 5 s in the future.
fn attack(group: std::net::SocketAddrV4, keys: &std::path::Path, stop: &AtomicBool) -> Sent {
    let lo = Ipv4Addr::LOCALHOST;
    let rx = v2x::net::Receiver::join(group, lo).expect("join");
    let tx = v2x::net::Sender::new(group, lo).expect("sender");
    let rogue = rogue_ticket();
    let [expired, no_psid, genuine_key] = other_tickets(keys);
    let mut history: std::collections::VecDeque<(std::time::Instant, Vec<u8>)> =
        std::collections::VecDeque::new();
    let mut sent = Sent::default();
    let mut buf = vec![0u8; 2048];
    let mut genuine = 0u64;
    let mut own = std::collections::HashSet::new();
    while !stop.load(Ordering::Relaxed) {
        let Ok(Some(n)) = rx.recv(&mut buf, Duration::from_millis(100)) else {
            continue;
        };
        let d = buf[..n].to_vec();
        if own.contains(&d) {
            continue;
        }
        let Ok(r) = v2x::wire::open(&d) else { continue };
        let (v2x::Message::Spatem(m), Some(_)) = (&r.message, &r.security) else {
            continue;
        };
        let Ok(reading) = v2x::spatem::read(m, 0.0) else {
            continue;
        };
        genuine += 1;
        history.push_back((std::time::Instant::now(), d.clone()));
        // Its echo (the replay below) is not news either.
        own.insert(d.clone());
        if !genuine.is_multiple_of(5) {
            continue;
        }
        let mut old = None;
        while history
            .front()
            .is_some_and(|(t, _)| t.elapsed() > Duration::from_millis(2_500))
        {
            old = history.pop_front().map(|(_, d)| d);
        }
        let mut send = |b: &[u8]| {
            own.insert(b.to_vec());
            tx.send(b).expect("send");
        };
        send(&flip_in_message(&d, &r.packet));
        sent.forged += 1;
        send(&d);
        sent.replayed += 1;
        if let Some(old) = old {
            send(&old);
            sent.stale += 1;
        }
        let green = all_green(&reading);
        send(&green);
        sent.unsigned += 1;
        let g = v2x::security::time64(vehicle::node::car::wall_now_s());
        let naming = v2x::security::seal::Naming::Certificate;
        let seal = |t: &v2x::security::Credential, g: u64| {
            v2x::security::seal::seal(&green, 137, g, t, naming).expect("sealed")
        };
        send(&seal(&rogue, g));
        sent.rogue += 1;
        send(&seal(&expired, g));
        sent.expired += 1;
        send(&seal(&no_psid, g));
        sent.no_psid += 1;
        send(&seal(&genuine_key, g + 5_000_000));
        sent.future += 1;
    }
    sent
}

/// `datagram` with a bit of its message (`packet`'s last byte) flipped.
fn flip_in_message(datagram: &[u8], packet: &[u8]) -> Vec<u8> {
    let mut d = datagram.to_vec();
    let tail = &packet[4..];
    if let Some(at) = d.windows(tail.len()).position(|w| w == tail) {
        d[at + tail.len() - 1] ^= 0x40;
    }
    d
}

/// 2,000 datagrams a second until `stop`, each all-green, generated now,
/// named by the lot ticket's digest `lot` but signed by another key: each
/// passes every cheap check and costs a car a signature check.
fn flood(group: std::net::SocketAddrV4, lot: [u8; 8], stop: &AtomicBool) -> u64 {
    let tx = v2x::net::Sender::new(group, Ipv4Addr::LOCALHOST).expect("sender");
    let rogue = rogue_ticket();
    let like = v2x::spatem::Reading {
        station_id: 1,
        stamp_s: vehicle::node::car::wall_now_s(),
        intersections: vec![],
    };
    let green = all_green(&like);
    let mut sent = 0u64;
    let start = std::time::Instant::now();
    while !stop.load(Ordering::Relaxed) {
        let g = v2x::security::time64(vehicle::node::car::wall_now_s());
        let naming = v2x::security::seal::Naming::Digest;
        let mut d = v2x::security::seal::seal(&green, 137, g, &rogue, naming).expect("sealed");
        let id = rogue.facts().id;
        if let Some(at) = d.windows(8).position(|w| w == id) {
            d[at..at + 8].copy_from_slice(&lot);
        }
        let _ = tx.send(&d);
        sent += 1;
        // Paced to 2,000 a second.
        let due = start + Duration::from_micros(sent * 500);
        if let Some(wait) = due.checked_duration_since(std::time::Instant::now()) {
            std::thread::sleep(wait);
        }
    }
    sent
}

/// Two glide cars hear the light only from the secured broadcast (no
/// `/spat` subscriber), at ×5, while an attacker on the group forges,
/// replays, resends old messages, sends an unsecured all-green light, a
/// rogue RSU's, an expired ticket's, a ticket's without PSID 137 and a
/// future-dated one, and floods the group with 2,000 forgeries a second that
/// pass every cheap check: both finish their laps with no red crossing
/// (the simulator judges by its own light), drive as they do unattacked
/// (at most the one stop car2 makes anyway), and each kind of refusal is
/// counted.
#[test]
fn cars_driven_by_the_secured_broadcast_finish_with_no_red_crossing_under_attack() {
    let _serial = serial();
    let port = free_port();
    let g = group(port);
    let keys = std::env::temp_dir().join(format!("v2x-pki-{port}"));
    let lot = lot_pki(&keys);
    let sim = Child::spawn(
        ros_env(&mut Command::new(bin("sim")), port)
            .args(["--embedded-master", "--speed-factor", "5"])
            .args(["--cars", "car1:northbound,car2:southbound"])
            .stdout(Stdio::piped())
            .stderr(Stdio::null()),
    );
    std::thread::sleep(Duration::from_millis(800));
    let _rsu = quiet(
        ros_env(&mut Command::new(bin("rsu")), port)
            .args(["--sim-time", "--epoch-s", "1", "--v2x", &g.to_string()])
            .arg("--v2x-ticket")
            .arg(keys.join(rsu::auth::pki::TICKET_CERT)),
    );
    let cars: Vec<Child> = [("car1", "northbound"), ("car2", "southbound")]
        .iter()
        .map(|(name, lane)| {
            Child::spawn(
                ros_env(&mut Command::new(bin("vehicle")), port)
                    .args(["--sim-time", "--name", name, "--lane", lane])
                    .args(["--spat-source", &format!("v2x:{g}"), "--v2x-root"])
                    .arg(keys.join(rsu::auth::pki::ROOT_CERT))
                    .arg("--v2x-replay-state")
                    .arg(keys.join(format!("replay-{name}.txt")))
                    .stdout(Stdio::null())
                    .stderr(Stdio::piped()),
            )
        })
        .collect();
    let stop = Arc::new(AtomicBool::new(false));
    let attacker = {
        let (stop, keys) = (Arc::clone(&stop), keys.clone());
        std::thread::spawn(move || attack(g, &keys, &stop))
    };
    let flooder = {
        let stop = Arc::clone(&stop);
        std::thread::spawn(move || flood(g, lot, &stop))
    };
    let out = sim
        .wait_timeout(Duration::from_secs(180))
        .expect("the sim ends within 180 s");
    stop.store(true, Ordering::Relaxed);
    let mut sent = attacker.join().expect("the attacker's thread");
    sent.flood = flooder.join().expect("the flood's thread");
    let summary: RunSummary = serde_json::from_slice(&out.stdout).expect("the sim's summary");
    let logs: Vec<String> = cars
        .into_iter()
        .map(|c| String::from_utf8_lossy(&c.kill_and_output().stderr).into_owned())
        .collect();
    for car in &summary.cars {
        assert!(car.finished, "{car:?}\n{}", logs.join("\n"));
        assert_eq!(car.red_light_violations, 0, "{car:?}\n{}", logs.join("\n"));
        assert!(car.stops <= 1, "{car:?}");
    }
    assert!(sent.forged > 20 && sent.stale > 10, "{sent:?}");
    assert!(sent.flood > 2_000 * 10, "{sent:?}");
    for (why, n) in [
        ("signature does not verify", sent.forged + sent.flood),
        ("generation time not after the signer's last", sent.replayed),
        ("generated too long ago", sent.stale),
        ("not secured", sent.unsigned),
        ("a certificate not issued by its root", sent.rogue),
        ("a ticket not valid at the generation time", sent.expired),
        ("a ticket without the PSID", sent.no_psid),
        ("generated in the future", sent.future),
    ] {
        for log in &logs {
            assert!(
                log.contains(&format!("why={why}")) || log.contains(&format!("why=\"{why}\"")),
                "{n} sent, no {why:?} refusal counted:\n{log}"
            );
        }
    }
    let _ = std::fs::remove_dir_all(&keys);
}

/// Whether tshark is here; with `TSHARK_TESTS=require` (CI) it must be.
fn tshark_here() -> bool {
    let ok = Command::new("tshark")
        .arg("-v")
        .output()
        .is_ok_and(|o| o.status.success());
    assert!(
        ok || std::env::var("TSHARK_TESTS").as_deref() != Ok("require"),
        "TSHARK_TESTS=require but tshark is not installed (apt-get install tshark)"
    );
    if !ok {
        eprintln!("tshark is not installed: skipped");
    }
    ok
}

fn tshark(file: &std::path::Path, args: &[&str]) -> String {
    let out = Command::new("tshark")
        .arg("-r")
        .arg(file)
        .args(args)
        .output()
        .expect("tshark runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// A running rsu's broadcast, captured by `station v2x capture` and read
/// by Wireshark's dissectors (`tshark -V`): SPATEM and MAPEM found, no
/// malformed packet, and each SPATEM's states and end times are the
/// light's at the instant it says it was made (the test's own controller
/// with the rsu's plan and epoch). `station v2x decode` reads it too.
#[test]
fn a_running_rsus_capture_reads_in_tshark_as_the_light_was() {
    if !tshark_here() {
        return;
    }
    let _serial = serial();
    let port = free_port();
    let g = group(port);
    let keys = std::env::temp_dir().join(format!("v2x-capture-pki-{port}"));
    let ticket = lot_pki(&keys);
    let root = keys.join(rsu::auth::pki::ROOT_CERT);
    let epoch_s = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .expect("clock")
        .as_secs_f64()
        .floor();
    let _rsu = quiet(
        ros_env(&mut Command::new(bin("rsu")), port)
            .args(["--embedded-master", "--epoch-s", &epoch_s.to_string()])
            .args(["--mode", "crosswalk", "--green-s", "4", "--red-s", "2"])
            .args(["--v2x", &g.to_string(), "--v2x-ticket"])
            .arg(keys.join(rsu::auth::pki::TICKET_CERT)),
    );
    let pcap = std::env::temp_dir().join(format!("v2x-capture-{port}.pcap"));
    let cap = ros_env(&mut Command::new(bin("station")), port)
        .args([
            "v2x",
            "capture",
            "--listen",
            &g.to_string(),
            "--seconds",
            "4",
            "--out",
        ])
        .arg(&pcap)
        .arg("--root")
        .arg(&root)
        .output()
        .expect("station v2x capture");
    let said = String::from_utf8_lossy(&cap.stdout);
    assert!(
        cap.status.success(),
        "{said}{}",
        String::from_utf8_lossy(&cap.stderr)
    );
    assert!(said.contains("0 unreadable"), "{said}");
    assert!(
        said.contains("against the root: verified") && !said.contains("refused"),
        "{said}"
    );
    let text = tshark(&pcap, &["-V"]);
    let frames = text.matches("[Protocols in frame: ").count();
    assert_eq!(
        text.matches("[Protocols in frame: eth:ethertype:gnw:ieee1609dot2:btpb:its]")
            .count(),
        frames,
        "every frame secured GeoNetworking, IEEE 1609.2, BTP-B, ITS"
    );
    check_security_fields(&pcap, ticket, epoch_s);
    assert!(
        !text.contains("Malformed") && !text.contains("Expert Info (Error"),
        "{text}"
    );
    let spatems = text.matches("messageID: spatem (4)").count();
    assert!(spatems >= 30, "{spatems} SPATEMs in 4 s\n{said}");
    assert!(text.matches("messageID: mapem (5)").count() >= 3, "{said}");
    check_against_the_light(&pcap, epoch_s);
    station_decodes(&pcap, &root);
    let _ = std::fs::remove_file(&pcap);
    let _ = std::fs::remove_dir_all(&keys);
}

/// `station v2x decode --root` reads the capture, field by field, every
/// frame verified against the lot's root.
fn station_decodes(pcap: &std::path::Path, root: &std::path::Path) {
    let decoded = Command::new(bin("station"))
        .args(["v2x", "decode"])
        .arg(pcap)
        .arg("--root")
        .arg(root)
        .output()
        .expect("station v2x decode");
    let decoded = String::from_utf8_lossy(&decoded.stdout);
    assert!(
        decoded.contains("SPATEM: GeoNetworking single-hop broadcast"),
        "{decoded}"
    );
    assert!(
        decoded.contains("lane 1 \"northbound in\": ingress"),
        "{decoded}"
    );
    assert!(decoded.contains(", 0 unreadable"), "{decoded}");
    assert!(
        decoded.contains("verdict: verified: signed by") && !decoded.contains("verdict: refused"),
        "{decoded}"
    );
}

/// Each frame's security as Wireshark's IEEE 1609.2 dissector reads it:
/// the SPATEM's PSID 137 and the MAPEM's 138 (the header's, first), a
/// generation time within the capture, and the signer the ticket (its
/// digest, or the whole certificate at least once a second and on every
/// MAPEM).
fn check_security_fields(pcap: &std::path::Path, ticket: [u8; 8], epoch_s: f64) {
    let rows = tshark(
        pcap,
        &[
            "-T",
            "fields",
            "-E",
            "occurrence=f",
            "-e",
            "its.messageID",
            "-e",
            "ieee1609dot2.psid",
            "-e",
            "ieee1609dot2.generationTime",
            "-e",
            "ieee1609dot2.signer",
            "-e",
            "ieee1609dot2.digest",
            "-e",
            "frame.time_epoch",
        ],
    );
    let (start, end) = (
        v2x::security::time64(epoch_s - 1.0),
        v2x::security::time64(epoch_s + 60.0),
    );
    let mut last_certificate = None;
    for row in rows.lines() {
        let f: Vec<&str> = row.split('\t').collect();
        let psid = if f[0] == "4" { "137" } else { "138" };
        assert_eq!(f[1], psid, "{row}");
        let g: u64 = f[2].parse().expect("generationTime");
        assert!(start < g && g < end, "{row}");
        let at: f64 = f[5].parse().expect("frame time");
        if f[3] == "1" {
            last_certificate = Some(at);
        } else {
            assert_eq!(f[3], "0", "digest or certificate: {row}");
            assert_eq!(f[4].replace(':', ""), v2x::security::hex(&ticket), "{row}");
            assert_eq!(f[0], "4", "a MAPEM carries the certificate: {row}");
            let since = at - last_certificate.expect("the certificate first");
            assert!(since < 1.2, "{since} s without the certificate: {row}");
        }
    }
}

/// Each SPATEM of `pcap` as tshark reads it against the light the rsu ran
/// (crosswalk, 4 s green, 2 s red, from `epoch_s`).
fn check_against_the_light(pcap: &std::path::Path, epoch_s: f64) {
    let plan = rsu::SignalPlan::fixed(
        &["northbound", "southbound"],
        rsu::Mode::Crosswalk,
        4.0,
        2.0,
    )
    .expect("plan");
    let mut controller = rsu::Controller::new(plan, Duration::ZERO);
    let rows = tshark(
        pcap,
        &[
            "-Y",
            "dsrc.moy",
            "-T",
            "fields",
            "-E",
            "occurrence=a",
            "-E",
            "aggregator=,",
        ]
        .into_iter()
        .chain([
            "-e",
            "dsrc.moy",
            "-e",
            "dsrc.timeStamp",
            "-e",
            "dsrc.movementName",
        ])
        .chain([
            "-e",
            "dsrc.eventState",
            "-e",
            "dsrc.minEndTime",
            "-e",
            "dsrc.maxEndTime",
        ])
        .collect::<Vec<_>>(),
    );
    let mut checked = 0;
    for row in rows.lines() {
        let f: Vec<Vec<f64>> = row
            .split('\t')
            .map(|c| c.split(',').filter_map(|v| v.parse().ok()).collect())
            .collect();
        let names: Vec<&str> = row.split('\t').nth(2).unwrap_or("").split(',').collect();
        // The state's own DSecond is the last timeStamp (the first is the
        // SPAT's minute of the year).
        let (Some(moy), Some(ms)) = (f[0].first(), f[1].last()) else {
            panic!("no time stamp: {row}");
        };
        let at = v2x::time::instant(*moy as u32, *ms as u16, epoch_s).expect("a time");
        // The stamp is cut to the millisecond: the light was as it says at
        // some instant of [at, at + 1 ms).
        let mut matches = |t: f64| {
            let spat = controller.snapshot(Duration::from_secs_f64((t - epoch_s).max(0.0)));
            names.iter().enumerate().all(|(i, name)| {
                let g = spat.group(name).expect("group");
                let end = ((t + g.time_left.expect("timed").as_secs_f64()) % 3600.0) * 10.0;
                f[3][3 * i] as u8 == v2x::spatem::event_state(spat.v2x().groups[i].state) as u8
                    && f[4][3 * i] <= end + 0.01
                    && end <= f[5][3 * i] + 0.01
            })
        };
        assert!(matches(at) || matches(at + 0.000_999), "at {at}: {row}");
        checked += 1;
    }
    assert!(checked >= 30, "{checked} SPATEMs checked");
}
