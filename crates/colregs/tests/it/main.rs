//! The COLREGs judge on tracks made by hand: every expected value is worked out in the comments
//! from the scenario's geometry (and, where the geometry is a turn, checked by a second method:
//! a brute-force scan of the projection at 0.5 s moments and 1 s look-ahead steps, written
//! separately from this crate).

mod evaluate;
mod passage;

use cgtc_world::Scenario;

/// A scenario in free water from the origin (the ships are added by each test).
pub fn free(heading_deg: f64, dest: (f64, f64)) -> Scenario {
    Scenario {
        name: "test".into(),
        ..Scenario::free_water("paper-usv", heading_deg, dest)
    }
}
