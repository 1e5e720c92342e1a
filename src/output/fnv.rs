//! FNV-1a 64 (Fowler–Noll–Vo): a checksum against truncation and bit rot, not a
//! cryptographic hash. Used by the checkpoints and by `build.rs`, which takes
//! this file in by its path for the sources' hash.

/// Offset basis (the hash of no bytes).
pub const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
/// FNV prime.
pub const PRIME: u64 = 0x0000_0100_0000_01b3;

/// The hash `h` continued over `bytes` (from [`OFFSET`]: the hash of `bytes`).
pub fn continue_over(h: u64, bytes: &[u8]) -> u64 {
    bytes.iter().fold(h, |h, &b| (h ^ u64::from(b)).wrapping_mul(PRIME))
}
