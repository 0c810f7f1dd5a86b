//! The obstacle discs, grown by the clearance, in the crate's uniform grid (`crate::grid`), so
//! that a piece of track is measured only against the discs near it.

use super::*;
use crate::grid::BoxGrid;

/// Most buckets the dense obstacle grid may have; a field spread wider gets larger buckets.
const MAX_INDEX_BUCKETS: usize = 1 << 20;

/// The clearance-grown discs in a dense uniform grid: each bucket lists the discs that may
/// reach it.
#[derive(Debug, Clone)]
pub(super) struct DiscIndex(BoxGrid);

impl DiscIndex {
    pub(super) fn new(discs: &[Disc], clearance_m: f64, bucket_m: f64) -> DiscIndex {
        let boxes: Vec<_> = discs
            .iter()
            .map(|d| {
                let r = Vector2::new(d.radius_m + clearance_m, d.radius_m + clearance_m);
                (d.center - r, d.center + r)
            })
            .collect();
        DiscIndex(BoxGrid::new(&boxes, bucket_m, MAX_INDEX_BUCKETS))
    }

    /// Calls `f` on every disc that may reach the box `lo`–`hi` grown by `pad_m` (a disc may
    /// come more than once) until `f` returns false; false then, true otherwise.
    pub(super) fn all_near(
        &self,
        lo: &Point2<f64>,
        hi: &Point2<f64>,
        pad_m: f64,
        f: impl FnMut(usize) -> bool,
    ) -> bool {
        self.0.all_near(lo, hi, pad_m, f)
    }
}
