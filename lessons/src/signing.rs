//! What the signed-SPaT lesson needs of the curve: an RSU's key pair, a
//! signature over a message's bytes, and its check (ed25519, RFC 8032, as
//! the project's RSU signs). The lesson is the decision around it: which
//! signed messages a car may believe.

use ed25519_dalek::{Signer as _, SigningKey, Verifier as _, VerifyingKey};

/// An RSU's key pair.
#[derive(Debug, Clone)]
pub struct KeyPair(SigningKey);

/// An RSU's public key, as a car knows it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PublicKey(VerifyingKey);

impl KeyPair {
    /// A key pair made from `seed` (the same seed, the same keys: for
    /// tests; a real RSU draws its key from the OS, `station keys`).
    #[must_use]
    pub fn from_seed(seed: u8) -> Self {
        Self(SigningKey::from_bytes(&[seed; 32]))
    }

    #[must_use]
    pub fn public(&self) -> PublicKey {
        PublicKey(self.0.verifying_key())
    }

    /// The signature of `bytes`.
    #[must_use]
    pub fn sign(&self, bytes: &[u8]) -> [u8; 64] {
        self.0.sign(bytes).to_bytes()
    }
}

impl PublicKey {
    /// The key's 32 bytes (as the judge sends it to a lesson).
    #[must_use]
    pub fn to_bytes(&self) -> [u8; 32] {
        self.0.to_bytes()
    }

    /// The key of these 32 bytes, if they are one.
    #[must_use]
    pub fn from_slice(bytes: &[u8]) -> Option<Self> {
        let b = <[u8; 32]>::try_from(bytes).ok()?;
        VerifyingKey::from_bytes(&b).ok().map(Self)
    }
}

/// Whether `signature` is `key`'s over `bytes`.
#[must_use]
pub fn verifies(key: &PublicKey, bytes: &[u8], signature: &[u8; 64]) -> bool {
    key.0
        .verify(bytes, &ed25519_dalek::Signature::from_bytes(signature))
        .is_ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_signature_verifies_only_its_bytes_and_key() {
        let (k, other) = (KeyPair::from_seed(1), KeyPair::from_seed(2));
        let sig = k.sign(b"green 12.0");
        assert!(verifies(&k.public(), b"green 12.0", &sig));
        assert!(!verifies(&k.public(), b"green 13.0", &sig));
        assert!(!verifies(&other.public(), b"green 12.0", &sig));
    }
}
