//! The `rsu` node's arguments, and what it loads from them: the SPaT
//! signer (`--spat-key`) and the broadcast's ticket (`--v2x-ticket`).

use std::path::PathBuf;

use anyhow::{Context, Result};

use crate::Mode;

/// The roadside unit: a fixed-time traffic light on ROS1.
#[derive(Debug, clap::Parser)]
#[command(version, about, long_about = None, after_help = "Example: rsu --embedded-master --mode four-way --green-s 25 --red-s 5")]
pub struct Args {
    /// Course file whose signal groups the light controls
    /// (`builtin:campus-lot` for the built-in lot).
    #[arg(long, default_value = "builtin:campus-lot")]
    pub course: String,
    /// Signal plan file (YAML keys: groups, mode, `green_s`, `red_s`,
    /// conflicts, hold); overrides --mode, --green-s and --red-s.
    #[arg(long)]
    pub plan: Option<PathBuf>,
    /// crosswalk, four-way or manual.
    #[arg(long, default_value = "crosswalk")]
    pub mode: Mode,
    /// Green, seconds.
    #[arg(long, default_value_t = 25.0)]
    pub green_s: f64,
    /// Red (in four-way mode: the all-red clearance), seconds.
    #[arg(long, default_value_t = 25.0)]
    pub red_s: f64,
    /// Host a ROS master in this process when none answers at `ROS_MASTER_URI`.
    #[arg(long)]
    pub embedded_master: bool,
    /// Follow `/clock` (sets `/use_sim_time` before joining, so it does not
    /// matter whether the simulator starts first).
    #[arg(long)]
    pub sim_time: bool,
    /// The node's name.
    #[arg(long, default_value = "rsu")]
    pub name: String,
    /// ROS time, in seconds, at which the light's cycle starts (default: when
    /// the node starts). A simulation that holds /clock at 1 s while its
    /// nodes connect passes 1 so the light starts with the cars.
    #[arg(long)]
    pub epoch_s: Option<f64>,
    /// Stop after this many seconds of ROS time (0: run until killed).
    #[arg(long, default_value_t = 0.0)]
    pub run_for_s: f64,
    /// Serve a physical light board over rosserial TCP: listen here and the
    /// board connects, as to `rosserial_python`'s tcp mode (port 11411).
    #[arg(long, value_name = "ADDR:PORT")]
    pub rosserial_tcp: Option<std::net::SocketAddr>,
    /// Serve a light board over USB serial (or a pty): `DEV[:BAUD]`, 57600
    /// baud unless given.
    #[arg(long, value_name = "DEV[:BAUD]")]
    pub rosserial_serial: Option<String>,
    /// Sign every SPaT with this ed25519 secret key (`spat.key` from
    /// `rsu keygen DIR`; it must be readable by its owner only). Cars given
    /// the public key accept nothing else.
    #[arg(long, value_name = "FILE")]
    pub spat_key: Option<PathBuf>,
    /// Keep the light's state in FILE (the plan in force, an edit waiting
    /// for its boundary, where in the cycle): a restarted RSU goes on from
    /// it instead of the arguments. The station gives each session one.
    #[arg(long, value_name = "FILE")]
    pub state: Option<PathBuf>,
    /// A host (address or name) whose `~set_plan` and `shutdown` the RSU
    /// takes, besides this machine's; repeat for more.
    #[arg(long = "operator", value_name = "HOST")]
    pub operators: Vec<String>,
    /// Queue only this car (its `/<NAME>/odom`); repeat for more. Without
    /// it, every `/<car>/odom` on the bus (128 at most).
    #[arg(long = "car", value_name = "NAME")]
    pub cars: Vec<String>,
    /// The `~green_s`, `~red_s` and `~mode` parameters only show the plan:
    /// a change to them is put back (the parameter server cannot say who
    /// made it). The station sets it on a real lot.
    #[arg(long)]
    pub params_show_only: bool,
    /// Broadcast the standard's messages too: SPATEM with every `/spat`
    /// and the course's MAPEM once a second, GeoNetworking over UDP
    /// multicast to GROUP:PORT (secured with --v2x-ticket when given).
    #[arg(long, value_name = "GROUP:PORT", value_parser = v2x::net::parse_group)]
    pub v2x: Option<std::net::SocketAddrV4>,
    /// The address of the interface the broadcast leaves by (default:
    /// `ROS_IP` if it is an address, else the kernel's choice).
    #[arg(long, value_name = "ADDR", requires = "v2x")]
    pub v2x_interface: Option<std::net::Ipv4Addr>,
    /// The RSU's `stationId` in the broadcast.
    #[arg(long, default_value_t = 1)]
    pub v2x_station_id: u32,
    /// Secure the broadcast with this authorization ticket (`rsu-ticket.cert`
    /// from `station keys ticket`; its secret key, 0600, beside it as
    /// `rsu-ticket.key` unless --v2x-ticket-key says): IEEE 1609.2 signed
    /// data, as a car holding the lot's root checks it.
    #[arg(long, value_name = "FILE", requires = "v2x")]
    pub v2x_ticket: Option<PathBuf>,
    /// The ticket's secret key (default: `rsu-ticket.key` beside it).
    #[arg(long, value_name = "FILE", requires = "v2x_ticket")]
    pub v2x_ticket_key: Option<PathBuf>,
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// What the `rsu` binary does besides running the node.
#[derive(Debug, clap::Subcommand)]
pub enum Command {
    /// Make a SPaT signing key pair in DIR: `spat.key` (secret, mode 0600,
    /// for `--spat-key`) and `spat.pub` (for each car's `--spat-pubkey`).
    /// Refuses to replace an existing key.
    #[command(after_help = "Example: rsu keygen ~/.config/intersection/keys")]
    Keygen { dir: PathBuf },
}

/// `rsu keygen DIR`: make the pair and say where it is (never the key).
pub(super) fn keygen(dir: &std::path::Path) -> Result<()> {
    let g = crate::auth::keyfile::generate_into(dir)?;
    println!(
        "key id {}\n  secret {} (mode 0600: give it to the RSU's --spat-key)\n  public {} (copy it to each car's --spat-pubkey)",
        g.key_id,
        g.secret.display(),
        g.public.display()
    );
    Ok(())
}

/// The signer `--spat-key` asks for, its sequence starting at the wall
/// clock's microseconds so a restarted RSU continues above its last.
pub(super) fn signer(a: &Args) -> Result<Option<crate::auth::Signer>> {
    let Some(path) = &a.spat_key else {
        return Ok(None);
    };
    let key = crate::auth::keyfile::load_secret(path).context("--spat-key")?;
    let first = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| u64::try_from(d.as_micros()).unwrap_or(u64::MAX));
    Ok(Some(crate::auth::Signer::new(key, first)))
}

/// The ticket `--v2x-ticket` names, with its key.
pub(super) fn ticket(a: &Args) -> Result<Option<v2x::security::Credential>> {
    let Some(cert) = &a.v2x_ticket else {
        return Ok(None);
    };
    let key = a
        .v2x_ticket_key
        .clone()
        .unwrap_or_else(|| cert.with_file_name(crate::auth::pki::TICKET_KEY));
    crate::auth::pki::load_credential(cert, &key)
        .map(Some)
        .context("--v2x-ticket")
}
