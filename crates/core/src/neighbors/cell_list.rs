//! A uniform grid of cubic cells over the bounding box of the active particles.
//!
//! Cell side `h ≥ 2 r_max + skin`, so every pair closer than the cut-off lies
//! in the same or an adjacent cell (27-cell stencil). The number of cells is
//! capped at about 4 per particle: a scene with one far-flung particle gets
//! larger cells rather than a huge grid (slower search, never wrong).
//!
//! The cells are numbered with the grid's longest axis varying slowest
//! ([`CellList::axes`]), and the particles sorted in that order. In a step
//! a particle's data are first read as the partner of an owner about one
//! slab of cells earlier (partners follow their owners), so the slab across
//! the two shorter axes is the front of data the contact kernels keep in
//! cache; numbered along the longest axis it is the smallest. On the bench
//! bed (80 × 80 mm, 62 mm deep) the slab is 80 × 62 mm instead of 80 × 80:
//! 14 % more particle-steps per second on one thread (the two orders run at
//! the same time on two cores), 34 % on the polydisperse bed; on two
//! threads no clear change. The order changes no physics, only which
//! particle is where in the arrays (and so the summation order, as any
//! re-sort).

use crate::contact::V3;

/// The grid and, after [`CellList::sort`], where each cell's particles start.
#[derive(Debug, Clone, Default)]
pub struct CellList {
    /// Lower corner of the grid \[m\].
    pub origin: V3,
    /// Cell side \[m\].
    pub size: f64,
    /// Cells per axis.
    pub dims: [usize; 3],
    /// The axes in the cell numbering, slowest-varying first: by cell
    /// count, most first (of equal counts the higher axis first, so that a
    /// cube or a tall column keeps z slowest).
    pub axes: [usize; 3],
    /// `start[c]..start[c+1]`: internal indices of the particles in cell `c`
    /// (valid once the particles are sorted by cell).
    pub start: Vec<u32>,
}

/// Key of inactive particles (sorted after every cell).
pub const NO_CELL: u32 = u32::MAX;

impl CellList {
    /// A grid covering the active particles with cells of side ≥ `min_size`.
    pub fn new(position: &[V3], active: &[bool], min_size: f64) -> Self {
        let mut lo = V3::repeat(f64::INFINITY);
        let mut hi = V3::repeat(f64::NEG_INFINITY);
        let mut n = 0usize;
        for (x, _) in position.iter().zip(active).filter(|(_, &a)| a) {
            lo = lo.inf(x);
            hi = hi.sup(x);
            n += 1;
        }
        if n == 0 {
            return Self {
                origin: V3::zeros(),
                size: min_size.max(1.0),
                dims: [1, 1, 1],
                axes: [2, 1, 0],
                start: vec![0, 0],
            };
        }
        let extent = hi - lo;
        let max_cells = (4 * n + 64) as f64;
        let mut size = min_size;
        let count = |s: f64| -> f64 { (0..3).map(|a| (extent[a] / s).floor() + 1.0).product() };
        if count(size) > max_cells {
            // Grow the cells until the grid fits (volume scales as 1/size³).
            size *= (count(size) / max_cells).cbrt();
            while count(size) > max_cells {
                size *= 1.1;
            }
        }
        let dims = [0, 1, 2].map(|a| ((extent[a] / size).floor() as usize) + 1);
        Self {
            origin: lo,
            size,
            dims,
            axes: slowest_first(dims),
            start: Vec::new(),
        }
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.dims[0] * self.dims[1] * self.dims[2]
    }

    /// Whether the grid has no cells (never, after `new`).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Integer cell coordinates of a point (clamped into the grid).
    #[inline]
    pub fn coords(&self, x: &V3) -> [usize; 3] {
        [0, 1, 2].map(|a| {
            let c = ((x[a] - self.origin[a]) / self.size).floor();
            (c.max(0.0) as usize).min(self.dims[a] - 1)
        })
    }

    /// Linear key of cell coordinates ([`Self::axes`]: the longest axis
    /// slowest).
    #[inline]
    pub fn key(&self, c: [usize; 3]) -> u32 {
        let [s, m, f] = self.axes;
        ((c[s] * self.dims[m] + c[m]) * self.dims[f] + c[f]) as u32
    }

    /// Cell keys of all particles (`NO_CELL` for inactive ones).
    pub fn keys(&self, position: &[V3], active: &[bool]) -> Vec<u32> {
        position
            .iter()
            .zip(active)
            .map(|(x, &a)| if a { self.key(self.coords(x)) } else { NO_CELL })
            .collect()
    }

    /// Stable counting sort by key: the new order of particles (old indices),
    /// active particles cell by cell, then the inactive ones; fills `start`.
    pub fn sort(&mut self, keys: &[u32]) -> Vec<u32> {
        let cells = self.len();
        let mut count = vec![0u32; cells + 2];
        for &k in keys {
            let slot = if k == NO_CELL { cells } else { k as usize };
            count[slot + 1] += 1;
        }
        for c in 0..=cells {
            count[c + 1] += count[c];
        }
        self.start = count[..=cells].to_vec();
        let mut next = count;
        let mut order = vec![0u32; keys.len()];
        for (i, &k) in keys.iter().enumerate() {
            let slot = if k == NO_CELL { cells } else { k as usize };
            order[next[slot] as usize] = i as u32;
            next[slot] += 1;
        }
        order
    }
}

/// The axes by cell count `dims`, most first; of equal counts the higher
/// axis first.
fn slowest_first(dims: [usize; 3]) -> [usize; 3] {
    let mut axes = [2, 1, 0];
    // Stable: equal counts keep z before y before x.
    axes.sort_by_key(|&a| std::cmp::Reverse(dims[a]));
    axes
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sort_groups_by_cell_and_keeps_inactive_last() {
        let pos = vec![
            V3::new(5.0, 0.0, 0.0),
            V3::new(0.0, 0.0, 0.0),
            V3::new(9.0, 9.0, 9.0),
            V3::new(5.1, 0.0, 0.0),
        ];
        let active = vec![true, true, false, true];
        let mut cl = CellList::new(&pos, &active, 1.0);
        let keys = cl.keys(&pos, &active);
        let order = cl.sort(&keys);
        assert_eq!(order, vec![1, 0, 3, 2]);
        assert_eq!(*cl.start.last().unwrap(), 3);
    }

    #[test]
    fn the_longest_axis_varies_slowest_and_keys_cover_the_grid_once() {
        assert_eq!(slowest_first([5, 5, 5]), [2, 1, 0]);
        assert_eq!(slowest_first([9, 4, 7]), [0, 2, 1]);
        assert_eq!(slowest_first([3, 8, 8]), [2, 1, 0]);
        assert_eq!(slowest_first([8, 8, 3]), [1, 0, 2]);
        // A grid 4 × 2 × 3 cells: x slowest, then z, then y fastest.
        let pos = vec![V3::zeros(), V3::new(3.5, 1.5, 2.5)];
        let cl = CellList::new(&pos, &[true, true], 1.0);
        assert_eq!((cl.dims, cl.axes), ([4, 2, 3], [0, 2, 1]));
        assert_eq!(cl.key([0, 1, 0]), 1);
        assert_eq!(cl.key([0, 0, 1]), 2);
        assert_eq!(cl.key([1, 0, 0]), 6);
        let mut seen = vec![false; cl.len()];
        for x in 0..4 {
            for y in 0..2 {
                for z in 0..3 {
                    let k = cl.key([x, y, z]) as usize;
                    assert!(!seen[k], "key {k} twice");
                    seen[k] = true;
                }
            }
        }
        assert!(seen.iter().all(|&s| s));
    }

    #[test]
    fn far_particle_does_not_explode_the_grid() {
        let pos = vec![V3::zeros(), V3::new(1e6, 1e6, 1e6)];
        let cl = CellList::new(&pos, &[true, true], 1e-3);
        assert!(cl.len() <= 4 * 2 + 64);
    }
}
