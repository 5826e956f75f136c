//! The lot's SPaT key pair: the pair a launch names, checked, or the one
//! the station makes on a lot launch's first start. With a broadcast, the
//! lot's PKI beside it (IEEE 1609.2: a root, and the RSU's ticket, renewed
//! before it runs out).

use std::path::{Path, PathBuf};

use anyhow::{anyhow, bail, Result};

use super::{Launch, LaunchFile};

/// The key pair: both readable, the secret private to its owner, and the
/// public key the secret's own.
fn check_keys(secret: &Path, public: &Path, source: &str) -> Result<(PathBuf, PathBuf)> {
    let (secret, public) = (secret.to_owned(), public.to_owned());
    let key = rsu::auth::keyfile::load_secret(&secret)
        .map_err(|e| anyhow!("{source}: security.spat_key: {e}"))?;
    let public_key = rsu::auth::keyfile::load_public(&public)
        .map_err(|e| anyhow!("{source}: security.spat_pubkey: {e}"))?;
    if key.verifying_key() != public_key {
        bail!(
            "{source}: security.spat_pubkey: {} is not the public key of {} (key ids {} and {})",
            public.display(),
            secret.display(),
            rsu::auth::key_id(&public_key),
            rsu::auth::key_id(&key.verifying_key())
        );
    }
    Ok((secret, public))
}

/// A SPaT key pair's files: the secret and the public key.
pub type KeyPair = (PathBuf, PathBuf);

/// A launch's SPaT keys: the pair it names (checked), or for the real lot
/// the folder a pair is to be made in; neither in a simulated lot without
/// keys or with `allow_unsigned`.
pub(super) fn security(
    file: &LaunchFile,
    dir: Option<&Path>,
    source: &str,
) -> Result<(Option<KeyPair>, Option<PathBuf>)> {
    let resolve = |p: &Path| match dir {
        Some(d) if p.is_relative() => d.join(p),
        _ => p.to_owned(),
    };
    let k = file.security.clone().unwrap_or_default();
    match (&k.spat_key, &k.spat_pubkey) {
        (Some(secret), Some(public)) => {
            if k.allow_unsigned {
                bail!("{source}: security.allow_unsigned: true with a key pair: the lot signs with it, or runs unsigned; leave one out");
            }
            Ok((
                Some(check_keys(&resolve(secret), &resolve(public), source)?),
                None,
            ))
        }
        (Some(_), None) => {
            bail!("{source}: security.spat_pubkey: missing (the cars' key, beside spat_key)")
        }
        (None, Some(_)) => {
            bail!("{source}: security.spat_key: missing (the RSU's key, beside spat_pubkey)")
        }
        (None, None) if file.sim.is_some() || k.allow_unsigned => Ok((None, None)),
        (None, None) => {
            let folder = k.keys_dir.as_deref().map_or_else(
                || {
                    dir.unwrap_or_else(|| Path::new("."))
                        .join(format!("{}-keys", file.name))
                },
                resolve,
            );
            Ok((None, Some(folder)))
        }
    }
}

/// The key files of a folder of keys (`rsu keygen DIR`'s names).
pub(super) fn key_files(folder: &Path) -> (PathBuf, PathBuf) {
    (
        folder.join(rsu::auth::keyfile::SECRET_FILE),
        folder.join(rsu::auth::keyfile::PUBLIC_FILE),
    )
}

/// How long the station's tickets are valid, h (a week: renewed on the
/// first start with less than [`RENEW_WITHIN_S`] left).
pub const TICKET_HOURS: u16 = 24 * 7;
/// A ticket with less than this left is renewed at start, s.
pub const RENEW_WITHIN_S: f64 = 86_400.0;
/// How long a root the station makes is valid, h (five years).
pub const ROOT_HOURS: u16 = 24 * 365 * 5;

/// Where a launch's PKI lives: with no broadcast, or an unsigned lot,
/// nowhere; a lot's beside its SPaT keys; a simulation's in the temporary
/// folder, one per user and scenario (made once, then taken from there).
pub(super) fn pki_folder(
    file: &LaunchFile,
    keys: Option<&KeyPair>,
    keys_to_make: Option<&Path>,
) -> Option<PathBuf> {
    if !matches!(file.light.v2x_group(), Ok(Some(_))) {
        return None;
    }
    if let Some((secret, _)) = keys {
        return Some(secret.parent().unwrap_or(Path::new(".")).to_owned());
    }
    if let Some(folder) = keys_to_make {
        return Some(folder.to_owned());
    }
    if file.security.as_ref().is_some_and(|s| s.allow_unsigned) || file.sim.is_none() {
        return None;
    }
    let user = std::env::var("USER").unwrap_or_else(|_| "user".to_owned());
    Some(std::env::temp_dir().join(format!("station-{user}-{}-pki", file.name)))
}

fn wall_s() -> f64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64())
}

impl Launch {
    /// What the RSU's ticket must say: station 1 (the broadcast's), every
    /// intersection of the course, SPATEM and MAPEM.
    #[must_use]
    pub fn ticket_subject(&self) -> v2x::security::Subject {
        let n = u16::try_from(self.course.intersections.len()).unwrap_or(u16::MAX);
        v2x::security::Subject {
            station_id: 1,
            intersections: (1..=n).collect(),
            psids: vec![v2x::security::PSID_SPATEM, v2x::security::PSID_MAPEM],
        }
    }

    /// The lot's PKI in `dir`: the root made if there is none; the ticket
    /// issued if there is none, if it runs out within a day, or if it
    /// speaks for another subject. What was made, for the operator.
    fn ensure_pki(&self, dir: &Path) -> Result<Vec<String>> {
        use rsu::auth::pki;
        let mut said = Vec::new();
        let now = wall_s();
        let root = dir.join(pki::ROOT_CERT);
        if !root.exists() {
            let r = pki::make_root(
                dir,
                &format!("lot-root.{}", self.file.name),
                now - 60.0,
                ROOT_HOURS,
            )
            .map_err(|e| anyhow!("{}: making the lot's root: {e}", self.source))?;
            said.push(format!(
                "made the lot's root certificate {} ({}): each car of the broadcast needs it",
                root.display(),
                v2x::security::hex(&r.facts().id)
            ));
        }
        let subject = self.ticket_subject();
        let current =
            pki::load_credential(&dir.join(pki::TICKET_CERT), &dir.join(pki::TICKET_KEY)).ok();
        let fit = current.as_ref().is_some_and(|t| {
            let f = t.facts();
            f.valid_at(now)
                && f.end_s - now > RENEW_WITHIN_S
                && f.speaks_for() == Some((subject.station_id, subject.intersections.clone()))
                && f.psids == subject.psids
                && pki::load_certificate(&root)
                    .is_ok_and(|r| f.issuer == Some(v2x::security::hashed_id8(&r)))
        });
        if !fit {
            let t = pki::issue_ticket(dir, &subject, now - 60.0, TICKET_HOURS)
                .map_err(|e| anyhow!("{}: issuing the RSU's ticket: {e}", self.source))?;
            said.push(format!("issued the RSU's ticket {}", t.facts().summary()));
        }
        Ok(said)
    }

    /// The RSU's ticket and the cars' root, when the broadcast is secured.
    #[must_use]
    pub fn pki_files(&self) -> Option<(PathBuf, PathBuf, PathBuf)> {
        self.pki.as_ref().map(|d| {
            (
                d.join(rsu::auth::pki::TICKET_CERT),
                d.join(rsu::auth::pki::TICKET_KEY),
                d.join(rsu::auth::pki::ROOT_CERT),
            )
        })
    }

    /// The key pair a lot launch signs with, made on its first start in
    /// the folder it names (the secret 0600) and taken from there after;
    /// what the operator should know about it (a new pair's key id and
    /// where the cars' key is), if anything.
    pub fn ensure_keys(&mut self) -> Result<Option<String>> {
        let made = self.ensure_spat_keys()?;
        let Some(dir) = self.pki.clone() else {
            return Ok(made);
        };
        let mut said: Vec<String> = made.into_iter().collect();
        said.extend(self.ensure_pki(&dir)?);
        Ok((!said.is_empty()).then(|| said.join("; ")))
    }

    fn ensure_spat_keys(&mut self) -> Result<Option<String>> {
        let Some(folder) = self.keys_to_make.clone() else {
            return Ok(None);
        };
        let (secret, public) = key_files(&folder);
        let made = if !secret.exists() && !public.exists() {
            let g = rsu::auth::keyfile::generate_into(&folder)
                .map_err(|e| anyhow!("{}: making the SPaT key pair: {e}", self.source))?;
            Some(format!(
                "made the lot's SPaT key pair in {} (key id {}): each car needs {} (the same path, or --spat-pubkey)",
                folder.display(),
                g.key_id,
                g.public.display()
            ))
        } else {
            None
        };
        self.keys = Some(check_keys(&secret, &public, &self.source)?);
        self.keys_to_make = None;
        Ok(made)
    }

    /// The pair the nodes sign and verify with. A lot launch whose pair
    /// was not made yet names where it will be: its nodes refuse to start
    /// without it, never run unsigned.
    pub(super) fn signing_keys(&self) -> Option<KeyPair> {
        self.spat_keys()
    }

    /// The lot key pair's files (secret, public), if the lot signs: the
    /// console signs the operator's all-stop with the secret.
    #[must_use]
    pub fn spat_keys(&self) -> Option<KeyPair> {
        self.keys
            .clone()
            .or_else(|| self.keys_to_make.as_deref().map(key_files))
    }
}
