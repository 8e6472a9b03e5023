//! A group's per-slot results turned from lanes (a register per
//! component) into rows (a register per slot, its components in the low
//! lanes), by permutes, so that each slot's spring and records are stored
//! with one masked store each instead of a scatter per component.

use super::W3;
use std::arch::x86_64::*;

/// The permute indices `a` (lane `l` takes lane `a[l]` of the first
/// operand, or `a[l] − 8` of the second).
#[inline]
#[target_feature(enable = "avx512f")]
fn ix(a: [i64; 8]) -> __m512i {
    _mm512_set_epi64(a[7], a[6], a[5], a[4], a[3], a[2], a[1], a[0])
}

/// Lanes 0–3 of `a` and `b` interleaved: `a0 b0 a1 b1 a2 b2 a3 b3`.
#[inline]
#[target_feature(enable = "avx512f")]
fn pairs_lo(a: __m512d, b: __m512d) -> __m512d {
    _mm512_permutex2var_pd(a, ix([0, 8, 1, 9, 2, 10, 3, 11]), b)
}

/// Lanes 4–7 of `a` and `b` interleaved: `a4 b4 a5 b5 a6 b6 a7 b7`.
#[inline]
#[target_feature(enable = "avx512f")]
fn pairs_hi(a: __m512d, b: __m512d) -> __m512d {
    _mm512_permutex2var_pd(a, ix([4, 12, 5, 13, 6, 14, 7, 15]), b)
}

/// Row `k` of lanes `a`, `b`: lanes 0–5 of the result are lane `k` of
/// `a.x, a.y, a.z, b.x, b.y, b.z` (lanes 6, 7 any value).
#[inline]
#[target_feature(enable = "avx512f")]
pub(super) fn rows6(a: W3, b: W3) -> [__m512d; 8] {
    // Row k's pairs (a.x a.y), (a.z b.x), (b.y b.z) at lanes 2 (k mod 4)
    // and 2 (k mod 4) + 1 of the low (k < 4) or high (k ≥ 4) halves.
    let (p0, p1) = (pairs_lo(a.x, a.y), pairs_hi(a.x, a.y));
    let (q0, q1) = (pairs_lo(a.z, b.x), pairs_hi(a.z, b.x));
    let (s0, s1) = (pairs_lo(b.y, b.z), pairs_hi(b.y, b.z));
    // Rows (k, k + 1)'s first four numbers: row k in lanes 0–3, k + 1 in
    // lanes 4–7, for k = 0, 2 (from the low halves) and 4, 6 (high).
    let four = |p: __m512d, q: __m512d| {
        (
            _mm512_permutex2var_pd(p, ix([0, 1, 8, 9, 2, 3, 10, 11]), q),
            _mm512_permutex2var_pd(p, ix([4, 5, 12, 13, 6, 7, 14, 15]), q),
        )
    };
    let (f01, f23) = four(p0, q0);
    let (f45, f67) = four(p1, q1);
    // Each row's last two from its pair of `s`.
    let row = |f: __m512d, upper: bool, j: i64, s: __m512d| {
        let o = if upper { 4 } else { 0 };
        _mm512_permutex2var_pd(f, ix([o, o + 1, o + 2, o + 3, 8 + j, 9 + j, 0, 0]), s)
    };
    [
        row(f01, false, 0, s0),
        row(f01, true, 2, s0),
        row(f23, false, 4, s0),
        row(f23, true, 6, s0),
        row(f45, false, 0, s1),
        row(f45, true, 2, s1),
        row(f67, false, 4, s1),
        row(f67, true, 6, s1),
    ]
}

/// Row `k` of lanes `a`: lanes 0–2 of the result are lane `k` of `a.x,
/// a.y, a.z` (lanes 3–7 any value).
#[inline]
#[target_feature(enable = "avx512f")]
pub(super) fn rows3(a: W3) -> [__m512d; 8] {
    let (p0, p1) = (pairs_lo(a.x, a.y), pairs_hi(a.x, a.y));
    let row = |p: __m512d, j: i64, k: i64| {
        _mm512_permutex2var_pd(p, ix([j, j + 1, 8 + k, 0, 0, 0, 0, 0]), a.z)
    };
    [
        row(p0, 0, 0),
        row(p0, 2, 1),
        row(p0, 4, 2),
        row(p0, 6, 3),
        row(p1, 0, 4),
        row(p1, 2, 5),
        row(p1, 4, 6),
        row(p1, 6, 7),
    ]
}
