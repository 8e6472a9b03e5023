//! Eight touching slots at once: the scalar kernel's contact law
//! (`<Hertz, Coulomb, NoRolling>`) in the lanes, the sliding branch on the
//! sliding lanes only ([`Narrow`]); each slot's spring and records stored
//! to the slots, the terms of the order-dependent sums to [`Lanes`].

use super::rows;
use super::triage::Touching;
use super::wide::*;
use super::window::{owners_gather, owners_window};
use super::{LANES, ROOM};
use crate::contact::column::Column;
use crate::contact::kernel::{KernelState, Store};
use crate::contact::{ContactStats, V3};
use std::arch::x86_64::*;

/// The pair numbers the lanes read (one material pair), with the scalar
/// kernel's constant products (`2 E*`, `8 G*`) formed as it forms them.
pub(super) struct Law {
    pub(super) e2: f64,
    pub(super) g8: f64,
    pub(super) damping: f64,
    pub(super) damping_tn: f64,
    pub(super) friction: f64,
    pub(super) dt: f64,
}

/// What the touching slots of a chunk give to the order-dependent sums,
/// entry by entry (vectors by component; the records and springs go
/// straight to the slots). The friction and damping terms that the scalar
/// kernel adds on one branch only are `+0` on the other.
pub(super) struct Lanes {
    pub(super) force: [[f64; ROOM]; 3],
    pub(super) t_i: [[f64; ROOM]; 3],
    /// The partner's torque (its share: `−force` and this).
    pub(super) t_j: [[f64; ROOM]; 3],
    pub(super) energy_n: [f64; ROOM],
    pub(super) damp_n: [f64; ROOM],
    /// `old_stored · ΔS_t/S_t`, taken from friction.
    pub(super) change: [f64; ROOM],
    /// Sliding: the friction work (sticking: `+0`).
    pub(super) work: [f64; ROOM],
    /// Sticking: the tangential damping work (sliding: `+0`).
    pub(super) damp_t: [f64; ROOM],
    /// The stored tangential energy after the step.
    pub(super) stored: [f64; ROOM],
}

impl Lanes {
    /// All entries zero.
    pub(super) fn new() -> Self {
        let z3 = [[0.0; ROOM]; 3];
        let z = [0.0; ROOM];
        Self {
            force: z3,
            t_i: z3,
            t_j: z3,
            energy_n: z,
            damp_n: z,
            change: z,
            work: z,
            damp_t: z,
            stored: z,
        }
    }
}

/// The scalar kernel's [`crate::contact::kernel::pair_input`],
/// [`crate::contact::hertz_mindlin::Hertz::normal`] and
/// [`crate::contact::kernel::evaluate_with`] with
/// [`crate::contact::friction::coulomb_force_with`] for the touching slots
/// `g..g + 8` of `t` (fewer at its end): each slot `k`'s spring into
/// `hist[k]`, its records into `out[2k]` (the force) and `out[2k + 1]` (the
/// partner's torque) where someone reads them ([`Store::writes_record`]
/// with the `len` sums of `store`), the terms of the sums into entries
/// `g..` of `r`, and the slots' overlap ratios into `peak`.
///
/// # Safety
/// The processor has AVX-512F, AVX-512DQ and AVX2; every owner and partner
/// index of `t` is below the length `n` of every particle array of `st`,
/// `3 n` and `3 hist.len()` fit an i32, every slot is below `hist.len()`,
/// `out.len() ≥ 2 hist.len()`, and `g + 8 ≤ ROOM`.
#[target_feature(enable = "avx512f,avx512dq,avx2")]
pub(super) unsafe fn lanes8<const ENERGY: bool>(
    st: &KernelState,
    (hist, out): (&mut [V3], &mut [V3]),
    t: &Touching,
    g: usize,
    law: &Law,
    (store, len): (Store, usize),
    (r, peak): (&mut Lanes, &mut Peak),
) {
    let valid = ((1u32 << LANES.min(t.len - g)) - 1) as __mmask8;
    let zero = _mm512_setzero_pd();
    let half = set(0.5);
    let dt = set(law.dt);
    let load = |a: &[u32; ROOM]| {
        let a = &a[g..g + LANES];
        // SAFETY: eight u32 (an unaligned load).
        unsafe { _mm256_loadu_si256(a.as_ptr().cast()) }
    };
    let (ii, jj, kk) = (load(&t.ii), load(&t.jj), load(&t.slot));
    let (i3, j3, k3) = (times3(ii), times3(jj), times3(kk));
    let v3 = |a: Column<V3>| a.as_ptr().cast::<f64>();
    let v3m = |a: &mut [V3]| a.as_mut_ptr().cast::<f64>();
    // The owners of a group are few and consecutive (slot order): within
    // eight particles of the first, their data come from two loads and a
    // permute per component instead of a gather.
    let (i0, i_last) = (
        t.ii[g] as usize,
        t.ii[g + LANES.min(t.len - g) - 1] as usize,
    );
    // SAFETY: the function's contract (indices below n and `hist.len()`);
    // lanes off `valid` are not gathered; the window loads read particles
    // `i0..i0 + 8` (16 f64 of a V3 array), below n.
    let own = unsafe {
        if i_last - i0 < 5 && i0 + LANES <= st.position.len() {
            owners_window(st, i0, ii)
        } else {
            owners_gather(st, i3, ii, valid)
        }
    };
    let (vi, wi, vhi, whi, mi) = own;
    // SAFETY: as above.
    let (vj, wj, vhj, whj, mj, h) = unsafe {
        (
            gather3(v3(st.velocity), j3, valid),
            gather3(v3(st.angular_velocity), j3, valid),
            gather3(v3(st.velocity_half), j3, valid),
            gather3(v3(st.angular_velocity_half), j3, valid),
            gather1(st.mass.as_ptr(), jj, valid),
            gather3(hist.as_ptr().cast::<f64>(), k3, valid),
        )
    };
    // Geometry (pair_input), as the triage formed it: `d = x_i − x_j`,
    // `dist2 = d · d`; every valid lane touches.
    let d = W3 {
        x: get(&t.d[0], g, valid),
        y: get(&t.d[1], g, valid),
        z: get(&t.d[2], g, valid),
    };
    let (dist2, ri, rj) = (
        get(&t.dist2, g, valid),
        get(&t.ri, g, valid),
        get(&t.rj, g, valid),
    );
    let rs = add(ri, rj);
    let dist = _mm512_sqrt_pd(dist2);
    let n = div3(d, dist);
    let delta = sub(rs, dist);
    let r_star = div(mul(ri, rj), rs);
    let m_star = div(mul(mi, mj), add(mi, mj));
    let a_i = sub(ri, mul(half, delta));
    let a_j = sub(rj, mul(half, delta));
    let v_rel = sub3(vi, vj);
    let v_half = sub3(vhi, vhj);
    // Hertz normal terms.
    let aux = _mm512_sqrt_pd(mul(r_star, delta));
    let s_n = mul(set(law.e2), aux);
    let f_el = mul(mul(set(2.0 / 3.0), s_n), delta);
    let eta_n = mul(set(law.damping), _mm512_sqrt_pd(mul(s_n, m_star)));
    let v_n = dot3(v_rel, n);
    // `f64::max(x, 0)` and `vmaxpd(x, 0)` agree but on x = −0 or NaN, which
    // a touching lane never holds (F_e > 0, δ > 0).
    let f_n = _mm512_max_pd(sub(f_el, mul(eta_n, v_n)), zero);
    let damp_n = mul(mul(sub(f_el, f_n), v_n), dt);
    // The springs' stiffness change (Hertz::stiffness_change).
    let growth = mul(neg(dot3(v_half, n)), dt);
    let ratio = div(_mm512_max_pd(sub(delta, growth), zero), delta);
    let s_change = sub(set(1.0), _mm512_sqrt_pd(ratio));
    // Slip velocities at the full and at the half step.
    let tangential = |v: W3, wa: W3, wb: W3| {
        let arm = add3(scale3(wa, a_i), scale3(wb, a_j));
        let v_c = sub3(v, cross3(arm, n));
        sub3(v_c, scale3(n, dot3(v_c, n)))
    };
    let v_t = tangential(v_rel, wi, wj);
    let v_t_half = tangential(v_half, whi, whj);
    let s_t = mul(set(law.g8), aux);
    let eta_t = mul(eta_n, set(law.damping_tn));
    // The spring rotated into the tangent plane (rotate_into_plane).
    let hn = dot3(h, n);
    let old2 = dot3(h, h);
    let flat = sub3(h, scale3(n, hn));
    let new2 = dot3(flat, flat);
    let grown = scale3(flat, _mm512_sqrt_pd(div(old2, new2)));
    let kept = select3(_mm512_cmp_pd_mask::<_CMP_GT_OQ>(new2, zero), grown, flat);
    let xi_t = select3(_mm512_cmp_pd_mask::<_CMP_NEQ_UQ>(hn, zero), kept, h);
    // Coulomb (coulomb_force_with).
    let old_stored = mul(mul(half, s_t), dot3(xi_t, xi_t));
    let change = mul(old_stored, s_change);
    let xi_t = add3(xi_t, scale3(v_t_half, dt));
    let trial = sub3(scale3(xi_t, neg(s_t)), scale3(v_t, eta_t));
    let t2 = dot3(trial, trial);
    let cap = mul(set(law.friction), f_n);
    let slide = _mm512_mask_cmp_pd_mask::<_CMP_GT_OQ>(valid, t2, mul(cap, cap));
    let damp_t = mul(mul(eta_t, dot3(v_t, v_t)), dt);
    let stored_k = if ENERGY {
        mul(mul(half, s_t), dot3(xi_t, xi_t))
    } else {
        zero
    };
    // The sliding branch, only where a lane slides.
    let (f_t, spring, work, stored) = if slide != 0 {
        // The divides and the root on the sliding lanes only: most groups
        // have one or two, whose operations fit in two lanes (the divider
        // takes a register's lanes in turn, so two lanes take a quarter of
        // the time of eight); the other lanes hold +0, which no blend
        // below takes.
        let narrow = Narrow::new(slide);
        let f_s = scale3(trial, narrow.div(cap, narrow.sqrt(t2)));
        let positive = _mm512_cmp_pd_mask::<_CMP_GT_OQ>(s_t, zero);
        let reset = keep3(positive, narrow.div3(neg3(f_s), s_t));
        let stored_s = mul(mul(half, s_t), dot3(reset, reset));
        let work = sub(mul(neg(dot3(f_s, v_t)), dt), sub(stored_s, old_stored));
        (
            select3(slide, f_s, trial),
            select3(slide, reset, xi_t),
            _mm512_maskz_mov_pd(slide, work),
            _mm512_mask_blend_pd(slide, stored_k, stored_s),
        )
    } else {
        (trial, xi_t, zero, stored_k)
    };
    let force = add3(scale3(n, f_n), f_t);
    let nxf = neg3(cross3(n, f_t));
    let t_j = scale3(nxf, a_j);
    put3(&mut r.force, g, force);
    put3(&mut r.t_i, g, scale3(nxf, a_i));
    put3(&mut r.t_j, g, t_j);
    let count = LANES.min(t.len - g);
    // The lanes whose records someone reads.
    let records = (0..count)
        .filter(|&q| store.writes_record(t.jj[g + q] as usize, len))
        .fold(0u32, |m, q| m | 1 << q);
    let xy = rows::pieces3(spring);
    let (h, o) = (v3m(hist), out.as_mut_ptr().cast::<f64>());
    for q in 0..count {
        let (k, j) = (t.slot[g + q] as usize, q % 4);
        // SAFETY: the function's contract: slot k's spring is f64
        // `3k..3k + 3` of `hist`; each masked store writes some of those
        // only (a lane l of a store at `p` writes `p + l`); `k ≥ q` (slots
        // increase), so every `p` lies within the array.
        unsafe {
            _mm512_mask_storeu_pd(h.add(3 * k - 2 * j), 3 << (2 * j), xy[q / 4]);
            _mm512_mask_storeu_pd(h.add(3 * k + 2 - q), 1 << q, spring.z);
        }
    }
    if records != 0 {
        let (fours, twos) = rows::pieces6(force, t_j);
        for q in (0..count).filter(|&q| records & 1 << q != 0) {
            let (k, j, odd) = (t.slot[g + q] as usize, q % 4, q % 2);
            // SAFETY: the function's contract: slot k's records are f64
            // `6k..6k + 6` of `out`; each masked store writes some of those
            // only; `k ≥ q`, so every `p` lies within the array.
            unsafe {
                let p = o.add(6 * k - 4 * odd);
                _mm512_mask_storeu_pd(p, 0x0f << (4 * odd), fours[q / 2]);
                _mm512_mask_storeu_pd(o.add(6 * k + 4 - 2 * j), 3 << (2 * j), twos[q / 4]);
            }
        }
    }
    peak.note(div(delta, _mm512_min_pd(ri, rj)), valid, &t.ii[g..]);
    put(&mut r.damp_n, g, damp_n);
    put(&mut r.change, g, change);
    put(&mut r.work, g, work);
    put(&mut r.damp_t, g, _mm512_mask_blend_pd(slide, damp_t, zero));
    if ENERGY {
        put(&mut r.energy_n, g, mul(mul(set(0.4), f_el), delta));
        put(&mut r.stored, g, stored);
    }
}

/// The largest overlap ratio `δ / min(r_i, r_j)` of the particle contacts
/// met so far in a block, and its owner: the first contact in slot order
/// that exceeds every one before it, as the scalar kernel's
/// [`crate::contact::kernel::note_overlap`] finds it (which skips the
/// division where it cannot win, and yields the same).
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Peak {
    /// The largest ratio so far (0 before any contact).
    pub(super) ratio: f64,
    /// Its owner (internal index).
    pub(super) particle: usize,
}

impl Peak {
    /// Notes a group's ratios `ratio` in the lanes of `valid`, whose owners
    /// are `ii[..8]`. A lane wins only above the largest so far (`>`: a
    /// NaN never wins); few groups hold one, so they are looked at one by
    /// one, in lane order, only then.
    #[inline]
    #[target_feature(enable = "avx512f,avx512dq")]
    fn note(&mut self, ratio: __m512d, valid: __mmask8, ii: &[u32]) {
        let up = _mm512_mask_cmp_pd_mask::<_CMP_GT_OQ>(valid, ratio, set(self.ratio));
        if up == 0 {
            return;
        }
        let mut lanes = [0.0; LANES];
        // SAFETY: eight f64 (an unaligned store).
        unsafe { _mm512_storeu_pd(lanes.as_mut_ptr(), ratio) };
        for (q, &x) in lanes.iter().enumerate() {
            if up >> q & 1 != 0 && x > self.ratio {
                (self.ratio, self.particle) = (x, ii[q] as usize);
            }
        }
    }

    /// The block's books `stats`, whose largest overlap so far is its wall
    /// contacts', with the particle contacts' peak merged in: the larger
    /// wins, and of equals the one the scalar kernel meets first — a
    /// particle's own contacts come before its wall contacts, which come
    /// before the next particle's contacts.
    pub(super) fn merge_into(self, stats: &mut ContactStats) {
        let first = self.particle <= stats.max_overlap_particle;
        if self.ratio > stats.max_overlap
            || (self.ratio == stats.max_overlap && self.ratio > 0.0 && first)
        {
            (stats.max_overlap, stats.max_overlap_particle) = (self.ratio, self.particle);
        }
    }
}

/// Divides and roots in the lanes of a mask only (the rest +0): on the
/// first two lanes of an SSE register where the mask has at most two
/// (compressed there and expanded back), else on all eight. Each lane's
/// result is the correctly rounded one either way.
#[derive(Clone, Copy)]
struct Narrow {
    mask: __mmask8,
    /// At most two lanes in `mask`.
    two: bool,
}

impl Narrow {
    /// For the lanes of `mask`.
    #[inline]
    fn new(mask: __mmask8) -> Self {
        Self {
            mask,
            two: mask.count_ones() <= 2,
        }
    }

    /// The lanes of `mask` of `a`, compressed into the low two.
    #[inline]
    #[target_feature(enable = "avx512f,avx512dq")]
    fn low(&self, a: __m512d) -> __m128d {
        _mm512_castpd512_pd128(_mm512_maskz_compress_pd(self.mask, a))
    }

    /// The low two lanes of `a` back to the lanes of `mask` (others +0).
    #[inline]
    #[target_feature(enable = "avx512f,avx512dq")]
    fn back(&self, a: __m128d) -> __m512d {
        _mm512_maskz_expand_pd(self.mask, _mm512_zextpd128_pd512(a))
    }

    /// `a / b` in the lanes of `mask`.
    #[inline]
    #[target_feature(enable = "avx512f,avx512dq")]
    fn div(&self, a: __m512d, b: __m512d) -> __m512d {
        if self.two {
            self.back(_mm_div_pd(self.low(a), self.low(b)))
        } else {
            _mm512_maskz_div_pd(self.mask, a, b)
        }
    }

    /// `√a` in the lanes of `mask`.
    #[inline]
    #[target_feature(enable = "avx512f,avx512dq")]
    fn sqrt(&self, a: __m512d) -> __m512d {
        if self.two {
            self.back(_mm_sqrt_pd(self.low(a)))
        } else {
            _mm512_maskz_sqrt_pd(self.mask, a)
        }
    }

    /// `a / s` per component in the lanes of `mask`.
    #[inline]
    #[target_feature(enable = "avx512f,avx512dq")]
    fn div3(&self, a: W3, s: __m512d) -> W3 {
        if self.two {
            let s = self.low(s);
            W3 {
                x: self.back(_mm_div_pd(self.low(a.x), s)),
                y: self.back(_mm_div_pd(self.low(a.y), s)),
                z: self.back(_mm_div_pd(self.low(a.z), s)),
            }
        } else {
            W3 {
                x: _mm512_maskz_div_pd(self.mask, a.x, s),
                y: _mm512_maskz_div_pd(self.mask, a.y, s),
                z: _mm512_maskz_div_pd(self.mask, a.z, s),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::kernel::note_overlap;

    /// Particle contacts `(owner, δ, r)` in slot order and, per particle,
    /// wall contacts `(δ, r)` after its own: the peak of the lanes merged
    /// with the walls' equals the scalar kernel's single pass over all, on
    /// ties within a group, across groups, between a wall and a particle
    /// contact (either first), a NaN, and a group cut short.
    #[test]
    fn peak_matches_the_scalar_pass_on_ties_and_nan() {
        if !super::super::detected() {
            return;
        }
        let pp: Vec<(u32, f64, f64)> = vec![
            (0, 0.02, 1.0),
            (0, 0.05, 1.0),
            (1, 0.05, 1.0),
            (1, f64::NAN, 1.0),
            (2, 0.1, 2.0),
            (2, 0.04, 1.0),
            (3, 0.06, 1.0),
            (3, 0.06, 1.0),
            (4, 0.05, 1.0),
            (5, 0.08, 1.0),
            (6, 0.08, 1.0),
        ];
        for walls in [
            vec![],
            vec![(2, 0.08, 1.0)],
            vec![(5, 0.08, 1.0)],
            vec![(6, 0.08, 1.0)],
            vec![(1, 0.3, 2.0)],
        ] {
            // The scalar pass: each particle's contacts, then its walls.
            let mut want = ContactStats::default();
            for l in 0..8 {
                for &(i, d, r) in pp.iter().filter(|c| c.0 == l) {
                    note_overlap(&mut want, d, r, i as usize);
                }
                for &(_, d, r) in walls.iter().filter(|w| w.0 == l) {
                    note_overlap(&mut want, d, r, l as usize);
                }
            }
            // The lanes: groups of eight, the walls on their own.
            let mut got = ContactStats::default();
            for &(l, d, r) in &walls {
                note_overlap(&mut got, d, r, l as usize);
            }
            let mut peak = Peak::default();
            for group in pp.chunks(LANES) {
                let (mut ii, mut dd, mut rr) = ([0u32; LANES], [0.0; LANES], [1.0; LANES]);
                for (q, &(i, d, r)) in group.iter().enumerate() {
                    (ii[q], dd[q], rr[q]) = (i, d, r);
                }
                let valid = ((1u32 << group.len()) - 1) as __mmask8;
                // SAFETY: the processor has the features (above); eight f64 each.
                unsafe {
                    let ratio =
                        _mm512_div_pd(_mm512_loadu_pd(dd.as_ptr()), _mm512_loadu_pd(rr.as_ptr()));
                    peak.note(ratio, valid, &ii);
                }
            }
            peak.merge_into(&mut got);
            assert_eq!(
                (got.max_overlap.to_bits(), got.max_overlap_particle),
                (want.max_overlap.to_bits(), want.max_overlap_particle),
                "walls {walls:?}"
            );
        }
    }
}
