//! A dense uniform grid of buckets over a set of boxes, each bucket listing the items whose box
//! touches it (compressed rows: `starts[b]..starts[b + 1]` in `items`): the one spatial index of
//! the crate, under the obstacle discs (`world/index.rs`) and the land's edges (`land`).
//!
//! A grid rather than an R-tree (`rstar`): the items of one scenario are of one scale — discs,
//! or a chart's edges, whose buckets `land` sizes to them — and a query box is about one bucket,
//! so a grid answers in O(1) with no dependency; it also walks a row of buckets, which the
//! land's point-inside test needs.

use nalgebra::{Point2, Vector2};

/// A dense uniform grid over boxes.
#[derive(Debug, Clone)]
pub(crate) struct BoxGrid {
    origin: Point2<f64>,
    bucket_m: f64,
    nx: usize,
    ny: usize,
    starts: Vec<u32>,
    items: Vec<u32>,
}

impl Default for BoxGrid {
    /// The empty grid.
    fn default() -> Self {
        BoxGrid::new(&[], 1.0, 1)
    }
}

impl BoxGrid {
    /// The grid of `boxes` ((lo, hi) per item, in item order), buckets of `bucket_m` doubled
    /// until there are at most `max_buckets`; an empty grid without boxes.
    pub(crate) fn new(
        boxes: &[(Point2<f64>, Point2<f64>)],
        bucket_m: f64,
        max_buckets: usize,
    ) -> BoxGrid {
        let mut grid = BoxGrid {
            origin: Point2::origin(),
            bucket_m,
            nx: 0,
            ny: 0,
            starts: vec![0],
            items: Vec::new(),
        };
        if boxes.is_empty() {
            return grid;
        }
        let (mut lo, mut hi) = boxes[0];
        for (l, h) in boxes {
            lo = Point2::new(lo.x.min(l.x), lo.y.min(l.y));
            hi = Point2::new(hi.x.max(h.x), hi.y.max(h.y));
        }
        // Coordinates are bounded by validation (±1e7 m), so the counts are finite.
        let dims = |b: f64| {
            (
                ((hi.x - lo.x) / b).floor() as usize + 1,
                ((hi.y - lo.y) / b).floor() as usize + 1,
            )
        };
        while dims(grid.bucket_m).0.saturating_mul(dims(grid.bucket_m).1) > max_buckets {
            grid.bucket_m *= 2.0;
        }
        (grid.nx, grid.ny) = dims(grid.bucket_m);
        grid.origin = lo;
        let ranges: Vec<_> = boxes.iter().map(|(l, h)| grid.range(l, h)).collect();
        let (nx, ny) = (grid.nx, grid.ny);
        let mut counts = vec![0u32; nx * ny + 1];
        for &(i0, i1, j0, j1) in &ranges {
            for j in j0..=j1 {
                for i in i0..=i1 {
                    counts[j * nx + i + 1] += 1;
                }
            }
        }
        for b in 1..counts.len() {
            counts[b] += counts[b - 1];
        }
        let mut fill = counts.clone();
        let mut items = vec![0u32; counts[nx * ny] as usize];
        for (k, &(i0, i1, j0, j1)) in ranges.iter().enumerate() {
            for j in j0..=j1 {
                for i in i0..=i1 {
                    let b = j * nx + i;
                    items[fill[b] as usize] = k as u32;
                    fill[b] += 1;
                }
            }
        }
        grid.starts = counts;
        grid.items = items;
        grid
    }

    /// No bucket (no boxes).
    pub(crate) fn is_empty(&self) -> bool {
        self.nx == 0
    }

    /// The number of columns.
    pub(crate) fn columns(&self) -> usize {
        self.nx
    }

    /// The bucket column of `x`, clamped to the grid.
    pub(crate) fn column(&self, x: f64) -> usize {
        ((x - self.origin.x) / self.bucket_m)
            .floor()
            .clamp(0.0, (self.nx - 1) as f64) as usize
    }

    /// The bucket row of `y`, clamped to the grid.
    pub(crate) fn row(&self, y: f64) -> usize {
        ((y - self.origin.y) / self.bucket_m)
            .floor()
            .clamp(0.0, (self.ny - 1) as f64) as usize
    }

    /// The buckets (i0, i1, j0, j1) a box touches, clamped to the grid.
    pub(crate) fn range(&self, lo: &Point2<f64>, hi: &Point2<f64>) -> (usize, usize, usize, usize) {
        (
            self.column(lo.x),
            self.column(hi.x),
            self.row(lo.y),
            self.row(hi.y),
        )
    }

    /// The items listed in bucket (i, j).
    pub(crate) fn bucket(&self, i: usize, j: usize) -> &[u32] {
        let b = j * self.nx + i;
        &self.items[self.starts[b] as usize..self.starts[b + 1] as usize]
    }

    /// Calls `f` on every item whose box may come within `pad_m` of the box `lo`–`hi` (an item
    /// may come more than once) until `f` returns false; false then, true otherwise.
    pub(crate) fn all_near(
        &self,
        lo: &Point2<f64>,
        hi: &Point2<f64>,
        pad_m: f64,
        mut f: impl FnMut(usize) -> bool,
    ) -> bool {
        if self.nx == 0 {
            return true;
        }
        let pad = Vector2::new(pad_m, pad_m);
        let (lo, hi) = (lo - pad, hi + pad);
        let ext = Point2::new(
            self.origin.x + self.nx as f64 * self.bucket_m,
            self.origin.y + self.ny as f64 * self.bucket_m,
        );
        if hi.x < self.origin.x || hi.y < self.origin.y || lo.x > ext.x || lo.y > ext.y {
            return true;
        }
        let (i0, i1, j0, j1) = self.range(&lo, &hi);
        for j in j0..=j1 {
            for i in i0..=i1 {
                for &k in self.bucket(i, j) {
                    if !f(k as usize) {
                        return false;
                    }
                }
            }
        }
        true
    }
}
