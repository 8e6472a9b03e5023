//! The lane helpers: IEEE operations on eight f64 lanes (`__m512d`) and
//! on vectors of them ([`W3`]), in the scalar kernel's order, and the
//! gathers, masked loads and stores that move lanes to and from memory.

use super::{LANES, ROOM};
use std::arch::x86_64::*;

/// `a + b` per lane.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
pub(super) fn add(a: __m512d, b: __m512d) -> __m512d {
    _mm512_add_pd(a, b)
}

/// `a − b` per lane.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
pub(super) fn sub(a: __m512d, b: __m512d) -> __m512d {
    _mm512_sub_pd(a, b)
}

/// `a b` per lane.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
pub(super) fn mul(a: __m512d, b: __m512d) -> __m512d {
    _mm512_mul_pd(a, b)
}

/// `a / b` per lane (a division, not a reciprocal).
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
pub(super) fn div(a: __m512d, b: __m512d) -> __m512d {
    _mm512_div_pd(a, b)
}

/// `a` in every lane.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
pub(super) fn set(a: f64) -> __m512d {
    _mm512_set1_pd(a)
}

/// A vector per lane.
#[derive(Clone, Copy)]
pub(super) struct W3 {
    pub(super) x: __m512d,
    pub(super) y: __m512d,
    pub(super) z: __m512d,
}

/// `a + b` per component.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
pub(super) fn add3(a: W3, b: W3) -> W3 {
    W3 {
        x: _mm512_add_pd(a.x, b.x),
        y: _mm512_add_pd(a.y, b.y),
        z: _mm512_add_pd(a.z, b.z),
    }
}

/// `a − b` per component.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
pub(super) fn sub3(a: W3, b: W3) -> W3 {
    W3 {
        x: _mm512_sub_pd(a.x, b.x),
        y: _mm512_sub_pd(a.y, b.y),
        z: _mm512_sub_pd(a.z, b.z),
    }
}

/// `a * s` per component.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
pub(super) fn scale3(a: W3, s: __m512d) -> W3 {
    W3 {
        x: _mm512_mul_pd(a.x, s),
        y: _mm512_mul_pd(a.y, s),
        z: _mm512_mul_pd(a.z, s),
    }
}

/// `a / s` per component (a division, as nalgebra's, not a reciprocal).
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
pub(super) fn div3(a: W3, s: __m512d) -> W3 {
    W3 {
        x: _mm512_div_pd(a.x, s),
        y: _mm512_div_pd(a.y, s),
        z: _mm512_div_pd(a.z, s),
    }
}

/// `-a` (the sign bit flipped, as scalar negation).
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
pub(super) fn neg3(a: W3) -> W3 {
    W3 {
        x: neg(a.x),
        y: neg(a.y),
        z: neg(a.z),
    }
}

/// `-a` per lane (the sign bit flipped, as scalar negation).
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
pub(super) fn neg(a: __m512d) -> __m512d {
    _mm512_xor_pd(a, _mm512_set1_pd(-0.0))
}

/// `(a.x b.x + a.y b.y) + a.z b.z`: nalgebra's order.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
pub(super) fn dot3(a: W3, b: W3) -> __m512d {
    let xy = _mm512_add_pd(_mm512_mul_pd(a.x, b.x), _mm512_mul_pd(a.y, b.y));
    _mm512_add_pd(xy, _mm512_mul_pd(a.z, b.z))
}

/// nalgebra's cross product, term for term.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
pub(super) fn cross3(a: W3, b: W3) -> W3 {
    W3 {
        x: sub(mul(a.y, b.z), mul(a.z, b.y)),
        y: sub(mul(a.z, b.x), mul(a.x, b.z)),
        z: sub(mul(a.x, b.y), mul(a.y, b.x)),
    }
}

/// `a` in the lanes of `mask`, else `b`.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
pub(super) fn select3(mask: __mmask8, a: W3, b: W3) -> W3 {
    W3 {
        x: _mm512_mask_blend_pd(mask, b.x, a.x),
        y: _mm512_mask_blend_pd(mask, b.y, a.y),
        z: _mm512_mask_blend_pd(mask, b.z, a.z),
    }
}

/// `a` in the lanes of `mask`, else +0.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
pub(super) fn keep3(mask: __mmask8, a: W3) -> W3 {
    W3 {
        x: _mm512_maskz_mov_pd(mask, a.x),
        y: _mm512_maskz_mov_pd(mask, a.y),
        z: _mm512_maskz_mov_pd(mask, a.z),
    }
}

/// The vectors `base[idx]` of the lanes of `valid` (others +0).
///
/// Eight masked loads of a vector each, transposed to components, not
/// three hardware gathers: a gather loads each lane on its own, so the
/// three of a vector array read every cache line three times and cost
/// several times the eight masked loads and seven shuffles here. Only data
/// move: the lanes hold exactly what the gathers gave.
///
/// # Safety
/// AVX-512F; every valid lane's `idx` is `3 j` with `j < len` of the
/// non-empty V3 array at `base` (the lane reads `base[3j..3j + 3]`).
#[inline]
#[target_feature(enable = "avx512f,avx512dq,avx2")]
pub(super) unsafe fn gather3(base: *const f64, idx3: __m256i, valid: __mmask8) -> W3 {
    let mut idx = [0u32; LANES];
    // SAFETY: eight u32 (an unaligned store).
    unsafe { _mm256_storeu_si256(idx.as_mut_ptr().cast(), idx3) };
    // Lanes q and q + 4's x, y, z (and +0) in the halves of a register:
    // a masked load reads only the elements of its mask, and a lane off
    // `valid` reads none (no fault, whatever its index), so the addresses
    // are only formed, by wrapping arithmetic.
    let pair = |q: usize| {
        let on = |q: usize, mask: __mmask8| if valid >> q & 1 != 0 { mask } else { 0 };
        let at = |q: usize| base.wrapping_add(idx[q] as usize);
        // SAFETY: the caller's contract: a valid lane's three f64 lie in
        // the array (elements 0..3 of the first load, 4..7 of the second
        // at four f64 below); the others are masked off.
        unsafe {
            let low = _mm512_maskz_loadu_pd(on(q, 0x07), at(q));
            _mm512_mask_loadu_pd(low, on(q + 4, 0x70), at(q + 4).wrapping_sub(4))
        }
    };
    // a = [0 | 4], b = [1 | 5], c = [2 | 6], d = [3 | 7] (x, y, z, 0 each).
    let (a, b, c, d) = (pair(0), pair(1), pair(2), pair(3));
    // [0x 1x 0z 1z | 4x 5x 4z 5z], [0y 1y 0 0 | 4y 5y 0 0], and 2, 3 / 6, 7.
    let (xz01, y01) = (_mm512_unpacklo_pd(a, b), _mm512_unpackhi_pd(a, b));
    let (xz23, y23) = (_mm512_unpacklo_pd(c, d), _mm512_unpackhi_pd(c, d));
    let first = _mm512_set_epi64(13, 12, 5, 4, 9, 8, 1, 0);
    let second = _mm512_set_epi64(15, 14, 7, 6, 11, 10, 3, 2);
    W3 {
        x: _mm512_permutex2var_pd(xz01, first, xz23),
        y: _mm512_permutex2var_pd(y01, first, y23),
        z: _mm512_permutex2var_pd(xz01, second, xz23),
    }
}

/// The numbers `base[idx]` of the lanes of `valid` (others +0).
///
/// # Safety
/// AVX-512F; every valid lane's `idx` below the length of the array at `base`.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
pub(super) unsafe fn gather1(base: *const f64, idx: __m256i, valid: __mmask8) -> __m512d {
    // SAFETY: the caller's contract; lanes off `valid` are not read.
    unsafe { _mm512_mask_i32gather_pd::<8>(_mm512_setzero_pd(), valid, idx, base) }
}

/// Stores the lanes of `a` into `to[g..g + 8]`.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
pub(super) fn put(to: &mut [f64; ROOM], g: usize, a: __m512d) {
    let to = &mut to[g..g + LANES];
    // SAFETY: `to` holds eight f64; an unaligned store.
    unsafe { _mm512_storeu_pd(to.as_mut_ptr(), a) }
}

/// Stores the lanes of `a` into `to[c][g..g + 8]` by component.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
pub(super) fn put3(to: &mut [[f64; ROOM]; 3], g: usize, a: W3) {
    put(&mut to[0], g, a.x);
    put(&mut to[1], g, a.y);
    put(&mut to[2], g, a.z);
}

/// The entries `g..g + 8` of `a` in the lanes of `valid` (others +0).
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
pub(super) fn get(a: &[f64; ROOM], g: usize, valid: __mmask8) -> __m512d {
    let a = &a[g..g + LANES];
    // SAFETY: `a` holds eight f64; an unaligned load.
    unsafe { _mm512_maskz_loadu_pd(valid, a.as_ptr()) }
}

/// `3 i` in each 32-bit lane.
#[inline]
#[target_feature(enable = "avx512f,avx512dq,avx2")]
pub(super) fn times3(i: __m256i) -> __m256i {
    _mm256_add_epi32(i, _mm256_add_epi32(i, i))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `gather3` gives each valid lane its vector and +0 elsewhere, for
    /// indices at both ends of the array in both halves of the register
    /// (the upper half's load starts four f64 below its vector) and
    /// invalid lanes whose indices lie far outside it.
    #[test]
    fn gather3_moves_each_lane_its_vector() {
        if !super::super::detected() {
            return;
        }
        let a: Vec<f64> = (0..30).map(|k| 1.0 + k as f64).collect();
        let idx: [u32; LANES] = [27, 3, 6, u32::MAX / 2, 12, 27, 9_999_999, 0];
        let valid: __mmask8 = 0b1011_0111;
        // SAFETY: the processor has the features (above); every valid
        // lane's index is `3 j` with `j < 10`, the array's length in V3.
        let w = unsafe {
            let i = _mm256_loadu_si256(idx.as_ptr().cast());
            gather3(a.as_ptr(), i, valid)
        };
        let mut got = [[0.0; LANES]; 3];
        for (to, c) in got.iter_mut().zip([w.x, w.y, w.z]) {
            // SAFETY: eight f64 (an unaligned store).
            unsafe { _mm512_storeu_pd(to.as_mut_ptr(), c) };
        }
        for q in 0..LANES {
            for (c, row) in got.iter().enumerate() {
                let want = if valid >> q & 1 != 0 {
                    a[idx[q] as usize + c]
                } else {
                    0.0
                };
                assert_eq!(row[q].to_bits(), want.to_bits(), "lane {q}, component {c}");
            }
        }
    }
}
