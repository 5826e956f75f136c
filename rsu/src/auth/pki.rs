//! The lot's PKI on disk ([`v2x::security`] has the logic): in a keys
//! folder, beside the SPaT pair,
//!
//! - `lot-root.key` (the root's P-256 secret, 64 hex digits, mode 0600)
//!   and `lot-root.cert` (its self-signed certificate, COER): the root
//!   stays on the instructor's laptop;
//! - `rsu-ticket.key` (0600) and `rsu-ticket.cert`: the RSU's
//!   authorization ticket, issued by the root, for the RSU's `--v2x-ticket`;
//! - each car needs `lot-root.cert` only (`vehicle --v2x-root`).
//!
//! Certificates are files of COER bytes, as other C-ITS tools keep them
//! (`tshark`'s dissector and `rasn-its` read them as they are). Errors
//! name the file and what is wrong with it, never a secret.

use std::path::{Path, PathBuf};

use v2x::security::{Credential, Subject};

use super::keyfile::{self, KeyError};

pub const ROOT_KEY: &str = "lot-root.key";
pub const ROOT_CERT: &str = "lot-root.cert";
pub const TICKET_KEY: &str = "rsu-ticket.key";
pub const TICKET_CERT: &str = "rsu-ticket.cert";

fn cert_error(path: &Path, e: &v2x::V2xError) -> KeyError {
    KeyError::Certificate {
        path: path.to_owned(),
        why: e.to_string(),
    }
}

/// A P-256 key from the OS's random source.
fn new_key() -> Result<p256::ecdsa::SigningKey, KeyError> {
    loop {
        let mut seed = [0u8; 32];
        getrandom::getrandom(&mut seed).map_err(KeyError::Random)?;
        let key = v2x::security::key_from_bytes(&seed);
        seed.fill(0);
        if let Some(k) = key {
            return Ok(k);
        }
    }
}

/// A certificate file's COER, checked to decode as one.
pub fn load_certificate(path: &Path) -> Result<Vec<u8>, KeyError> {
    let coer = std::fs::read(path).map_err(keyfile::io(path))?;
    v2x::security::cert::decode(&coer).map_err(|e| cert_error(path, &e))?;
    Ok(coer)
}

/// A credential: the certificate at `cert` and the secret at `key`
/// (refused if others may read it, or if it is not the certificate's).
pub fn load_credential(cert: &Path, key: &Path) -> Result<Credential, KeyError> {
    let coer = load_certificate(cert)?;
    let mut bytes = keyfile::read_secret_32(key, "a P-256 secret key")?;
    let secret = v2x::security::key_from_bytes(&bytes);
    bytes.fill(0);
    let secret = secret.ok_or_else(|| KeyError::BadKey {
        path: key.to_owned(),
        what: "a P-256 secret key",
    })?;
    let parsed = v2x::security::cert::decode(&coer).map_err(|e| cert_error(cert, &e))?;
    Credential::new(secret, parsed).map_err(|e| cert_error(cert, &e))
}

fn write_pair(
    dir: &Path,
    c: &Credential,
    key: &str,
    cert: &str,
) -> Result<(PathBuf, PathBuf), KeyError> {
    let (k, p) = (dir.join(key), dir.join(cert));
    for f in [&k, &p] {
        if f.exists() {
            return Err(KeyError::Exists { path: f.clone() });
        }
    }
    keyfile::write_new(&k, &format!("{}\n", super::hex(&c.secret_bytes())), 0o600)?;
    keyfile::write_new_bytes(&p, c.coer(), 0o644)?;
    Ok((k, p))
}

/// A new root in `dir`, named `name`, valid `hours` from `now_s`: its key
/// (0600) and certificate. Refuses to replace one: every car trusts it.
pub fn make_root(dir: &Path, name: &str, now_s: f64, hours: u16) -> Result<Credential, KeyError> {
    std::fs::create_dir_all(dir).map_err(keyfile::io(dir))?;
    let root = Credential::root(name, new_key()?, now_s, hours)
        .map_err(|e| cert_error(&dir.join(ROOT_CERT), &e))?;
    write_pair(dir, &root, ROOT_KEY, ROOT_CERT)?;
    Ok(root)
}

/// A new ticket for `subject` from the root in `dir`, valid `hours` from
/// `now_s`, written to `dir` as `rsu-ticket.key` and `rsu-ticket.cert`;
/// an old ticket there is replaced (a ticket is renewed, the root never).
pub fn issue_ticket(
    dir: &Path,
    subject: &Subject,
    now_s: f64,
    hours: u16,
) -> Result<Credential, KeyError> {
    let root = load_credential(&dir.join(ROOT_CERT), &dir.join(ROOT_KEY))?;
    let ticket = root
        .issue(subject, new_key()?, now_s, hours)
        .map_err(|e| cert_error(&dir.join(TICKET_CERT), &e))?;
    for f in [TICKET_KEY, TICKET_CERT] {
        let p = dir.join(f);
        if p.exists() {
            std::fs::remove_file(&p).map_err(keyfile::io(&p))?;
        }
    }
    write_pair(dir, &ticket, TICKET_KEY, TICKET_CERT)?;
    Ok(ticket)
}

#[cfg(test)]
mod tests {
    use super::*;

    const NOW: f64 = 1_797_604_927.0;

    fn tmp(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("rsu-pki-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    fn subject() -> Subject {
        Subject {
            station_id: 1,
            intersections: vec![1],
            psids: vec![137, 138],
        }
    }

    #[test]
    fn a_root_and_its_ticket_on_disk_load_as_made() {
        let d = tmp("made");
        let root = make_root(&d, "lot-root.test", NOW, 24 * 365).unwrap();
        let again = make_root(&d, "lot-root.test", NOW, 24)
            .unwrap_err()
            .to_string();
        assert!(again.contains("already exists"), "{again}");
        let ticket = issue_ticket(&d, &subject(), NOW, 24 * 7).unwrap();
        let back = load_credential(&d.join(TICKET_CERT), &d.join(TICKET_KEY)).unwrap();
        assert_eq!(back.coer(), ticket.coer());
        assert_eq!(back.facts().issuer, Some(root.facts().id));
        // Renewed: a new ticket replaces the old.
        let renewed = issue_ticket(&d, &subject(), NOW + 60.0, 24 * 7).unwrap();
        assert_ne!(renewed.coer(), ticket.coer());
        assert_eq!(
            load_certificate(&d.join(TICKET_CERT)).unwrap(),
            renewed.coer()
        );
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn secrets_are_private_and_files_that_are_not_certificates_are_named() {
        use std::os::unix::fs::PermissionsExt as _;
        let d = tmp("private");
        make_root(&d, "lot-root.test", NOW, 24).unwrap();
        let mode = |f: &str| std::fs::metadata(d.join(f)).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(ROOT_KEY), 0o600);
        assert_eq!(mode(ROOT_CERT), 0o644);
        std::fs::write(d.join("junk.cert"), b"not a certificate").unwrap();
        let err = load_certificate(&d.join("junk.cert"))
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("junk.cert") && err.contains("certificate"),
            "{err}"
        );
        // The root's certificate with a key that is not its own.
        std::fs::write(d.join("other.key"), format!("{}\n", "07".repeat(32))).unwrap();
        std::fs::set_permissions(d.join("other.key"), std::fs::Permissions::from_mode(0o600))
            .unwrap();
        let err = load_credential(&d.join(ROOT_CERT), &d.join("other.key"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("not the one"), "{err}");
        std::fs::remove_dir_all(&d).unwrap();
    }
}
