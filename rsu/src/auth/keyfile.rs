//! The key files: `spat.key` (the RSU's secret key, 32 bytes in hex, mode
//! 0600) and `spat.pub` (its public key, 32 bytes in hex, for the cars).
//! Errors name the file and what is wrong with it, never its contents.

use std::fs;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use ed25519_dalek::{SigningKey, VerifyingKey};

use super::{hex, key_id, unhex};

/// The secret key's file name in a key directory.
pub const SECRET_FILE: &str = "spat.key";
/// The public key's file name in a key directory.
pub const PUBLIC_FILE: &str = "spat.pub";

/// What went wrong with a key file.
#[derive(Debug, thiserror::Error)]
pub enum KeyError {
    // The reason in the message, not as a `source` too (said twice).
    #[error("{path}: {error}")]
    Io {
        path: PathBuf,
        error: std::io::Error,
    },
    #[error("{path}: expected {what} as 64 hex digits on one line")]
    Format { path: PathBuf, what: &'static str },
    #[error(
        "{path}: mode {mode:04o} lets other users read the RSU's signing key; `chmod 600 {path}`"
    )]
    Exposed { path: PathBuf, mode: u32 },
    #[error("{path}: already exists; a new key pair would lock out every car that has the old public key (remove it first if that is what you want)")]
    Exists { path: PathBuf },
    #[error("{path}: {what} is not a valid ed25519 public key")]
    BadKey { path: PathBuf, what: &'static str },
    #[error("the operating system's random source failed: {0}")]
    Random(getrandom::Error),
    #[error("{path}: not a usable IEEE 1609.2 certificate: {why}")]
    Certificate { path: PathBuf, why: String },
}

pub(crate) fn io(path: &Path) -> impl FnOnce(std::io::Error) -> KeyError + '_ {
    move |error| KeyError::Io {
        path: path.to_owned(),
        error,
    }
}

fn read_32(path: &Path, what: &'static str) -> Result<[u8; 32], KeyError> {
    let text = fs::read_to_string(path).map_err(io(path))?;
    unhex(text.trim())
        .and_then(|b| <[u8; 32]>::try_from(b).ok())
        .ok_or_else(|| KeyError::Format {
            path: path.to_owned(),
            what,
        })
}

/// A secret key file's 32 bytes (`what` names the key in errors).
/// Refused if group or others may read the file.
pub(crate) fn read_secret_32(path: &Path, what: &'static str) -> Result<[u8; 32], KeyError> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt as _;
        let mode = fs::metadata(path).map_err(io(path))?.permissions().mode() & 0o777;
        if mode & 0o077 != 0 {
            return Err(KeyError::Exposed {
                path: path.to_owned(),
                mode,
            });
        }
    }
    read_32(path, what)
}

/// The RSU's signing key. Refused if group or others may read the file.
pub fn load_secret(path: &Path) -> Result<SigningKey, KeyError> {
    let mut bytes = read_secret_32(path, "the secret key")?;
    let key = SigningKey::from_bytes(&bytes);
    bytes.fill(0);
    Ok(key)
}

/// A car's copy of the RSU's public key.
pub fn load_public(path: &Path) -> Result<VerifyingKey, KeyError> {
    let bytes = read_32(path, "the public key")?;
    VerifyingKey::from_bytes(&bytes).map_err(|_| KeyError::BadKey {
        path: path.to_owned(),
        what: "the public key",
    })
}

pub(crate) fn write_new(path: &Path, text: &str, mode: u32) -> Result<(), KeyError> {
    write_new_bytes(path, text.as_bytes(), mode)
}

/// A new file of `bytes` with `mode`; refused if it exists.
pub(crate) fn write_new_bytes(path: &Path, bytes: &[u8], mode: u32) -> Result<(), KeyError> {
    let mut o = fs::OpenOptions::new();
    o.write(true).create_new(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt as _;
        o.mode(mode);
    }
    #[cfg(not(unix))]
    let _ = mode;
    let mut f = o.open(path).map_err(|e| {
        if e.kind() == std::io::ErrorKind::AlreadyExists {
            KeyError::Exists {
                path: path.to_owned(),
            }
        } else {
            io(path)(e)
        }
    })?;
    f.write_all(bytes)
        .and_then(|()| f.sync_all())
        .map_err(io(path))
}

/// What `rsu keygen DIR` made.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Generated {
    pub secret: PathBuf,
    pub public: PathBuf,
    pub key_id: String,
}

/// A new key pair in `dir` (made if missing): `spat.key` (0600) and
/// `spat.pub` (0644). Refuses to replace an existing key.
pub fn generate_into(dir: &Path) -> Result<Generated, KeyError> {
    fs::create_dir_all(dir).map_err(io(dir))?;
    let secret = dir.join(SECRET_FILE);
    let public = dir.join(PUBLIC_FILE);
    for p in [&secret, &public] {
        if p.exists() {
            return Err(KeyError::Exists { path: p.clone() });
        }
    }
    let key = super::generate().map_err(KeyError::Random)?;
    let verifying = key.verifying_key();
    write_new(&secret, &format!("{}\n", hex(key.as_bytes())), 0o600)?;
    write_new(&public, &format!("{}\n", hex(verifying.as_bytes())), 0o644)?;
    Ok(Generated {
        secret,
        public,
        key_id: key_id(&verifying),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmp(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("rsu-keys-{}-{name}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        d
    }

    #[test]
    fn generated_keys_load_and_sign_for_each_other() {
        let d = tmp("pair");
        let g = generate_into(&d).unwrap();
        let secret = load_secret(&g.secret).unwrap();
        let public = load_public(&g.public).unwrap();
        assert_eq!(secret.verifying_key(), public);
        assert_eq!(key_id(&public), g.key_id);
        // Never twice into the same folder.
        let again = generate_into(&d).unwrap_err().to_string();
        assert!(again.contains("already exists"), "{again}");
        fs::remove_dir_all(&d).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn a_readable_secret_is_refused_without_printing_it() {
        use std::os::unix::fs::PermissionsExt as _;
        let d = tmp("exposed");
        let g = generate_into(&d).unwrap();
        let text = fs::read_to_string(&g.secret).unwrap();
        fs::set_permissions(&g.secret, fs::Permissions::from_mode(0o644)).unwrap();
        let err = load_secret(&g.secret).unwrap_err().to_string();
        assert!(err.contains("mode 0644"), "{err}");
        assert!(err.contains("chmod 600"), "{err}");
        assert!(!err.contains(text.trim()), "{err}");
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn a_damaged_key_file_is_named() {
        let d = tmp("bad");
        fs::create_dir_all(&d).unwrap();
        let p = d.join(PUBLIC_FILE);
        fs::write(&p, "not a key\n").unwrap();
        let err = load_public(&p).unwrap_err().to_string();
        assert!(
            err.contains("spat.pub: expected the public key as 64 hex digits"),
            "{err}"
        );
        let err = load_public(&d.join("missing.pub")).unwrap_err().to_string();
        assert!(err.contains("missing.pub"), "{err}");
        fs::remove_dir_all(&d).unwrap();
    }
}
