//! Neighbour search: a cell list to find candidates, a Verlet list to keep them.
//!
//! At a rebuild ([`verlet::rebuild`]) particles are binned into cubic cells of
//! side `2 r_max + skin`, **re-sorted into cell order** (memory locality: the
//! neighbours of a particle sit close to it in every array), and each particle
//! `i` gets a half list of partners `j > i` (internal order) whose surfaces are
//! closer than the skin, plus the wall faces within the skin. The list stays
//! valid until some particle has moved more than half the skin since the
//! rebuild, which the integrator checks every step. Between rebuilds the
//! kernel runs on a tighter choice of those candidates ([`filter`]).

pub mod cell_list;
pub mod exclusion;
pub mod filter;
pub mod verlet;

pub use cell_list::CellList;
pub use verlet::{ContactBlock, ContactLists, BLOCK};
