//! NMEA 0183 from a USB GPS receiver: the `GGA` (fix quality, satellites,
//! HDOP) and `RMC` (status, speed, course) sentences of any talker (`GP`,
//! `GN`, `GL`, ...), and the gate that decides which fixes a recording may
//! use. Pure: lines in, fixes and reasons out.
//!
//! A sentence is `$TTSSS,field,...*HH`, where `HH` is the XOR of every
//! character between `$` and `*`, in hex.

use crate::geodesy::LatLon;

/// Why a line is not a sentence we can use.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NmeaError {
    #[error("{0:?} does not start with '$'")]
    NoDollar(String),
    #[error("{0:?} has no '*HH' checksum")]
    NoChecksum(String),
    #[error("{line:?}: checksum {got} does not match {want:02X}")]
    BadChecksum { line: String, got: String, want: u8 },
    #[error("{sentence} field {field} ({name}): {value:?} is not {expected}")]
    Field {
        sentence: String,
        field: usize,
        name: &'static str,
        value: String,
        expected: &'static str,
    },
}

/// A `GGA` sentence: the fix itself.
#[derive(Debug, Clone, PartialEq)]
pub struct Gga {
    /// UTC time of day, seconds.
    pub time_s: Option<f64>,
    /// `None` with no fix.
    pub position: Option<LatLon>,
    /// 0 none, 1 GPS, 2 DGPS, 4 RTK fixed, 5 RTK float, 6 dead reckoning.
    pub quality: u8,
    pub satellites: Option<u32>,
    pub hdop: Option<f64>,
    pub altitude_m: Option<f64>,
}

/// An `RMC` sentence: the recommended minimum.
#[derive(Debug, Clone, PartialEq)]
pub struct Rmc {
    pub time_s: Option<f64>,
    /// Status `A` (valid); `V` is a warning: no fix.
    pub valid: bool,
    pub position: Option<LatLon>,
    pub speed_mps: Option<f64>,
    pub course_deg: Option<f64>,
}

/// One parsed line.
#[derive(Debug, Clone, PartialEq)]
pub enum Sentence {
    Gga(Gga),
    Rmc(Rmc),
    /// A sentence of another type (GSA, GSV, VTG, ...): valid, not used.
    Other(String),
}

/// Knots to metres per second.
const KNOT_MPS: f64 = 1852.0 / 3600.0;

/// Parse one line (trailing `\r\n` allowed).
pub fn parse(line: &str) -> Result<Sentence, NmeaError> {
    let line = line.trim_end_matches(['\r', '\n']).trim();
    let body = line
        .strip_prefix('$')
        .ok_or_else(|| NmeaError::NoDollar(line.to_owned()))?;
    let (body, sum) = body
        .rsplit_once('*')
        .ok_or_else(|| NmeaError::NoChecksum(line.to_owned()))?;
    let want = body.bytes().fold(0u8, |a, b| a ^ b);
    if u8::from_str_radix(sum.trim(), 16).ok() != Some(want) || sum.trim().len() != 2 {
        return Err(NmeaError::BadChecksum {
            line: line.to_owned(),
            got: sum.to_owned(),
            want,
        });
    }
    let fields: Vec<&str> = body.split(',').collect();
    let kind = fields[0];
    // The talker is two letters (GP, GN, ...); the type follows.
    let ty = kind.get(2..).unwrap_or("");
    let f = Fields {
        sentence: kind,
        fields: &fields,
    };
    Ok(match ty {
        "GGA" => Sentence::Gga(Gga {
            time_s: f.time(1)?,
            position: f.position(2)?,
            quality: f
                .number::<u8>(6, "fix quality", "a whole number 0-8")?
                .unwrap_or(0),
            satellites: f.number(7, "satellites", "a whole number")?,
            hdop: f.number(8, "HDOP", "a number")?,
            altitude_m: f.number(9, "altitude", "metres")?,
        }),
        "RMC" => Sentence::Rmc(Rmc {
            time_s: f.time(1)?,
            valid: f.get(2) == "A",
            position: f.position(3)?,
            speed_mps: f.number::<f64>(7, "speed", "knots")?.map(|k| k * KNOT_MPS),
            course_deg: f.number(8, "course", "degrees")?,
        }),
        _ => Sentence::Other(kind.to_owned()),
    })
}

struct Fields<'a> {
    sentence: &'a str,
    fields: &'a [&'a str],
}

impl Fields<'_> {
    fn get(&self, i: usize) -> &str {
        self.fields.get(i).copied().unwrap_or("")
    }

    fn bad(&self, i: usize, name: &'static str, expected: &'static str) -> NmeaError {
        NmeaError::Field {
            sentence: self.sentence.to_owned(),
            field: i,
            name,
            value: self.get(i).to_owned(),
            expected,
        }
    }

    fn number<T: std::str::FromStr>(
        &self,
        i: usize,
        name: &'static str,
        expected: &'static str,
    ) -> Result<Option<T>, NmeaError> {
        let v = self.get(i);
        if v.is_empty() {
            return Ok(None);
        }
        v.parse().map(Some).map_err(|_| self.bad(i, name, expected))
    }

    /// `hhmmss.ss` → seconds of the day.
    fn time(&self, i: usize) -> Result<Option<f64>, NmeaError> {
        let v = self.get(i);
        if v.is_empty() {
            return Ok(None);
        }
        let bad = || self.bad(i, "UTC time", "hhmmss.ss");
        let (h, m, s) = (v.get(0..2), v.get(2..4), v.get(4..));
        let (Some(h), Some(m), Some(s)) = (h, m, s) else {
            return Err(bad());
        };
        let (h, m, s): (u32, u32, f64) = (
            h.parse().map_err(|_| bad())?,
            m.parse().map_err(|_| bad())?,
            s.parse().map_err(|_| bad())?,
        );
        if h > 23 || m > 59 || !(0.0..61.0).contains(&s) {
            return Err(bad());
        }
        Ok(Some(f64::from(h * 3600 + m * 60) + s))
    }

    /// `ddmm.mmmm,N,dddmm.mmmm,E` at fields `i..i+4`.
    fn position(&self, i: usize) -> Result<Option<LatLon>, NmeaError> {
        if self.get(i).is_empty() && self.get(i + 2).is_empty() {
            return Ok(None);
        }
        let lat = self.angle(i, 2, "latitude", "ddmm.mmmm")?;
        let lon = self.angle(i + 2, 3, "longitude", "dddmm.mmmm")?;
        let lat = match self.get(i + 1) {
            "N" => lat,
            "S" => -lat,
            _ => return Err(self.bad(i + 1, "N/S", "N or S")),
        };
        let lon = match self.get(i + 3) {
            "E" => lon,
            "W" => -lon,
            _ => return Err(self.bad(i + 3, "E/W", "E or W")),
        };
        if lat.abs() > 90.0 || lon.abs() > 180.0 {
            return Err(self.bad(i, "latitude", "within ±90°, with a longitude within ±180°"));
        }
        Ok(Some(LatLon::new(lat, lon)))
    }

    fn angle(
        &self,
        i: usize,
        degree_digits: usize,
        name: &'static str,
        expected: &'static str,
    ) -> Result<f64, NmeaError> {
        let v = self.get(i);
        let bad = || self.bad(i, name, expected);
        let (d, m) = (
            v.get(..degree_digits).ok_or_else(bad)?,
            v.get(degree_digits..).ok_or_else(bad)?,
        );
        let d: f64 = d.parse().map_err(|_| bad())?;
        let m: f64 = m.parse().map_err(|_| bad())?;
        if !(0.0..60.0).contains(&m) || !d.is_finite() {
            return Err(bad());
        }
        Ok(d + m / 60.0)
    }
}

/// The `*HH` checksum line of `body` (what is between `$` and `*`).
#[must_use]
pub fn sentence(body: &str) -> String {
    let sum = body.bytes().fold(0u8, |a, b| a ^ b);
    format!("${body}*{sum:02X}")
}

/// A receiver's `GPGGA` line for `fix` at UTC time of day `tod_s`, with
/// `satellites` and `hdop` (what a simulated receiver sends: the
/// rehearsal's GPS on a pty). Minutes to 6 decimals: 2 mm.
#[must_use]
pub fn gga_line(fix: LatLon, tod_s: f64, satellites: u32, hdop: f64) -> String {
    // To the hundredth the line carries, so 59.999 s is 00 s of the next minute.
    let tod = ((tod_s.rem_euclid(86_400.0) * 100.0).round() / 100.0) % 86_400.0;
    let (h, m) = ((tod / 3600.0).floor(), ((tod % 3600.0) / 60.0).floor());
    let s = tod % 60.0;
    let angle = |deg: f64, width: usize| {
        let a = deg.abs();
        let d = a.floor();
        format!("{:0width$}{:09.6}", d as u32, (a - d) * 60.0)
    };
    sentence(&format!(
        "GPGGA,{h:02}{m:02}{s:05.2},{},{},{},{},1,{satellites:02},{hdop:.1},0.0,M,0.0,M,,",
        angle(fix.lat_deg, 2),
        if fix.lat_deg < 0.0 { 'S' } else { 'N' },
        angle(fix.lon_deg, 3),
        if fix.lon_deg < 0.0 { 'W' } else { 'E' },
    ))
}

/// Which fixes a recording may use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GateConfig {
    /// Above this HDOP a fix is too poor to record (a few metres of error
    /// at 3 m spacing; consumer receivers read 0.7–1.5 in the open).
    pub max_hdop: f64,
    /// Fewer satellites than this is not a trustworthy 3-D fix.
    pub min_satellites: u32,
}

impl Default for GateConfig {
    fn default() -> Self {
        Self {
            max_hdop: 3.0,
            min_satellites: 4,
        }
    }
}

/// What became of a line.
#[derive(Debug, Clone, PartialEq)]
pub enum LineRead {
    /// A fix to record, at `t_s` seconds since the first line with a time.
    Fix {
        t_s: f64,
        fix: LatLon,
        satellites: Option<u32>,
        hdop: Option<f64>,
    },
    /// The receiver has no fix (GGA quality 0, or RMC status V).
    NoFix,
    /// A fix too poor to record.
    PoorHdop(f64),
    FewSatellites(u32),
    /// Not a valid sentence (shown, skipped).
    Bad(NmeaError),
    /// A fix no later than the one before (a repeat, or out of order):
    /// skipped, so the recorder's times only increase.
    OutOfOrder {
        t_s: f64,
        last_s: f64,
    },
    /// A valid sentence that carries no fix for us (RMC beside GGA, GSV, ...).
    Ignored,
}

/// Turns lines into recordable fixes: GGA gives the fix (RMC only when the
/// receiver sends no GGA); times run on across midnight.
#[derive(Debug, Clone, Default)]
pub struct Gate {
    pub config: GateConfig,
    first_s: Option<f64>,
    /// Days passed since the first time, and the last time of day seen.
    days: u32,
    last_tod: Option<f64>,
    seen_gga: bool,
    last_fix_s: Option<f64>,
    /// The latest RMC speed, m/s.
    pub speed_mps: Option<f64>,
    /// The latest GGA's quality, fix or not: what a car's status reports.
    pub quality: Option<FixQuality>,
}

/// What the latest GGA said of the fix's quality.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixQuality {
    /// The receiver has a fix (GGA quality above 0, with a position).
    pub fix: bool,
    pub hdop: Option<f64>,
    pub satellites: Option<u32>,
}

impl Gate {
    #[must_use]
    pub fn new(config: GateConfig) -> Self {
        Self {
            config,
            ..Self::default()
        }
    }

    fn elapsed(&mut self, tod: f64) -> f64 {
        if self.last_tod.is_some_and(|last| tod + 43_200.0 < last) {
            self.days += 1;
        }
        self.last_tod = Some(tod);
        let t = f64::from(self.days) * 86_400.0 + tod;
        t - *self.first_s.get_or_insert(t)
    }

    /// What `line` means for a recording.
    pub fn line(&mut self, line: &str) -> LineRead {
        let v = self.read_line(line);
        if let LineRead::Fix { t_s, .. } = v {
            if let Some(last_s) = self.last_fix_s.filter(|l| t_s <= *l) {
                return LineRead::OutOfOrder { t_s, last_s };
            }
            self.last_fix_s = Some(t_s);
        }
        v
    }

    fn read_line(&mut self, line: &str) -> LineRead {
        match parse(line) {
            Err(e) => LineRead::Bad(e),
            Ok(Sentence::Gga(g)) => {
                self.seen_gga = true;
                self.quality = Some(FixQuality {
                    fix: g.quality > 0 && g.position.is_some(),
                    hdop: g.hdop,
                    satellites: g.satellites,
                });
                let (Some(p), Some(tod)) = (g.position.filter(|_| g.quality > 0), g.time_s) else {
                    return LineRead::NoFix;
                };
                if let Some(h) = g.hdop.filter(|h| *h > self.config.max_hdop) {
                    return LineRead::PoorHdop(h);
                }
                if let Some(n) = g.satellites.filter(|n| *n < self.config.min_satellites) {
                    return LineRead::FewSatellites(n);
                }
                let t_s = self.elapsed(tod);
                LineRead::Fix {
                    t_s,
                    fix: p,
                    satellites: g.satellites,
                    hdop: g.hdop,
                }
            }
            Ok(Sentence::Rmc(r)) => {
                self.speed_mps = r.speed_mps.filter(|_| r.valid);
                if self.seen_gga {
                    return if r.valid {
                        LineRead::Ignored
                    } else {
                        LineRead::NoFix
                    };
                }
                match (r.position.filter(|_| r.valid), r.time_s) {
                    (Some(p), Some(tod)) => {
                        let t_s = self.elapsed(tod);
                        LineRead::Fix {
                            t_s,
                            fix: p,
                            satellites: None,
                            hdop: None,
                        }
                    }
                    _ => LineRead::NoFix,
                }
            }
            Ok(Sentence::Other(_)) => LineRead::Ignored,
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_simulated_receivers_line_reads_back_within_two_millimetres() {
        let fix = LatLon::new(42.271_234_5, -83.737_654_3);
        let line = gga_line(fix, 3600.0 * 13.0 + 61.25, 9, 0.9);
        let Ok(Sentence::Gga(g)) = parse(&line) else {
            panic!("{line}")
        };
        let p = g.position.unwrap();
        assert!(crate::haversine_m(p, fix) < 0.002, "{line}");
        assert_eq!((g.quality, g.satellites, g.hdop), (1, Some(9), Some(0.9)));
        assert!((g.time_s.unwrap() - (13.0 * 3600.0 + 61.25)).abs() < 0.006);
        let south = gga_line(LatLon::new(-33.5, 151.25), 59.999, 4, 2.5);
        let Ok(Sentence::Gga(g)) = parse(&south) else {
            panic!("{south}")
        };
        assert!(crate::haversine_m(g.position.unwrap(), LatLon::new(-33.5, 151.25)) < 0.002);
    }

    use super::*;

    #[test]
    fn a_real_gga_parses() {
        // The NMEA reference's example sentence.
        let s = parse("$GPGGA,092750.000,5321.6802,N,00630.3372,W,1,8,1.03,61.7,M,55.2,M,,*76\r\n")
            .unwrap();
        let Sentence::Gga(g) = s else { panic!("{s:?}") };
        let p = g.position.unwrap();
        assert!((p.lat_deg - (53.0 + 21.6802 / 60.0)).abs() < 1e-9);
        assert!((p.lon_deg + (6.0 + 30.3372 / 60.0)).abs() < 1e-9);
        assert_eq!((g.quality, g.satellites, g.hdop), (1, Some(8), Some(1.03)));
        assert_eq!(g.time_s, Some(9.0 * 3600.0 + 27.0 * 60.0 + 50.0));
    }

    #[test]
    fn rmc_gives_status_and_speed() {
        let line = sentence("GNRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W");
        let Sentence::Rmc(r) = parse(&line).unwrap() else {
            panic!()
        };
        assert!(r.valid);
        assert!((r.speed_mps.unwrap() - 22.4 * KNOT_MPS).abs() < 1e-9);
        assert_eq!(r.course_deg, Some(84.4));
    }

    #[test]
    fn a_bad_checksum_and_a_bad_field_say_what_is_wrong() {
        let e = parse("$GPGGA,092750.000,5321.6802,N,00630.3372,W,1,8,1.03,61.7,M,55.2,M,,*77")
            .unwrap_err();
        assert!(
            e.to_string().contains("checksum *77") || e.to_string().contains("checksum 77"),
            "{e}"
        );
        let e = parse(&sentence(
            "GPGGA,092750,53x1.6802,N,00630.3372,W,1,8,1.0,61.7,M,,M,,",
        ))
        .unwrap_err();
        assert!(
            e.to_string().contains("latitude") && e.to_string().contains("53x1.6802"),
            "{e}"
        );
        assert!(matches!(parse("GPGGA,1*00"), Err(NmeaError::NoDollar(_))));
        assert!(matches!(parse("$GPGGA,1"), Err(NmeaError::NoChecksum(_))));
    }

    #[test]
    fn the_gate_skips_no_fix_and_poor_fixes_and_runs_across_midnight() {
        let mut g = Gate::new(GateConfig::default());
        let gga = |t: &str, q: u8, n: u32, h: f64| {
            sentence(&format!(
                "GPGGA,{t},4233.0000,N,08320.0000,W,{q},{n},{h},200.0,M,,M,,"
            ))
        };
        assert!(
            matches!(g.line(&gga("235959.0", 1, 8, 0.9)), LineRead::Fix { t_s, .. } if t_s == 0.0)
        );
        assert_eq!(g.line(&gga("000000.0", 0, 0, 99.9)), LineRead::NoFix);
        assert_eq!(g.line(&gga("000000.5", 1, 8, 7.5)), LineRead::PoorHdop(7.5));
        assert_eq!(
            g.line(&gga("000000.7", 1, 3, 1.0)),
            LineRead::FewSatellites(3)
        );
        assert!(
            matches!(g.line(&gga("000001.0", 1, 9, 1.0)), LineRead::Fix { t_s, .. } if (t_s - 2.0).abs() < 1e-9)
        );
        assert!(matches!(g.line("$GPGGA,garbage*00"), LineRead::Bad(_)));
        // A repeat or an older time is skipped: times only increase.
        assert!(matches!(
            g.line(&gga("000000.8", 1, 9, 1.0)),
            LineRead::OutOfOrder { .. }
        ));
        assert!(matches!(
            g.line(&gga("000001.0", 1, 9, 1.0)),
            LineRead::OutOfOrder { .. }
        ));
        assert_eq!(g.line(&sentence("GPGSV,3,1,11")), LineRead::Ignored);
    }
}
