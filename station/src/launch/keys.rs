//! The lot's SPaT key pair: the pair a launch names, checked, or the one
//! the station makes on a lot launch's first start.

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

impl Launch {
    /// The key pair a lot launch signs with, made on its first start in
    /// the folder it names (the secret 0600) and taken from there after;
    /// what the operator should know about it (a new pair's key id and
    /// where the cars' key is), if anything.
    pub fn ensure_keys(&mut self) -> Result<Option<String>> {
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
