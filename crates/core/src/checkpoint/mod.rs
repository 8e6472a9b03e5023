//! Checkpoints: the whole evolving state of a run, written now and then so
//! that a killed or stopped run can be resumed and end bit for bit as if it
//! had never stopped.
//!
//! - **What is saved** ([`Checkpointable`], one impl per component, each in
//!   its own named section of the file): the particle store in its
//!   *internal* order (the neighbour search re-sorts it; `id` keeps the
//!   permutation), every array included; the positions at the last
//!   neighbour rebuild and the rebuild count; the contact history
//!   (tangential and rolling springs, last rolling torques) of every law class, through the
//!   public [`crate::contact::history`] save/restore, keyed by pair; step,
//!   time, dt, the energy books, the last step's contact sums, the guards'
//!   warnings and counters; the projectile (rigid: body, last force and
//!   torque, candidates with their histories, candidate-build reference,
//!   trajectory samples and sampling clock; deformable: the FE state, wall
//!   forces and, coupled to particles, the surface candidates with their
//!   histories and the nodes' contact forces); and the run driver's records
//!   (history rows, snapshot series, next due times). The engine uses no
//!   random numbers in the time loop (bed generation happens before it).
//! - **What is rebuilt**: the Verlet lists, from the saved rebuild positions
//!   and in the saved particle order, are exactly the lists the running
//!   engine holds (same cells, same sort, same partners), and the saved
//!   history is put back into them: no extra rebuild, no re-sort.
//!   Everything else the engine derives (materials, laws, walls, dt) comes
//!   from the scene, which must be the one that wrote the checkpoint.
//! - **Scene fingerprint**: SHA-256 of the scene (as parsed, with
//!   `simulation.threads` and `output.dir` left out: results do not depend
//!   on them) and of the assembled initial particle state (so a changed
//!   particle file or bed file counts as a changed scene). A checkpoint
//!   from another scene is refused.
//! - **File** ([`file`]): `DIR/checkpoint/state.bin`, written atomically
//!   (temporary, `fsync`, rename), so the previous checkpoint stays whole
//!   until the new one has replaced it; a trailing SHA-256 of the content
//!   catches a truncated or damaged file.
//!
//! A new component with evolving state (e.g. a new projectile kind)
//! implements [`Checkpointable`] for its state and adds its section
//! (`crates/core/src/sim/checkpoint.rs`).

pub mod codec;
mod components;
pub mod file;

pub use codec::{Decoder, Encoder};
pub use file::{CheckpointFile, CHECKPOINT_DIR, CHECKPOINT_FILE};

use crate::particles::ParticleStore;
use crate::scene::Scene;
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

/// A component whose evolving state goes into a checkpoint.
pub trait Checkpointable {
    /// Appends the state to `e`.
    fn save_state(&self, e: &mut Encoder);
    /// Reads the state written by [`Self::save_state`] back into `self`
    /// (which was assembled from the same scene).
    fn restore_state(&mut self, d: &mut Decoder) -> Result<(), CheckpointError>;
}

/// Why a checkpoint could not be written, found, read or used.
#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    /// The directory to resume from does not exist or is not a directory.
    #[error("cannot resume from {dir}: {why}; name the output directory of the run to resume (--resume DIR)")]
    NoDirectory {
        /// The directory named.
        dir: PathBuf,
        /// "does not exist" / "is not a directory".
        why: &'static str,
    },
    /// The directory holds no checkpoint.
    #[error("no checkpoint in {dir}: {} does not exist; a run writes checkpoints only with [output] checkpoint_interval > 0 (start a fresh run without --resume)", .dir.join(CHECKPOINT_DIR).join(CHECKPOINT_FILE).display())]
    Missing {
        /// The directory named.
        dir: PathBuf,
    },
    /// The file is truncated or damaged.
    #[error("checkpoint {path} is damaged ({reason}); it cannot be resumed: start a fresh run, or restore the file")]
    Damaged {
        /// The checkpoint file.
        path: PathBuf,
        /// What is wrong with it.
        reason: String,
    },
    /// The file was written by another format version.
    #[error("checkpoint {path} has format version {found}; this soilpen reads version {expected}: resume with the soilpen that wrote it, or start a fresh run")]
    Version {
        /// The checkpoint file.
        path: PathBuf,
        /// Version in the file.
        found: u32,
        /// Version this build reads.
        expected: u32,
    },
    /// The scene differs from the one that wrote the checkpoint.
    #[error("checkpoint {path} was written by a different scene (its inputs, particle or bed files differ: fingerprint {found} here {expected}); resume with the unchanged scene that wrote it, or start a fresh run into another directory")]
    SceneChanged {
        /// The checkpoint file.
        path: PathBuf,
        /// Fingerprint stored in the checkpoint (hex, shortened).
        found: String,
        /// Fingerprint of the scene given (hex, shortened).
        expected: String,
    },
    /// The checkpoint does not fit the assembled simulation (sizes, dt, sections).
    #[error("checkpoint does not fit this scene: {0}")]
    Mismatch(String),
    /// Reading or writing the file failed.
    #[error("cannot {action} checkpoint {path}: {source}")]
    Io {
        /// "read" / "write".
        action: &'static str,
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
}

impl CheckpointError {
    /// Names `path` in a [`CheckpointError::Damaged`] raised while decoding.
    pub fn at(self, path: &Path) -> Self {
        match self {
            CheckpointError::Damaged { reason, .. } => CheckpointError::Damaged {
                path: path.to_path_buf(),
                reason,
            },
            other => other,
        }
    }
}

/// The scene fingerprint (see the module doc): `scene` as parsed and the
/// initial particles of `particles` (input order, before any step).
pub fn fingerprint(scene: &Scene, particles: &ParticleStore) -> [u8; 32] {
    let mut s = scene.clone();
    s.simulation.threads = 0;
    s.output.dir = None;
    let mut h = Sha256::new();
    // Serialising a parsed scene cannot fail (plain data, string keys); an
    // empty text would still leave the particle state in the hash.
    h.update(serde_json::to_vec(&s).unwrap_or_default());
    let mut e = Encoder::new();
    e.v3s(&particles.position);
    e.v3s(&particles.velocity);
    e.v3s(&particles.angular_velocity);
    e.f64s(&particles.radius);
    e.f64s(&particles.mass);
    e.u32s(&particles.material);
    h.update(e.into_bytes());
    h.finalize().into()
}

/// Lower-case hex of a fingerprint, first 16 characters (for messages).
pub fn short_hex(f: &[u8; 32]) -> String {
    crate::output::digest::hex(&f[..8])
}
