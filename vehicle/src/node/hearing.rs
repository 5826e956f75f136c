//! How a car hears the light, and what it believes of it: `/spat` checked
//! with the lot's SPaT key (ed25519, [`rsu::auth`]), or the RSU's SPATEM
//! broadcast checked as IEEE 1609.2 secured packets against the lot's
//! root ([`v2x::security`]), the replay state kept in a file across the
//! car's restarts.

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use anyhow::{anyhow, bail, Context as _, Result};
use ros_glue::msg::intersection_msgs;

use super::car_args::{wall_now_s, Args, SpatSource};
use crate::onboard::Onboard;

/// Without a SPaT for this long (wall time), the subscription starts again.
const SPAT_QUIET: std::time::Duration = std::time::Duration::from_secs(1);

/// The SPaT this car accepts: without a key, every message that is news
/// (stamped within [`rsu::auth::timely`]'s window of this car's clock);
/// with one, only what also verifies.
#[derive(Debug)]
pub(super) enum Gate {
    Open(rsu::auth::Counts),
    Verified(Box<rsu::auth::Verifier>),
    /// The broadcast, against the lot's root (`--v2x-root`), with the file
    /// its replay state is kept in.
    Trusted(Box<v2x::security::Trust>, PathBuf),
}

impl Gate {
    pub(super) fn new(a: &Args) -> Result<Self> {
        if let SpatSource::V2x(_) = a.spat_source {
            match &a.v2x_root {
                Some(root) => return trusted(a, root),
                None if a.spat_pubkey.is_some() => bail!(
                    "--spat-source v2x with --spat-pubkey: the broadcast is secured as IEEE 1609.2, checked with the lot's root certificate (--v2x-root lot-root.cert); --spat-pubkey checks /spat and the all-stop"
                ),
                None => {}
            }
        }
        match &a.spat_pubkey {
            None => Ok(Self::Open(rsu::auth::Counts::default())),
            Some(p) => {
                let key = rsu::auth::keyfile::load_public(p)
                    .map_err(|e| anyhow!("--spat-pubkey: {e}"))?;
                Ok(Self::Verified(Box::new(rsu::auth::Verifier::new(key))))
            }
        }
    }

    /// Whether to act on `msg`, arrived at `now_s`.
    fn admit(&mut self, msg: &intersection_msgs::Spat, now_s: f64) -> bool {
        let claim = rsu::auth::Claim {
            key_id: &msg.key_id,
            seq: msg.auth_seq,
            stamp_s: msg.header.stamp.seconds(),
            signature: &msg.signature,
        };
        self.admit_claim(&claim, &ros_glue::spat_unsigned_bytes(msg), now_s)
    }

    /// Whether to act on an unsecured broadcast packet stamped `stamp_s`
    /// (the SPATEM's own stamp), arrived at `now_s`: the open gate judges
    /// its stamp; a gate with a key refuses it as unsigned.
    fn admit_broadcast(&mut self, packet: &[u8], stamp_s: f64, now_s: f64) -> bool {
        let claim = rsu::auth::Claim {
            key_id: "",
            seq: 0,
            stamp_s,
            signature: &[],
        };
        self.admit_claim(&claim, packet, now_s)
    }

    /// The verdict on a message that claims `claim` over `unsigned`,
    /// counted; a refusal is logged the 1st, 2nd, 4th, 8th... time of its
    /// kind.
    fn admit_claim(&mut self, claim: &rsu::auth::Claim<'_>, unsigned: &[u8], now_s: f64) -> bool {
        let (verdict, counts) = match self {
            Self::Open(counts) => {
                let v = rsu::auth::timely(claim.stamp_s, now_s);
                counts.count(v);
                (v, *counts)
            }
            Self::Verified(v) => (v.check(claim, unsigned, now_s), v.counts()),
            // The broadcast's own gate takes no ed25519 claim.
            Self::Trusted(..) => (
                Err(rsu::auth::Rejection::UnknownKey),
                rsu::auth::Counts::default(),
            ),
        };
        match verdict {
            Ok(()) => true,
            Err(why) => {
                let n = counts.refused(why);
                if n.is_power_of_two() {
                    tracing::warn!(%why, times = n, seq = claim.seq, "SPaT refused");
                }
                false
            }
        }
    }

    /// For the status: "unauthenticated", or the counts; and how many refused.
    pub(super) fn status(&self) -> (String, u64) {
        match self {
            Self::Open(c) if c.refused_total() == 0 => ("unauthenticated".to_owned(), 0),
            Self::Open(c) => (
                format!("unauthenticated, {}", c.refusals()),
                c.refused_total(),
            ),
            Self::Verified(v) => (v.counts().to_string(), v.counts().refused_total()),
            Self::Trusted(t, _) => (format!("1609.2 {}", t.counts()), t.counts().refused_total()),
        }
    }
}

/// The broadcast's gate `--v2x-root` asks for, with the replay state of
/// the car's last run.
fn trusted(a: &Args, root: &Path) -> Result<Gate> {
    let coer = rsu::auth::pki::load_certificate(root).context("--v2x-root")?;
    let window = v2x::security::Freshness {
        max_age_s: rsu::auth::MAX_AGE_S,
        max_ahead_s: rsu::auth::MAX_AHEAD_S,
    };
    let mut trust = v2x::security::Trust::new(&coer, &[v2x::security::PSID_SPATEM], window)
        .map_err(|e| anyhow!("--v2x-root {}: {e}", root.display()))?;
    let file = a
        .v2x_replay_state
        .clone()
        .unwrap_or_else(|| replay_file(&a.name));
    trust.restore(&replay::load(&file)?);
    tracing::info!(root = %trust.root().summary(), replay_state = %file.display(), "the broadcast is checked as IEEE 1609.2");
    Ok(Gate::Trusted(Box::new(trust), file))
}

/// Where a car keeps its replay state unless told: `$ROS_HOME` (or
/// `~/.ros`), a file per car.
fn replay_file(name: &str) -> PathBuf {
    let home = std::env::var_os("ROS_HOME").map_or_else(
        || {
            std::env::var_os("HOME")
                .map_or_else(|| PathBuf::from("."), PathBuf::from)
                .join(".ros")
        },
        PathBuf::from,
    );
    home.join(format!("v2x-replay-{name}.txt"))
}

/// `/spat` through the gate into the onboard logic; re-subscribed after
/// [`SPAT_QUIET`] without one, so a link that dropped and came back is
/// reconnected (rosrust would not).
fn listen_to_spat(
    a: &Args,
    gate: &Arc<Mutex<Gate>>,
    onboard: &Arc<Mutex<Onboard>>,
) -> Result<ros_glue::node::Watched> {
    let (g, ob) = (Arc::clone(gate), Arc::clone(onboard));
    let (name, lane) = (a.name.clone(), a.lane.clone());
    ros_glue::node::subscribe_watched("/spat", 2, SPAT_QUIET, move |s: intersection_msgs::Spat| {
        let t = rosrust::now().seconds();
        let admitted = g.lock().is_ok_and(|mut g| g.admit(&s, t));
        if admitted {
            if let Ok(mut ob) = ob.lock() {
                ob.on_spat(crate::ros::heard(&s, t, (&name, &lane)));
            }
        }
    })
}

/// The broadcast's SPATEMs through the gate into the onboard logic, on a
/// thread of their own until ROS shuts down. A datagram that is not one
/// (a MAPEM, another sender's junk) is passed over, counted and logged
/// the 1st, 2nd, 4th... time.
pub(super) fn listen_to_broadcast(
    group: std::net::SocketAddrV4,
    interface: Option<std::net::Ipv4Addr>,
    gate: &Arc<Mutex<Gate>>,
    onboard: &Arc<Mutex<Onboard>>,
) -> Result<()> {
    let interface = interface.unwrap_or_else(v2x::net::default_interface);
    let rx = v2x::net::Receiver::join(group, interface)
        .map_err(|e| anyhow!("--spat-source v2x:{group}: joining on {interface}: {e}"))?;
    tracing::info!(%group, %interface, "hearing the SPATEM broadcast");
    let (g, ob) = (Arc::clone(gate), Arc::clone(onboard));
    std::thread::spawn(move || {
        let mut buf = vec![0u8; v2x::wire::MAX_DATAGRAM + 1];
        let mut unreadable = 0u64;
        while rosrust::is_ok() {
            let Ok(Some(n)) = rx.recv(&mut buf, std::time::Duration::from_millis(200)) else {
                continue;
            };
            let t = rosrust::now().seconds();
            let heard = hear(&g, &buf[..n], t);
            match heard {
                Ok(Some(reading)) => {
                    if let Ok(mut ob) = ob.lock() {
                        ob.on_spat(crate::onboard::HeardSpat::from_spatem(&reading, t));
                    }
                }
                Ok(None) => {}
                Err(why) => {
                    unreadable += 1;
                    if unreadable.is_power_of_two() {
                        tracing::warn!(%why, times = unreadable, "broadcast datagram not read");
                    }
                }
            }
        }
    });
    Ok(())
}

/// The SPATEM in a GeoNetworking packet, read at `now_s`; `None` for a
/// MAPEM.
fn spatem_reading(
    packet: &[u8],
    now_s: f64,
) -> Result<Option<v2x::spatem::Reading>, v2x::V2xError> {
    match v2x::wire::open(packet)?.message {
        v2x::Message::Spatem(m) => v2x::spatem::read(&m, now_s).map(Some),
        v2x::Message::Mapem(_) => Ok(None),
    }
}

/// A datagram through the gate: with the lot's root, as IEEE 1609.2
/// ([`trusted_hear`]); with an ed25519 key, its ROS-style claim is
/// refused (the broadcast is never signed so); without either, the
/// SPATEM's own stamp is judged. `None` for a MAPEM (read by people, not
/// cars) and for what the gate refuses.
fn hear(
    gate: &Mutex<Gate>,
    datagram: &[u8],
    now_s: f64,
) -> Result<Option<v2x::spatem::Reading>, v2x::V2xError> {
    let (packet, sealed) = v2x::wire::split(datagram)?;
    let Ok(mut g) = gate.lock() else {
        return Ok(None);
    };
    if let Gate::Trusted(trust, file) = &mut *g {
        return Ok(trusted_hear(trust, file, sealed.as_ref(), now_s));
    }
    if matches!(*g, Gate::Verified(_)) {
        // A key for /spat, and a broadcast that cannot carry its claim.
        g.admit_broadcast(&packet, f64::NAN, now_s);
        return Ok(None);
    }
    drop(g);
    let Some(reading) = spatem_reading(&packet, now_s)? else {
        return Ok(None);
    };
    let admitted = gate
        .lock()
        .is_ok_and(|mut g| g.admit_broadcast(&packet, reading.stamp_s, now_s));
    Ok(admitted.then_some(reading))
}

/// A secured datagram (or `None`: an unsecured one) judged by `trust` at
/// `now_s` (ROS time: the SPATEM's times are read on it; the security's
/// on the wall clock, as the RSU stamps them). Each refusal is logged
/// the 1st, 2nd, 4th... time of its kind; each accepted one moves the
/// replay state on `file`.
fn trusted_hear(
    trust: &mut v2x::security::Trust,
    file: &Path,
    sealed: Option<&v2x::security::Sealed>,
    now_s: f64,
) -> Option<v2x::spatem::Reading> {
    let verdict = match sealed {
        None => Err(trust.refuse_unsecured()),
        Some(s) => trust.admit(s, wall_now_s(), |p| {
            let r = v2x::wire::open(p)?;
            let (stations, ids) = r.speaks_as();
            match r.message {
                v2x::Message::Spatem(m) => Ok((v2x::spatem::read(&m, now_s)?, stations, ids)),
                v2x::Message::Mapem(_) => {
                    Err(v2x::V2xError::Content("a MAPEM under SPATEM's PSID".into()))
                }
            }
        }),
    };
    match verdict {
        Ok(Some(accepted)) => {
            if let Err(e) = replay::save(file, &trust.replay_state()) {
                tracing::warn!(error = %e, "the replay state could not be kept");
            }
            Some(accepted.message)
        }
        Ok(None) => None,
        Err(why) => {
            let n = trust.counts().refused(why);
            if n.is_power_of_two() {
                tracing::warn!(%why, times = n, "broadcast refused");
            }
            None
        }
    }
}

/// How the car hears the light, as `--spat-source` says: the `/spat`
/// subscription, or the broadcast's thread.
pub(super) enum Hearing {
    Ros(ros_glue::node::Watched),
    /// On its own thread until ROS shuts down.
    V2x,
}

impl Hearing {
    pub(super) fn start(
        a: &Args,
        gate: &Arc<Mutex<Gate>>,
        onboard: &Arc<Mutex<Onboard>>,
    ) -> Result<Self> {
        Ok(match a.spat_source {
            SpatSource::Ros => Self::Ros(listen_to_spat(a, gate, onboard)?),
            SpatSource::V2x(group) => {
                listen_to_broadcast(group, a.v2x_interface, gate, onboard)?;
                Self::V2x
            }
        })
    }

    /// A quiet `/spat` is subscribed again; the broadcast needs nothing.
    pub(super) fn check(&mut self) {
        if let Self::Ros(w) = self {
            w.check();
        }
    }
}

/// The replay state's file: one line per signer, its `HashedId8` in hex and
/// the last generation time (`Time64`) taken from it.
mod replay {
    use std::path::Path;

    use anyhow::{anyhow, Context as _, Result};

    /// The state in `file`; none if there is no file yet. A line that is
    /// not one is an error naming the file and the line.
    pub(super) fn load(file: &Path) -> Result<Vec<([u8; 8], u64)>> {
        let text = match std::fs::read_to_string(file) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
            Err(e) => return Err(e).with_context(|| format!("{}", file.display())),
        };
        text.lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty())
            .map(|(n, l)| {
                parse(l).ok_or_else(|| {
                    anyhow!(
                        "{} line {}: {l:?} is not `<signer digest, 16 hex digits> <generation time>` (remove the file to start afresh)",
                        file.display(),
                        n + 1
                    )
                })
            })
            .collect()
    }

    fn parse(line: &str) -> Option<([u8; 8], u64)> {
        let (id, t) = line.trim().split_once(' ')?;
        let id = rsu::auth::unhex(id).and_then(|b| <[u8; 8]>::try_from(b).ok())?;
        Some((id, t.trim().parse().ok()?))
    }

    /// `state` into `file`, whole or not at all (written beside it, then
    /// renamed over it).
    pub(super) fn save(file: &Path, state: &[([u8; 8], u64)]) -> Result<()> {
        let text = state.iter().fold(String::new(), |mut text, (id, t)| {
            use std::fmt::Write as _;
            let _ = writeln!(text, "{} {t}", rsu::auth::hex(id));
            text
        });
        if let Some(dir) = file.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).with_context(|| format!("{}", dir.display()))?;
        }
        let tmp = file.with_extension("tmp");
        std::fs::write(&tmp, text)
            .and_then(|()| std::fs::rename(&tmp, file))
            .with_context(|| format!("{}", file.display()))
    }

    #[cfg(test)]
    mod tests {
        use super::*;

        #[test]
        fn the_state_survives_a_round_trip_and_a_bad_line_is_named() {
            let d = std::env::temp_dir().join(format!("replay-{}", std::process::id()));
            let f = d.join("car1.txt");
            assert!(load(&f).unwrap().is_empty());
            let state = vec![([1, 2, 3, 4, 5, 6, 7, 8], 724_689_735_250_000)];
            save(&f, &state).unwrap();
            assert_eq!(load(&f).unwrap(), state);
            std::fs::write(&f, "0102 12\n").unwrap();
            let err = load(&f).unwrap_err().to_string();
            assert!(err.contains("car1.txt line 1"), "{err}");
            std::fs::remove_dir_all(&d).unwrap();
        }
    }
}
