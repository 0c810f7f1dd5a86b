//! The COLREGs judge on tracks made by hand: every expected value is worked out in the comments
//! from the scenario's geometry (and, where the geometry is a turn, checked by a second method:
//! a brute-force scan of the projection at 0.5 s moments and 1 s look-ahead steps, written
//! separately from this crate).

mod passage;
