//! `station keys`: the lot's small PKI by hand (a lot launch makes and
//! renews it itself, [`crate::launch::Launch::ensure_keys`]): a root kept
//! on the instructor's laptop, authorization tickets it issues to RSUs,
//! and the root's certificate exported for the cars.

use std::path::{Path, PathBuf};

use anyhow::{anyhow, bail, Context, Result};
use rsu::auth::pki;

/// `station keys ...`.
#[derive(Debug, clap::Subcommand)]
pub enum KeysCmd {
    /// Make the lot's root in DIR: `lot-root.key` (P-256, mode 0600; it
    /// never leaves this machine) and `lot-root.cert` (self-signed IEEE
    /// 1609.2 certificate that may issue tickets). Refuses to replace one.
    #[command(after_help = "Example: station keys root lot-day-keys --name lot-root.campus")]
    Root {
        dir: PathBuf,
        /// The root's name in its certificate.
        #[arg(long, default_value = "lot-root")]
        name: String,
        /// How long it is valid, years (at most 7).
        #[arg(long, default_value_t = 5)]
        years: u16,
    },
    /// Issue an RSU's authorization ticket from the root in DIR:
    /// `rsu-ticket.key` (0600) and `rsu-ticket.cert`, for `rsu
    /// --v2x-ticket`. A ticket there already is replaced (renewed).
    #[command(
        after_help = "Example: station keys ticket lot-day-keys --station-id 1 --intersections 1 --days 7"
    )]
    Ticket {
        dir: PathBuf,
        /// The station id the RSU speaks as (`rsu --v2x-station-id`).
        #[arg(long, default_value_t = 1)]
        station_id: u32,
        /// The intersections it may speak for (the course's, 1, 2, ...).
        #[arg(long, value_delimiter = ',', default_value = "1")]
        intersections: Vec<u16>,
        /// The PSIDs it may sign under (137 SPATEM, 138 MAPEM).
        #[arg(long, value_delimiter = ',', default_value = "137,138")]
        psids: Vec<u64>,
        /// How long it is valid, days (at most 365).
        #[arg(long, default_value_t = 7)]
        days: u16,
    },
    /// Copy the root's certificate from DIR to FILE, for a car's
    /// `--v2x-root` (the only file a car needs; never the key).
    #[command(
        after_help = "Example: station keys export-root lot-day-keys --to /media/usb/lot-root.cert"
    )]
    ExportRoot {
        dir: PathBuf,
        #[arg(long, value_name = "FILE")]
        to: PathBuf,
    },
    /// Show a certificate: its digest, name, issuer, validity and PSIDs.
    #[command(after_help = "Example: station keys show lot-day-keys/rsu-ticket.cert")]
    Show { file: PathBuf },
}

fn wall_s() -> f64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64())
}

/// A certificate file, one line.
fn show(file: &Path) -> Result<String> {
    let coer = pki::load_certificate(file)?;
    let cert =
        v2x::security::cert::decode(&coer).map_err(|e| anyhow!("{}: {e}", file.display()))?;
    let facts =
        v2x::security::cert::read(&cert, &coer).map_err(|e| anyhow!("{}: {e}", file.display()))?;
    Ok(format!("{}: {}\n", file.display(), facts.summary()))
}

/// `station keys ...`: what was made, for people.
pub fn run(cmd: KeysCmd) -> Result<String> {
    let now = wall_s();
    match cmd {
        KeysCmd::Root { dir, name, years } => {
            if !(1..=7).contains(&years) {
                bail!("--years {years}: expected 1 to 7");
            }
            let root = pki::make_root(&dir, &name, now - 60.0, years * 24 * 365)?;
            Ok(format!(
                "made the lot's root in {}: {}\n  {} stays here (mode 0600); give each car {} (`station keys export-root`)\n",
                dir.display(),
                root.facts().summary(),
                pki::ROOT_KEY,
                dir.join(pki::ROOT_CERT).display()
            ))
        }
        KeysCmd::Ticket {
            dir,
            station_id,
            intersections,
            psids,
            days,
        } => {
            if !(1..=365).contains(&days) {
                bail!("--days {days}: expected 1 to 365");
            }
            let subject = v2x::security::Subject {
                station_id,
                intersections,
                psids,
            };
            let t = pki::issue_ticket(&dir, &subject, now - 60.0, days * 24)?;
            Ok(format!(
                "issued {}\n  for the RSU: rsu --v2x-ticket {}\n",
                t.facts().summary(),
                dir.join(pki::TICKET_CERT).display()
            ))
        }
        KeysCmd::ExportRoot { dir, to } => {
            let from = dir.join(pki::ROOT_CERT);
            let coer = pki::load_certificate(&from)?;
            std::fs::write(&to, &coer).with_context(|| format!("--to {}", to.display()))?;
            show(&to).map(|s| format!("exported {s}"))
        }
        KeysCmd::Show { file } => show(&file),
    }
}

/// `station keys ...` from the command line: what was made, printed.
pub fn from_cli(cmd: KeysCmd) -> Result<bool> {
    crate::emit(&run(cmd)?);
    Ok(true)
}
