//! The paper's published numbers (Zhu et al., Section 5; transcribed in
//! `shared/reference/paper-results.md`), against which every experiment is reported.
//!
//! Public as a module: the paper's published numbers, named as the paper's (`paper::…`), so that
//! they are never mistaken for our results.

/// The paper's Fig. 13 table: rudder δ (deg) → heading θ (deg).
pub const PAPER_FIG13: [(f64, f64); 12] = [
    (-35.0, -89.2433),
    (-29.0, -80.761),
    (-23.0, -69.3535),
    (-17.0, -54.8467),
    (-11.0, -37.0651),
    (-5.0, -17.0874),
    (1.0, 3.8501),
    (7.0, 26.1262),
    (13.0, 46.9387),
    (19.0, 64.3923),
    (25.0, 78.3661),
    (31.0, 89.3798),
];

/// The paper's Table 1: initial heading → five command rudder angles (deg).
pub const PAPER_TABLE1: [(f64, [f64; 5]); 10] = [
    (0.0, [9.7347, 1.2782, 0.1592, -0.0594, -0.1460]),
    (10.0, [6.8898, 0.9384, 0.0912, -0.0798, -0.1602]),
    (20.0, [4.2221, 0.5614, 0.0126, -0.1045, -0.1776]),
    (30.0, [1.6495, 0.1592, -0.0732, -0.1321, -0.1966]),
    (40.0, [-0.9101, -0.2532, -0.1619, -0.1607, -0.2153]),
    (50.0, [-3.5389, -0.6599, -0.2484, -0.1880, -0.2311]),
    (60.0, [-6.3190, -1.0462, -0.3283, -0.2120, -0.2425]),
    (70.0, [-9.3325, -1.4000, -0.3984, -0.2316, -0.2490]),
    (80.0, [-12.6616, -1.7136, -0.4570, -0.2463, -0.2510]),
    (90.0, [-16.3884, -1.9839, -0.5042, -0.2565, -0.2497]),
];

/// The paper's Table 2: (grid, circle grid), each (distance in grid units, steering count).
pub const PAPER_TABLE2: [(f64, usize); 2] = [(40.0, 6), (37.0, 3)];

/// The paper's moving-ship situations: minimum distances (m).
pub const PAPER_DYNAMIC: [(&str, f64); 3] = [
    ("situation-1", 1808.0),
    ("situation-2", 1937.0),
    ("situation-3", 1777.0),
];

/// The paper's θ (deg) at rudder `d` (deg) from its Fig. 13 table (NaN if not tabulated).
pub fn paper_theta(d: f64) -> f64 {
    PAPER_FIG13
        .iter()
        .find(|p| p.0 == d)
        .map_or(f64::NAN, |p| p.1)
}

/// The paper's θ (deg) at rudder `d` (deg), read from its Fig. 13 table linearly between the
/// two neighbouring points (NaN outside the table).
pub fn paper_theta_linear(d: f64) -> f64 {
    PAPER_FIG13
        .windows(2)
        .find(|w| (w[0].0..=w[1].0).contains(&d))
        .map_or(f64::NAN, |w| {
            w[0].1 + (d - w[0].0) * (w[1].1 - w[0].1) / (w[1].0 - w[0].0)
        })
}
