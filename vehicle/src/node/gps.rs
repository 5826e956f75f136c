//! A GPS receiver on the car's own serial port (`vehicle --gps-serial`):
//! its NMEA read on a thread, each accepted fix published on
//! `/<car>/gps` (`sensor_msgs/NavSatFix`, what the console records lanes
//! from), and the latest fix quality (HDOP, satellites) kept for the
//! car's status, where the go/no-go reads it.

use std::io::Read as _;
use std::sync::{Arc, Mutex};

use anyhow::{anyhow, Result};
use ros_glue::msg::sensor_msgs;
use waypoints::nmea::{FixQuality, Gate, GateConfig, LineRead};

/// The latest quality, shared with the node's loop.
pub type Quality = Arc<Mutex<Option<FixQuality>>>;

/// Read the receiver at `spec` (`DEV[:BAUD]`, 9600 unless given) on a
/// thread, publishing on `/<name>/gps`. A port that is not there yet, or
/// that goes away (a USB receiver plugged in late, or pulled), is opened
/// again every [`REOPEN`]; the status says no fix meanwhile.
///
/// # Errors
/// `spec` is not `DEV[:BAUD]`, or the topic cannot be advertised.
pub fn start(spec: &str, name: &str) -> Result<Quality> {
    let (path, baud) = rsu::light_link::serial_spec(spec, 9600, "--gps-serial")?;
    let topic = format!("/{name}/gps");
    let publisher = ros_glue::node::publish::<sensor_msgs::NavSatFix>(&topic, 10)?;
    let quality: Quality = Arc::default();
    let q = Arc::clone(&quality);
    let car = name.to_owned();
    std::thread::spawn(move || {
        let mut said = false;
        loop {
            match serialport::new(&path, baud)
                .timeout(std::time::Duration::from_millis(200))
                .open()
            {
                Ok(port) => {
                    tracing::info!(car = %car, port = %path, "the GPS receiver is open");
                    said = false;
                    read(port, &publisher, &q, &car);
                }
                Err(e) if !said => {
                    tracing::warn!(car = %car, port = %path, error = %e,
                        "--gps-serial: cannot open the GPS receiver; trying again every second");
                    said = true;
                }
                Err(_) => {}
            }
            std::thread::sleep(REOPEN);
        }
    });
    Ok(quality)
}

/// How often a receiver that is not there is looked for again.
const REOPEN: std::time::Duration = std::time::Duration::from_secs(1);

/// Read `port` until it closes, publishing each accepted fix.
fn read(
    mut port: Box<dyn serialport::SerialPort>,
    publisher: &rosrust::Publisher<sensor_msgs::NavSatFix>,
    q: &Quality,
    car: &str,
) {
    let mut gate = Gate::new(GateConfig::default());
    let mut buf = Vec::new();
    let mut chunk = [0_u8; 512];
    loop {
        match port.read(&mut chunk) {
            Ok(0) => break,
            Ok(n) => buf.extend_from_slice(&chunk[..n]),
            Err(e) if e.kind() == std::io::ErrorKind::TimedOut => continue,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => {
                tracing::warn!(car = %car, error = %e, "the GPS receiver's port closed");
                break;
            }
        }
        while let Some(at) = buf.iter().position(|&b| b == b'\n') {
            let line: Vec<u8> = buf.drain(..=at).collect();
            let v = gate.line(&String::from_utf8_lossy(&line));
            if let Ok(mut q) = q.lock() {
                *q = gate.quality;
            }
            if let LineRead::Fix { fix, .. } = v {
                let _ = publisher.send(nav_sat_fix(fix, rosrust::now()));
            }
        }
        // A receiver that never sends a newline is not NMEA.
        if buf.len() > 4096 {
            buf.clear();
        }
    }
    if let Ok(mut q) = q.lock() {
        *q = None;
    }
}

/// A fix as the ROS message, stamped `at`.
fn nav_sat_fix(fix: waypoints::LatLon, at: rosrust::Time) -> sensor_msgs::NavSatFix {
    sensor_msgs::NavSatFix {
        header: crate::ros::header(at),
        latitude: fix.lat_deg,
        longitude: fix.lon_deg,
        ..sensor_msgs::NavSatFix::default()
    }
}

/// The status's two fields: HDOP (-1 without a fix or a figure) and the
/// satellites in use (0 unknown).
#[must_use]
pub fn status_fields(q: Option<FixQuality>) -> (f64, i32) {
    match q {
        Some(q) if q.fix => (
            q.hdop.filter(|h| h.is_finite()).unwrap_or(-1.0),
            q.satellites
                .and_then(|n| i32::try_from(n).ok())
                .unwrap_or(0),
        ),
        _ => (-1.0, 0),
    }
}

/// `--gps-serial`'s value checked before anything starts.
///
/// # Errors
/// A malformed `DEV[:BAUD]`.
pub fn check(spec: &str) -> Result<()> {
    rsu::light_link::serial_spec(spec, 9600, "--gps-serial")
        .map(|_| ())
        .map_err(|e| anyhow!("{e}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_status_says_hdop_and_satellites_only_with_a_fix() {
        let q = |fix, hdop, satellites| {
            Some(FixQuality {
                fix,
                hdop,
                satellites,
            })
        };
        assert_eq!(status_fields(q(true, Some(0.9), Some(8))), (0.9, 8));
        assert_eq!(status_fields(q(false, Some(0.9), Some(8))), (-1.0, 0));
        assert_eq!(status_fields(q(true, None, None)), (-1.0, 0));
        assert_eq!(status_fields(None), (-1.0, 0));
        assert_eq!(status_fields(q(true, Some(f64::NAN), Some(3))), (-1.0, 3));
    }
}
