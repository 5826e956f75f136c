//! A USB GPS receiver on a serial port: its lines, and what its state
//! means for a recording. Shared by `station record serial` and the
//! console's recorder.

/// The receiver's condition, printed when it changes.
#[must_use]
pub fn condition(
    v: &waypoints::nmea::LineRead,
    cfg: &waypoints::nmea::GateConfig,
) -> Option<String> {
    use waypoints::nmea::LineRead;
    match v {
        LineRead::Fix {
            satellites, hdop, ..
        } => Some(format!(
            "gps: fix ({} satellites, HDOP {}): recording",
            satellites.map_or_else(|| "?".into(), |n| n.to_string()),
            hdop.map_or_else(|| "?".into(), |h| format!("{h:.1}"))
        )),
        LineRead::NoFix => Some("gps: no fix: not recording".into()),
        LineRead::PoorHdop(h) => Some(format!(
            "gps: HDOP {h:.1} is over {:.1}: not recording",
            cfg.max_hdop
        )),
        LineRead::FewSatellites(n) => Some(format!(
            "gps: {n} satellites, under {}: not recording",
            cfg.min_satellites
        )),
        LineRead::Bad(_) | LineRead::OutOfOrder { .. } | LineRead::Ignored => None,
    }
}

/// What a read of the port gave.
#[derive(Debug)]
pub enum Got {
    Line(String),
    /// Nothing for a while: the caller looks at its keys.
    Idle,
    /// The port closed (the receiver unplugged).
    Closed,
}

/// Lines from a serial port.
#[derive(Debug)]
pub struct Lines {
    port: Box<dyn serialport::SerialPort>,
    buf: Vec<u8>,
}

impl Lines {
    #[must_use]
    pub fn new(port: Box<dyn serialport::SerialPort>) -> Self {
        Self {
            port,
            buf: Vec::new(),
        }
    }

    pub fn next_line(&mut self) -> Got {
        use std::io::Read;
        loop {
            if let Some(at) = self.buf.iter().position(|&b| b == b'\n') {
                let line: Vec<u8> = self.buf.drain(..=at).collect();
                return Got::Line(String::from_utf8_lossy(&line).into_owned());
            }
            // A receiver that never sends a newline is not NMEA: keep the
            // buffer to one long sentence.
            if self.buf.len() > 4096 {
                self.buf.clear();
            }
            let mut chunk = [0u8; 512];
            match rsu::light_link::Got::of(self.port.read(&mut chunk)) {
                rsu::light_link::Got::Bytes(n) => self.buf.extend_from_slice(&chunk[..n]),
                rsu::light_link::Got::Idle => return Got::Idle,
                rsu::light_link::Got::Closed => return Got::Closed,
            }
        }
    }
}

/// Feed the console from a USB GPS receiver on `path`: it appears among the
/// cars as [`USB_GPS`](crate::console::USB_GPS) (its speed from RMC, its
/// state as its advisory), and its accepted fixes go to the recorder like
/// a car's GPS topic. Runs on its own thread until the port closes.
pub fn feed_console(
    port: Box<dyn serialport::SerialPort>,
    frame: waypoints::LocalFrame,
    tx: &std::sync::mpsc::Sender<crate::console::Action>,
) {
    use crate::console::{Action, USB_GPS};
    use waypoints::nmea::{Gate, GateConfig, LineRead};
    let tx = tx.clone();
    std::thread::spawn(move || {
        let mut lines = Lines::new(port);
        let mut gate = Gate::new(GateConfig::default());
        let mut position = None;
        let mut state = "gps: waiting for a fix".to_owned();
        let mut bad = 0usize;
        loop {
            let line = match lines.next_line() {
                Got::Closed => break,
                Got::Idle => continue,
                Got::Line(l) => l,
            };
            let v = gate.line(&line);
            if let Some(c) = condition(&v, &gate.config) {
                state = c;
            }
            if let LineRead::Fix { t_s, fix, .. } = v {
                let p = frame.to_local(fix);
                position = Some((p.east_m, p.north_m));
                let _ = tx.send(Action::from(crate::console::RecordAction::Gps {
                    car: USB_GPS.into(),
                    t_s,
                    fix,
                }));
            }
            match v {
                LineRead::Ignored => continue,
                LineRead::Bad(_) | LineRead::OutOfOrder { .. } => bad += 1,
                _ => {}
            }
            let advisory = if bad > 0 {
                format!(
                    "{} · {bad} bad sentences skipped",
                    state.trim_start_matches("gps: ")
                )
            } else {
                state.trim_start_matches("gps: ").to_owned()
            };
            let car = receiver_car(advisory, gate.speed_mps.unwrap_or(0.0), position);
            if tx
                .send(Action::Status {
                    car: USB_GPS.into(),
                    car_state: Box::new(car),
                })
                .is_err()
            {
                break;
            }
        }
        let _ = tx.send(Action::Status {
            car: USB_GPS.into(),
            car_state: Box::new(receiver_car("receiver unplugged".into(), 0.0, position)),
        });
    });
}

/// The receiver as a row of the console's cars.
fn receiver_car(
    advisory: String,
    speed_mps: f64,
    position: Option<(f64, f64)>,
) -> crate::console::Car {
    crate::console::Car {
        lane: String::new(),
        driver: "usb gps".into(),
        speed_mps,
        target_mps: 0.0,
        to_stop_m: None,
        advisory,
        spat_age_s: None,
        position,
        ..crate::console::Car::default()
    }
}

/// Open a GPS receiver's port (`flag` names the option in the error).
pub fn open(path: &str, baud: u32, flag: &str) -> anyhow::Result<Box<dyn serialport::SerialPort>> {
    use anyhow::Context;
    serialport::new(path, baud)
        .timeout(std::time::Duration::from_millis(100))
        .open()
        .with_context(|| format!("{flag} {path}: cannot open the GPS receiver"))
}
