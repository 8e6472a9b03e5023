//! The checkpoint file: `DIR/checkpoint/state.bin`.
//!
//! Layout (little-endian): the 16-byte magic `soilpen-ckpt\0\0\0\0`, the
//! format version (`u32`, [`VERSION`]), the scene fingerprint (32 bytes),
//! the step (`u64`) and time (`f64`) of the state, the number of sections
//! (`u32`), each section as its name and its bytes (length-prefixed, see
//! [`super::codec`]), then a SHA-256 of everything before it. Reading
//! checks the magic, the checksum (a truncated or altered file is refused
//! whole), then the version.
//!
//! Writing goes through [`crate::output::write_atomic`]: the new file is
//! complete and synced under a temporary name before it replaces the old
//! one, so a kill at any moment leaves the previous checkpoint readable
//! (and at worst a stale temporary, which [`remove_stale_temporaries`]
//! clears on the next resume).

use super::codec::{Decoder, Encoder};
use super::CheckpointError;
use crate::output::write_atomic;
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

/// Subdirectory of the output directory that holds the checkpoint.
pub const CHECKPOINT_DIR: &str = "checkpoint";
/// The checkpoint file in [`CHECKPOINT_DIR`].
pub const CHECKPOINT_FILE: &str = "state.bin";
/// Format version written and read by this build (2: contact histories
/// carry the largest overlap δ_max of the elastic–plastic normal law; 3:
/// the deformable projectile's section ends with its peak von Mises stress;
/// 4: then with its trajectory record, for the penetration measures; 5: its
/// energy books gain the bulk viscosity's work, six values; 6: the particle
/// energy books carry the crushing dissipation, the engine section the
/// crush events; 7: the particles are saved in the cell order with the
/// grid's longest axis slowest, [`crate::neighbors::cell_list`]).
pub const VERSION: u32 = 7;
const MAGIC: &[u8; 16] = b"soilpen-ckpt\0\0\0\0";
const HEADER: usize = 16 + 4 + 32 + 8 + 8 + 4;

/// A checkpoint in memory: header values and named sections.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckpointFile {
    /// Scene fingerprint ([`super::fingerprint`]).
    pub fingerprint: [u8; 32],
    /// Step count of the state.
    pub step: u64,
    /// Simulated time of the state \[s\].
    pub time: f64,
    sections: Vec<(String, Vec<u8>)>,
}

impl CheckpointFile {
    /// An empty checkpoint of the state at `step`, `time`.
    pub fn new(fingerprint: [u8; 32], step: u64, time: f64) -> Self {
        Self {
            fingerprint,
            step,
            time,
            sections: Vec::new(),
        }
    }

    /// Adds a section (names are unique; a second one replaces the first).
    pub fn add(&mut self, name: &str, e: Encoder) {
        self.sections.retain(|s| s.0 != name);
        self.sections.push((name.to_string(), e.into_bytes()));
    }

    /// Whether a section of that name is present.
    pub fn has(&self, name: &str) -> bool {
        self.sections.iter().any(|s| s.0 == name)
    }

    /// A decoder over section `name`.
    pub fn section(&self, name: &str) -> Result<Decoder<'_>, CheckpointError> {
        self.sections
            .iter()
            .find(|s| s.0 == name)
            .map(|s| Decoder::new(&s.1, name))
            .ok_or_else(|| {
                CheckpointError::Mismatch(format!(
                    "it has no \"{name}\" section (sections: {}); the scene that wrote it had other components",
                    self.sections.iter().map(|s| s.0.as_str()).collect::<Vec<_>>().join(", ")
                ))
            })
    }

    /// Names of the sections, in file order.
    pub fn section_names(&self) -> Vec<&str> {
        self.sections.iter().map(|s| s.0.as_str()).collect()
    }

    /// The file's bytes (see the module doc).
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut e = Encoder::new();
        e.u32(VERSION);
        let mut b = MAGIC.to_vec();
        b.extend(e.into_bytes());
        b.extend_from_slice(&self.fingerprint);
        let mut e = Encoder::new();
        e.u64(self.step);
        e.f64(self.time);
        e.u32(self.sections.len() as u32);
        for (name, bytes) in &self.sections {
            e.str(name);
            e.bytes(bytes);
        }
        b.extend(e.into_bytes());
        let sum: [u8; 32] = Sha256::digest(&b).into();
        b.extend_from_slice(&sum);
        b
    }

    /// Parses the bytes of file `path` (named in errors).
    pub fn from_bytes(b: &[u8], path: &Path) -> Result<Self, CheckpointError> {
        let damaged = |reason: String| CheckpointError::Damaged {
            path: path.to_path_buf(),
            reason,
        };
        if b.len() < MAGIC.len() || &b[..MAGIC.len()] != MAGIC {
            return Err(damaged("it is not a soilpen checkpoint (no magic)".into()));
        }
        if b.len() < HEADER + 32 {
            return Err(damaged(format!(
                "only {} bytes: truncated (a checkpoint has at least {})",
                b.len(),
                HEADER + 32
            )));
        }
        let (body, sum) = b.split_at(b.len() - 32);
        let want: [u8; 32] = Sha256::digest(body).into();
        if want != sum {
            return Err(damaged(
                "checksum mismatch: the file is truncated or was altered".into(),
            ));
        }
        let mut d = Decoder::new(&body[MAGIC.len()..], "header");
        let version = d.u32().map_err(|e| e.at(path))?;
        if version != VERSION {
            return Err(CheckpointError::Version {
                path: path.to_path_buf(),
                found: version,
                expected: VERSION,
            });
        }
        let mut fingerprint = [0u8; 32];
        fingerprint.copy_from_slice(&body[MAGIC.len() + 4..MAGIC.len() + 36]);
        let mut d = Decoder::new(&body[MAGIC.len() + 36..], "header");
        let read = |d: &mut Decoder| -> Result<Self, CheckpointError> {
            let step = d.u64()?;
            let time = d.f64()?;
            let n = d.u32()?;
            let mut sections = Vec::new();
            for _ in 0..n {
                let name = d.str()?;
                sections.push((name, d.bytes()?));
            }
            d.finish()?;
            Ok(Self {
                fingerprint,
                step,
                time,
                sections,
            })
        };
        read(&mut d).map_err(|e| e.at(path))
    }
}

/// `dir/checkpoint/state.bin`.
pub fn path_in(dir: &Path) -> PathBuf {
    dir.join(CHECKPOINT_DIR).join(CHECKPOINT_FILE)
}

/// Writes `file` into output directory `dir` atomically (see the module doc).
pub fn write(dir: &Path, file: &CheckpointFile) -> Result<(), CheckpointError> {
    let sub = dir.join(CHECKPOINT_DIR);
    let io = |path: &Path, source| CheckpointError::Io {
        action: "write",
        path: path.to_path_buf(),
        source,
    };
    std::fs::create_dir_all(&sub).map_err(|e| io(&sub, e))?;
    let path = sub.join(CHECKPOINT_FILE);
    write_atomic(&path, &file.to_bytes()).map_err(|e| io(&path, e))
}

/// Reads the checkpoint of output directory `dir`.
pub fn read(dir: &Path) -> Result<CheckpointFile, CheckpointError> {
    if !dir.exists() {
        return Err(CheckpointError::NoDirectory {
            dir: dir.to_path_buf(),
            why: "it does not exist",
        });
    }
    if !dir.is_dir() {
        return Err(CheckpointError::NoDirectory {
            dir: dir.to_path_buf(),
            why: "it is not a directory",
        });
    }
    let path = path_in(dir);
    if !path.is_file() {
        return Err(CheckpointError::Missing {
            dir: dir.to_path_buf(),
        });
    }
    let bytes = std::fs::read(&path).map_err(|source| CheckpointError::Io {
        action: "read",
        path: path.clone(),
        source,
    })?;
    CheckpointFile::from_bytes(&bytes, &path)
}

/// Removes temporaries left in `dir/checkpoint` by a write that was killed
/// before its rename (names `.state.bin.tmp-*`, see [`write_atomic`]).
pub fn remove_stale_temporaries(dir: &Path) {
    let prefix = format!(".{CHECKPOINT_FILE}.tmp-");
    let Ok(entries) = std::fs::read_dir(dir.join(CHECKPOINT_DIR)) else {
        return;
    };
    for e in entries.flatten() {
        if e.file_name().to_string_lossy().starts_with(&prefix) {
            let _ = std::fs::remove_file(e.path());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> CheckpointFile {
        let mut f = CheckpointFile::new([7; 32], 1234, 0.25);
        let mut e = Encoder::new();
        e.f64s(&[1.0, -0.0, 3.5]);
        f.add("engine", e);
        f
    }

    #[test]
    fn a_file_round_trips_and_every_truncation_is_refused() {
        let f = sample();
        let b = f.to_bytes();
        let p = Path::new("x/state.bin");
        assert_eq!(CheckpointFile::from_bytes(&b, p).unwrap(), f);
        for n in 0..b.len() {
            let e = CheckpointFile::from_bytes(&b[..n], p).unwrap_err();
            assert!(matches!(e, CheckpointError::Damaged { .. }), "{n}: {e}");
        }
        let mut flipped = b.clone();
        flipped[40] ^= 1;
        let e = CheckpointFile::from_bytes(&flipped, p)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("checksum mismatch") && e.contains("x/state.bin"),
            "{e}"
        );
    }

    #[test]
    fn another_version_is_named() {
        let mut b = sample().to_bytes();
        b[16] = 9;
        let n = b.len() - 32;
        let sum: [u8; 32] = Sha256::digest(&b[..n]).into();
        b[n..].copy_from_slice(&sum);
        let e = CheckpointFile::from_bytes(&b, Path::new("s.bin"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("format version 9") && e.contains(&format!("version {VERSION}")),
            "{e}"
        );
    }
}
