//! A dense uniform grid over the obstacle discs, so that a piece of track is measured only
//! against the discs near it.

use super::*;

/// Most buckets the dense obstacle grid may have; a field spread wider gets larger buckets.
const MAX_INDEX_BUCKETS: usize = 1 << 20;

/// A dense uniform grid over the clearance-grown discs: each bucket lists the discs that may
/// reach it (compressed rows: `starts[b]..starts[b + 1]` in `items`).
#[derive(Debug, Clone)]
pub(super) struct DiscIndex {
    origin: Point2<f64>,
    bucket_m: f64,
    nx: usize,
    ny: usize,
    starts: Vec<u32>,
    items: Vec<u32>,
}

impl DiscIndex {
    pub(super) fn new(discs: &[Disc], clearance_m: f64, bucket_m: f64) -> DiscIndex {
        let grown = |d: &Disc| d.radius_m + clearance_m;
        let (mut lo, mut hi) = (
            Point2::new(f64::INFINITY, f64::INFINITY),
            Point2::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
        );
        for d in discs {
            let r = grown(d);
            lo = Point2::new(lo.x.min(d.center.x - r), lo.y.min(d.center.y - r));
            hi = Point2::new(hi.x.max(d.center.x + r), hi.y.max(d.center.y + r));
        }
        if discs.is_empty() {
            return DiscIndex {
                origin: Point2::origin(),
                bucket_m,
                nx: 0,
                ny: 0,
                starts: vec![0],
                items: Vec::new(),
            };
        }
        let mut bucket_m = bucket_m;
        // Coordinates are bounded by validation (±1e7 m), so the counts are finite.
        let dims = |b: f64| {
            (
                ((hi.x - lo.x) / b).floor() as usize + 1,
                ((hi.y - lo.y) / b).floor() as usize + 1,
            )
        };
        while dims(bucket_m).0.saturating_mul(dims(bucket_m).1) > MAX_INDEX_BUCKETS {
            bucket_m *= 2.0;
        }
        let (nx, ny) = dims(bucket_m);
        let mut index = DiscIndex {
            origin: lo,
            bucket_m,
            nx,
            ny,
            starts: Vec::new(),
            items: Vec::new(),
        };
        let ranges: Vec<_> = discs
            .iter()
            .map(|d| {
                let r = Vector2::new(grown(d), grown(d));
                index.range(&(d.center - r), &(d.center + r))
            })
            .collect();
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
        index.starts = counts;
        index.items = items;
        index
    }

    /// The buckets (i0, i1, j0, j1) a box touches, clamped to the grid.
    pub(super) fn range(&self, lo: &Point2<f64>, hi: &Point2<f64>) -> (usize, usize, usize, usize) {
        let c = |v: f64, n: usize| (v / self.bucket_m).floor().clamp(0.0, (n - 1) as f64) as usize;
        (
            c(lo.x - self.origin.x, self.nx),
            c(hi.x - self.origin.x, self.nx),
            c(lo.y - self.origin.y, self.ny),
            c(hi.y - self.origin.y, self.ny),
        )
    }

    /// Calls `f` on every disc that may reach the box `lo`–`hi` grown by `pad_m` (a disc may
    /// come more than once) until `f` returns false; false then, true otherwise.
    pub(super) fn all_near(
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
                let b = j * self.nx + i;
                for &k in &self.items[self.starts[b] as usize..self.starts[b + 1] as usize] {
                    if !f(k as usize) {
                        return false;
                    }
                }
            }
        }
        true
    }
}
