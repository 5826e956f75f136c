//! A car's GPS receiver played by the simulator (`sim --gps-pty
//! CAR=LINK`): the car's fixes in the world written as NMEA `GGA` lines to
//! a pty, whose device is linked at LINK for the car's node to open with
//! `--gps-serial`, as it opens a real receiver's USB port. The world in
//! the receiver's place: the rehearsal's GPS car records its lanes
//! through the same node code as on the lot.

use std::collections::BTreeMap;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{anyhow, bail, Context, Result};
use serialport::{SerialPort as _, TTYPort};

/// How often a receiver sends a fix, Hz (consumer receivers: 1–10).
pub const RECEIVER_HZ: f64 = 5.0;
/// What the simulated receiver reports of its fix: a clear sky.
const SATELLITES: u32 = 9;
const HDOP: f64 = 0.9;

/// One car's receiver: the pty's two ends (the far end kept open so the
/// near one never reads as hung up) and the link to the far one.
pub struct Receiver {
    near: TTYPort,
    _far: TTYPort,
    link: PathBuf,
    last_t: Option<f64>,
    /// UTC time of day at simulated time 0 (the receiver's clock).
    tod0_s: f64,
}

impl std::fmt::Debug for Receiver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Receiver")
            .field("link", &self.link)
            .finish_non_exhaustive()
    }
}

/// `--gps-pty CAR=LINK` specs as each car's link; every CAR one of `cars`.
///
/// # Errors
/// A spec that is not `CAR=LINK`, a car that is not simulated, or one
/// named twice.
pub fn links(specs: &[String], cars: &[&str]) -> Result<BTreeMap<String, PathBuf>> {
    let mut out = BTreeMap::new();
    for spec in specs {
        let Some((car, link)) = spec
            .split_once('=')
            .filter(|(c, l)| !c.is_empty() && !l.is_empty())
        else {
            bail!("--gps-pty {spec:?}: expected CAR=LINK");
        };
        if !cars.contains(&car) {
            bail!(
                "--gps-pty {spec:?}: {car:?} is not a simulated car (--cars has {})",
                cars.join(", ")
            );
        }
        if out.insert(car.to_owned(), PathBuf::from(link)).is_some() {
            bail!("--gps-pty {spec:?}: {car} is given two receivers");
        }
    }
    Ok(out)
}

impl Receiver {
    /// A pty, its device linked at `link` (a link already there is
    /// replaced; any other file is not).
    ///
    /// # Errors
    /// No pty, or `link` cannot be made.
    pub fn open(link: &Path) -> Result<Self> {
        let (mut near, far) = TTYPort::pair().context("--gps-pty: making a pty")?;
        near.set_timeout(std::time::Duration::from_millis(1))
            .context("--gps-pty: the pty's timeout")?;
        let device = far
            .name()
            .ok_or_else(|| anyhow!("--gps-pty: the pty has no device name"))?;
        if std::fs::symlink_metadata(link).is_ok_and(|m| m.file_type().is_symlink()) {
            std::fs::remove_file(link)
                .with_context(|| format!("--gps-pty: removing the old link {}", link.display()))?;
        }
        std::os::unix::fs::symlink(&device, link)
            .with_context(|| format!("--gps-pty: linking {} to {device}", link.display()))?;
        tracing::info!(link = %link.display(), %device, "a GPS receiver on a pty");
        let now = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0.0, |d| d.as_secs_f64());
        Ok(Self {
            near,
            _far: far,
            link: link.to_owned(),
            last_t: None,
            tod0_s: now.rem_euclid(86_400.0),
        })
    }

    /// The car is at `fix` at simulated `t_s`: send it, at [`RECEIVER_HZ`].
    /// A reader that does not keep up loses lines, as on a serial port.
    pub fn fix(&mut self, t_s: f64, fix: waypoints::LatLon) {
        if self
            .last_t
            .is_some_and(|last| t_s - last < 1.0 / RECEIVER_HZ - 1e-6)
        {
            return;
        }
        self.last_t = Some(t_s);
        let line = waypoints::nmea::gga_line(fix, self.tod0_s + t_s, SATELLITES, HDOP);
        let _ = self.near.write_all(format!("{line}\r\n").as_bytes());
    }
}

impl Drop for Receiver {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.link);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Read as _;

    #[test]
    fn a_receiver_speaks_gga_through_its_link_at_five_hertz() {
        let dir = std::env::temp_dir().join(format!("nmea-pty-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let link = dir.join("gps");
        let mut r = Receiver::open(&link).unwrap();
        let mut port = serialport::new(link.to_string_lossy(), 9600)
            .timeout(std::time::Duration::from_millis(500))
            .open()
            .unwrap();
        let at = waypoints::LatLon::new(42.3, -83.7);
        // 20 Hz of the world's steps for a second: five fixes.
        for k in 0..20 {
            r.fix(1.0 + f64::from(k) * 0.05, at);
        }
        let mut got = String::new();
        let mut buf = [0u8; 4096];
        while got.matches('\n').count() < 5 {
            let n = port.read(&mut buf).unwrap();
            got.push_str(&String::from_utf8_lossy(&buf[..n]));
        }
        let mut gate = waypoints::nmea::Gate::new(waypoints::nmea::GateConfig::default());
        let fixes = got
            .lines()
            .filter(|l| matches!(gate.line(l), waypoints::nmea::LineRead::Fix { .. }))
            .count();
        assert_eq!(fixes, 5, "{got}");
        drop(r);
        assert!(
            std::fs::symlink_metadata(&link).is_err(),
            "the link goes with it"
        );
    }

    #[test]
    fn a_receiver_for_no_such_car_is_refused() {
        let cars = ["car1", "car2"];
        let err = links(&["car9=/tmp/x".into()], &cars).unwrap_err();
        assert!(err
            .to_string()
            .contains("\"car9\" is not a simulated car (--cars has car1, car2)"));
        assert!(links(&["car1".into()], &cars).is_err());
        let two = ["car1=/a".to_owned(), "car1=/b".to_owned()];
        assert!(links(&two, &cars).is_err());
    }
}
