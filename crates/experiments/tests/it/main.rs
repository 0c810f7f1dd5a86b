//! Integration tests of `cgtc-experiments` (one test binary). The experiments' numbers are
//! checked byte for byte against `docs/experiments/` by the `cgtc` crate's
//! `the_committed_experiments_report_is_fresh`; here, the outputs' layout and writing.

mod output;
mod plot;
