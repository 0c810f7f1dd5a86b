//! cgtc-world's integration tests (one binary).

mod polygons;
