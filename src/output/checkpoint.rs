//! Checkpoint files `DIR/checkpoints/checkpoint_SSSSSSSSSSSS.sph` (S: the step
//! number, zero-padded so that names sort by step), complete or absent: each is
//! written to a temporary name, fsynced, renamed, and the folder fsynced.
//!
//! Format (version [`FORMAT_VERSION`]), all integers little-endian:
//!
//! | bytes | content                                              |
//! |-------|------------------------------------------------------|
//! | 8     | magic [`MAGIC`] (`SPHCKPT` and a zero byte)          |
//! | 4     | format version (u32)                                 |
//! | 8     | payload length in bytes (u64)                        |
//! | 8     | FNV-1a 64 checksum of the payload (u64)              |
//! | n     | payload: the [`Checkpoint`] as JSON (UTF-8)          |
//!
//! The payload is serde JSON of whole structs (every field of `Particles`, of the
//! integrator's carried state and of the run loop's), so a new field is saved
//! without touching this file. f64 values round-trip bit for bit: serde_json
//! writes the shortest representation that parses back to the same bits and the
//! crate enables its `float_roundtrip` parser (tested below, including −0 and
//! subnormals). Non-finite numbers cannot occur: a checkpoint is only written
//! after a step whose state passed `state_check::check_state`.
//!
//! A file that is truncated, has a wrong magic, version, length or checksum, or
//! does not decode is *corrupt*: [`newest_valid`] skips it in favour of the next
//! older one. A file that decodes but was written by another code version or for
//! another case is *incompatible*: resuming refuses it (`crate::resume`).

use super::atomic::write_atomic;
use crate::error::{Result, SphError};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// First bytes of every checkpoint file.
pub const MAGIC: &[u8; 8] = b"SPHCKPT\0";
/// Version of the file layout above (not of the code).
pub const FORMAT_VERSION: u32 = 1;
/// Bytes before the payload: magic, version, length, checksum.
pub const HEADER_BYTES: usize = 8 + 4 + 8 + 8;
/// Folder of the checkpoints inside a run's output folder.
pub const DIR_NAME: &str = "checkpoints";
/// File-name prefix and extension of a checkpoint.
const PREFIX: &str = "checkpoint_";
const EXTENSION: &str = "sph";

/// The code that writes and may resume a checkpoint: the crate version plus
/// `+src.HASH`, the hash of the sources' contents the binary was built from
/// (`build.rs`: `src/`, `build.rs`, `Cargo.toml`, `Cargo.lock`), so that any
/// build of the same sources resumes it, whatever commit or work tree it came
/// from.
pub fn code_version() -> String {
    match option_env!("SPH_SOURCE_HASH") {
        Some(h) if !h.is_empty() => format!("{}+src.{h}", env!("CARGO_PKG_VERSION")),
        _ => env!("CARGO_PKG_VERSION").to_string(),
    }
}

/// FNV-1a 64 of `bytes` (`super::fnv`).
pub fn fnv1a(bytes: &[u8]) -> u64 {
    super::fnv::continue_over(super::fnv::OFFSET, bytes)
}

/// Everything a checkpoint holds. `S` is the resumable state (`resume::Saved`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint<S> {
    /// [`code_version`] of the writer.
    pub code_version: String,
    /// FNV-1a 64 (hex) of the case as used, without its `[checkpoint]` table.
    pub case_fingerprint: String,
    /// The case as used, without its `[checkpoint]` table (to name what differs).
    pub case: serde_json::Value,
    /// Steps taken when written.
    pub step: u64,
    /// The state to continue from.
    pub state: S,
}

/// The path of the checkpoint at `step` in the output folder `out`.
pub fn path_for(out: &Path, step: u64) -> PathBuf {
    out.join(DIR_NAME).join(format!("{PREFIX}{step:012}.{EXTENSION}"))
}

/// Encode a checkpoint as file bytes (header and payload).
pub fn encode<S: Serialize>(c: &Checkpoint<S>) -> std::result::Result<Vec<u8>, String> {
    let payload = serde_json::to_vec(c).map_err(|e| e.to_string())?;
    let mut bytes = Vec::with_capacity(HEADER_BYTES + payload.len());
    bytes.extend_from_slice(MAGIC);
    bytes.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    bytes.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    bytes.extend_from_slice(&fnv1a(&payload).to_le_bytes());
    bytes.extend_from_slice(&payload);
    Ok(bytes)
}

fn u64_at(bytes: &[u8], at: usize) -> u64 {
    let mut b = [0u8; 8];
    b.copy_from_slice(&bytes[at..at + 8]);
    u64::from_le_bytes(b)
}

/// Decode file bytes; the error says why the file is corrupt.
pub fn decode<S: for<'de> Deserialize<'de>>(bytes: &[u8]) -> std::result::Result<Checkpoint<S>, String> {
    if bytes.len() < HEADER_BYTES {
        return Err(format!("{} bytes, shorter than the {HEADER_BYTES}-byte header (truncated)", bytes.len()));
    }
    if &bytes[..8] != MAGIC {
        return Err("not a checkpoint (wrong magic bytes)".into());
    }
    let mut v = [0u8; 4];
    v.copy_from_slice(&bytes[8..12]);
    let version = u32::from_le_bytes(v);
    if version != FORMAT_VERSION {
        return Err(format!("format version {version}, this code reads version {FORMAT_VERSION}"));
    }
    let len = u64_at(bytes, 12);
    let payload = &bytes[HEADER_BYTES..];
    if payload.len() as u64 != len {
        return Err(format!("payload of {} bytes, the header says {len} (truncated)", payload.len()));
    }
    let sum = u64_at(bytes, 20);
    if fnv1a(payload) != sum {
        return Err("checksum mismatch (the file is damaged)".into());
    }
    serde_json::from_slice(payload).map_err(|e| format!("payload does not decode: {e}"))
}

/// Write a checkpoint into `out/checkpoints/` (complete or not at all), then
/// delete all but the newest `keep` (≥ 1) checkpoints. Returns its path.
pub fn write<S: Serialize>(out: &Path, c: &Checkpoint<S>, keep: usize) -> Result<PathBuf> {
    let dir = out.join(DIR_NAME);
    std::fs::create_dir_all(&dir).map_err(|e| SphError::io(&dir, e))?;
    let path = path_for(out, c.step);
    let bytes = encode(c).map_err(|e| SphError::io(&path, std::io::Error::other(e)))?;
    write_atomic(&path, &bytes)?;
    // the rename is durable once the folder's entry is on disk
    std::fs::File::open(&dir).and_then(|d| d.sync_all()).map_err(|e| SphError::io(&dir, e))?;
    let all = list(out)?;
    for (_, old) in all.iter().rev().skip(keep.max(1)) {
        std::fs::remove_file(old).map_err(|e| SphError::io(old, e))?;
    }
    Ok(path)
}

/// The checkpoint files in `out/checkpoints/` as (step, path), oldest first
/// (empty when the folder does not exist). Temporary files are not listed.
pub fn list(out: &Path) -> Result<Vec<(u64, PathBuf)>> {
    let dir = out.join(DIR_NAME);
    let rd = match std::fs::read_dir(&dir) {
        Ok(rd) => rd,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(SphError::io(&dir, e)),
    };
    let mut v: Vec<(u64, PathBuf)> = rd
        .filter_map(|e| e.ok())
        .filter_map(|e| {
            let name = e.file_name().into_string().ok()?;
            let step = name.strip_prefix(PREFIX)?.strip_suffix(&format!(".{EXTENSION}"))?.parse().ok()?;
            Some((step, e.path()))
        })
        .collect();
    v.sort();
    Ok(v)
}

/// Remove every checkpoint (and leftover temporary file) of `out`.
pub fn remove_all(out: &Path) -> Result<()> {
    let dir = out.join(DIR_NAME);
    match std::fs::remove_dir_all(&dir) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(SphError::io(&dir, e)),
    }
}

/// A checkpoint file that was skipped, and why.
#[derive(Debug, Clone)]
pub struct Skipped {
    pub path: PathBuf,
    pub reason: String,
}

/// The newest checkpoint of `out` that reads back intact, with the corrupt newer
/// ones that were skipped. `None` when there is none.
#[allow(clippy::type_complexity)]
pub fn newest_valid<S: for<'de> Deserialize<'de>>(out: &Path) -> Result<(Option<(PathBuf, Checkpoint<S>)>, Vec<Skipped>)> {
    let mut skipped = Vec::new();
    for (_, path) in list(out)?.into_iter().rev() {
        let read = std::fs::read(&path).map_err(|e| e.to_string()).and_then(|b| decode::<S>(&b));
        match read {
            Ok(c) => return Ok((Some((path, c)), skipped)),
            Err(reason) => skipped.push(Skipped { path, reason }),
        }
    }
    Ok((None, skipped))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Checkpoint<Vec<f64>> {
        let values = vec![
            0.0,
            -0.0,
            1.0 / 3.0,
            -2.5e-310, // subnormal
            f64::MIN_POSITIVE,
            f64::MAX,
            f64::MIN,
            f64::EPSILON,
            9.81,
            0.1 + 0.2,
            1.0e300 / 7.0,
            std::f64::consts::PI * 1e-17,
        ];
        Checkpoint { code_version: code_version(), case_fingerprint: "abc".into(), case: serde_json::json!({"a": 1}), step: 7, state: values }
    }

    #[test]
    fn the_code_version_names_the_sources_contents() {
        // built from this tree, whose sources build.rs can read
        let v = code_version();
        let hash = v.strip_prefix(concat!(env!("CARGO_PKG_VERSION"), "+src.")).unwrap_or_else(|| panic!("{v}"));
        assert!(hash.len() == 16 && hash.bytes().all(|b| b.is_ascii_hexdigit()), "{v}");
    }

    #[test]
    fn f64_round_trips_bit_for_bit() {
        let c = sample();
        let back: Checkpoint<Vec<f64>> = decode(&encode(&c).unwrap()).unwrap();
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&back.state), bits(&c.state));
        // a pseudo-random sweep over the bit patterns of finite doubles
        let mut x = 0x9e37_79b9_7f4a_7c15u64;
        let mut vals = Vec::new();
        while vals.len() < 20_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let v = f64::from_bits(x);
            if v.is_finite() {
                vals.push(v);
            }
        }
        let c = Checkpoint { state: vals, ..sample() };
        let back: Checkpoint<Vec<f64>> = decode(&encode(&c).unwrap()).unwrap();
        assert_eq!(bits(&back.state), bits(&c.state));
    }

    #[test]
    fn damage_is_detected() {
        let bytes = encode(&sample()).unwrap();
        for cut in [0, 5, HEADER_BYTES - 1, HEADER_BYTES, bytes.len() - 1] {
            assert!(decode::<Vec<f64>>(&bytes[..cut]).is_err(), "truncated to {cut}");
        }
        let mut flipped = bytes.clone();
        let last = flipped.len() - 2;
        flipped[last] ^= 1;
        assert!(decode::<Vec<f64>>(&flipped).unwrap_err().contains("checksum"));
        let mut magic = bytes.clone();
        magic[0] = b'X';
        assert!(decode::<Vec<f64>>(&magic).unwrap_err().contains("magic"));
        let mut version = bytes;
        version[8] = 99;
        assert!(decode::<Vec<f64>>(&version).unwrap_err().contains("format version"));
    }

    #[test]
    fn newest_valid_skips_corrupt_files_and_keep_prunes() {
        let out = std::env::temp_dir().join(format!("sph_ckpt_unit_{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&out);
        for step in [10, 20, 30] {
            write(&out, &Checkpoint { step, ..sample() }, 2).unwrap();
        }
        let steps: Vec<u64> = list(&out).unwrap().iter().map(|s| s.0).collect();
        assert_eq!(steps, vec![20, 30], "keeps the newest 2");
        std::fs::write(path_for(&out, 30), b"SPHCKPT\0garbage").unwrap();
        let (found, skipped) = newest_valid::<Vec<f64>>(&out).unwrap();
        assert_eq!(found.unwrap().1.step, 20);
        assert_eq!(skipped.len(), 1);
        remove_all(&out).unwrap();
        assert!(newest_valid::<Vec<f64>>(&out).unwrap().0.is_none());
        let _ = std::fs::remove_dir_all(&out);
    }
}
