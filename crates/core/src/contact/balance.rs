//! Where the fused pass cuts the blocks into one contiguous range per
//! thread: at equal measured cost, not at equal block counts.
//!
//! Blocks cost unequal time: particles at a wall have wall contacts (the
//! scalar wall kernel), a range's last blocks write records for partners
//! in the next range, and the coordination varies through the bed. Cut at
//! equal block counts (with z the slowest axis of the cell order, then),
//! the bench bed's lower range took 18 % longer than the upper one on two
//! threads, and the upper thread waited. Each block's
//! time is measured in the pass and smoothed over steps; the next pass
//! cuts at equal shares of the summed estimate. Where the cuts fall
//! changes no result (every particle's sums have the same terms in the
//! same order on any cut: [`super::sweep`]), only which thread does what.

use std::time::Duration;

/// A step's measured time of a block enters its estimate with this weight.
const WEIGHT: f64 = 0.25;

/// A measured time counts at most this multiple of the estimate (a thread
/// the host held off the processor for a while must not move the cuts far).
const CLAMP: f64 = 3.0;

/// The clamp's least estimate \[s\] (an estimate measured as 0 by a coarse
/// clock still grows).
const FLOOR: f64 = 1e-9;

/// The smoothed time of each block, from the passes so far.
#[derive(Debug, Default, Clone)]
pub(crate) struct Balance {
    /// Per block: its estimated time \[s\] (negative: not measured yet).
    cost: Vec<f64>,
    /// Where the passes in more than one range spent their time.
    pub(crate) timing: PassTiming,
}

/// Where the fused passes that ran in more than one range (on more than
/// one thread) spent their time, summed over those passes \[s\]: how far
/// the ranges came out unequal and how long the pass took beyond its
/// busiest range. All zero on one thread, and in scenes of several law
/// classes (their contacts are not computed by ranges).
///
/// `wall ≥ busiest ≥ mean` pass by pass: each range's time is measured
/// inside the pass's. `busiest / mean − 1` is the load imbalance (the
/// share of a range's time that the other ranges' threads waited for),
/// `wall − busiest` the pass's start and join on the pool (waking and
/// joining the threads); `after` is the work after the passes that open
/// the particles (`openings` of them): the gathers and openings of the
/// blocks the pass could not open (a range's first blocks, which the range
/// below still read: a few blocks while the other threads wait, see
/// [`super::sweep`]).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PassTiming {
    /// Passes timed.
    pub passes: u64,
    /// Their wall time, from the split into ranges to the join.
    pub wall: f64,
    /// Per pass, its busiest range's time.
    pub busiest: f64,
    /// Per pass, the mean of its ranges' times.
    pub mean: f64,
    /// The passes that opened the particles (the fused steps).
    pub openings: u64,
    /// Their work after the pass.
    pub after: f64,
}

impl PassTiming {
    /// Adds a pass whose ranges took `ranges` (at least two) and which
    /// took `wall` in all.
    pub(crate) fn add_pass(&mut self, ranges: &[f64], wall: f64) {
        let n = ranges.len().max(1) as f64;
        self.passes += 1;
        self.wall += wall;
        self.busiest += ranges.iter().copied().fold(0.0, f64::max);
        self.mean += ranges.iter().sum::<f64>() / n;
    }

    /// The sums of `self` and `other` (the classes of a scene).
    pub fn merged(self, other: Self) -> Self {
        Self {
            passes: self.passes + other.passes,
            wall: self.wall + other.wall,
            busiest: self.busiest + other.busiest,
            mean: self.mean + other.mean,
            openings: self.openings + other.openings,
            after: self.after + other.after,
        }
    }
}

impl Balance {
    /// The boundaries of `chunks` contiguous ranges of `nb` blocks (first
    /// 0, last `nb`, non-decreasing): at equal block counts until every
    /// block has an estimate (or when the block count changed), then at
    /// equal shares of the estimated time. Makes room for the estimates.
    pub(crate) fn cuts(&mut self, nb: usize, chunks: usize) -> Vec<usize> {
        if self.cost.len() != nb {
            self.cost = vec![-1.0; nb];
        }
        debug_assert!(chunks >= 1, "no range to cut into");
        let equal = (0..=chunks).map(|c| c * nb / chunks).collect();
        let total: f64 = self.cost.iter().sum();
        if chunks < 2 || self.cost.iter().any(|&c| c < 0.0) || total <= 0.0 {
            return equal;
        }
        let mut cuts = Vec::with_capacity(chunks + 1);
        cuts.push(0);
        let (mut sum, mut b) = (0.0, 0);
        for c in 1..chunks {
            let target = total * c as f64 / chunks as f64;
            // The boundary nearest the target: past block b while the sum
            // after it lies closer to the target than the sum before it.
            while b < nb && sum + self.cost[b] - target < target - sum {
                sum += self.cost[b];
                b += 1;
            }
            cuts.push(b);
        }
        cuts.push(nb);
        cuts
    }

    /// Every block's estimate, for the ranges to fold their times into
    /// ([`note`]).
    pub(crate) fn estimates(&mut self) -> &mut [f64] {
        &mut self.cost
    }
}

/// Folds a block's measured time `t` into its estimate `cost`.
pub(crate) fn note(cost: &mut f64, t: Duration) {
    let t = t.as_secs_f64();
    *cost = if *cost < 0.0 {
        t
    } else {
        (1.0 - WEIGHT) * *cost + WEIGHT * t.min(CLAMP * cost.max(FLOOR))
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cuts_at_equal_counts_until_measured_then_at_equal_time() {
        let mut b = Balance::default();
        assert_eq!(b.cuts(10, 2), vec![0, 5, 10]);
        // The first four blocks cost three times the others: 12 against 6,
        // so half the total (9) lies after block 3 (3 + 3 + 3 = 9).
        for (k, c) in b.estimates().iter_mut().enumerate() {
            note(c, Duration::from_secs_f64(if k < 4 { 3.0 } else { 1.0 }));
        }
        assert_eq!(b.cuts(10, 2), vec![0, 3, 10]);
        assert_eq!(b.cuts(10, 1), vec![0, 10]);
        // A new block count starts over at equal counts.
        assert_eq!(b.cuts(9, 3), vec![0, 3, 6, 9]);
    }

    #[test]
    fn pass_timing_sums_the_busiest_and_the_mean_range() {
        let mut t = PassTiming::default();
        t.add_pass(&[3.0, 1.0], 3.5);
        t.add_pass(&[2.0, 2.0, 5.0], 6.0);
        (t.openings, t.after) = (1, 0.25);
        let expected = PassTiming {
            passes: 2,
            wall: 9.5,
            busiest: 8.0,
            mean: 2.0 + 3.0,
            openings: 1,
            after: 0.25,
        };
        assert_eq!(t, expected);
        let both = t.merged(t);
        let sums = (both.passes, both.wall, both.openings, both.after);
        assert_eq!(sums, (4, 19.0, 2, 0.5));
    }

    #[test]
    fn an_estimate_measured_as_zero_still_grows() {
        let mut c = -1.0;
        note(&mut c, Duration::ZERO);
        note(&mut c, Duration::from_millis(5));
        assert!(c > 0.0, "{c}");
        // Every estimate zero: equal counts.
        let mut b = Balance::default();
        b.cuts(4, 2);
        b.estimates()
            .iter_mut()
            .for_each(|c| note(c, Duration::ZERO));
        assert_eq!(b.cuts(4, 2), vec![0, 2, 4]);
    }

    #[test]
    fn a_single_long_measurement_moves_an_estimate_by_a_bounded_step() {
        let mut c = -1.0;
        note(&mut c, Duration::from_millis(2));
        note(&mut c, Duration::from_millis(200));
        // 0.75 × 2 + 0.25 × min(200, 3 × 2) = 3 ms.
        assert!((c - 3.0e-3).abs() < 1e-12, "{c}");
    }
}
