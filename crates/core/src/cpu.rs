//! Which build of the hot loops runs: the baseline x86-64 one (SSE2) or one
//! compiled for AVX2, chosen at run time from what the CPU has.
//!
//! Both builds do the same IEEE operations in the same order (Rust never
//! fuses a multiply and an add by itself, and the wider registers only pack
//! independent lanes), so the state is bit-identical whichever runs; the
//! AVX2 build has twice the vector registers' width and three-operand
//! instructions, so fewer spills and moves (≈ 15 % fewer instructions in
//! the contact kernel). [`set_wide`] turns it off, for checks and timings.

use std::sync::atomic::{AtomicBool, Ordering};

static WIDE_OFF: AtomicBool = AtomicBool::new(false);

/// Whether the AVX2 builds of the hot loops run (the CPU has AVX2 and
/// [`set_wide`] did not turn them off).
#[inline]
pub fn wide() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        !WIDE_OFF.load(Ordering::Relaxed) && std::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Allows (`true`, the default) or forbids the AVX2 builds, process-wide.
pub fn set_wide(on: bool) {
    WIDE_OFF.store(!on, Ordering::Relaxed);
}
