//! Figs. 13 and 14: heading change against rudder angle, and the polynomial degree chosen by the
//! level-off rule, for the paper's Fig. 13 table (fitted here by `cgtc-fit`) and for our library.
//!
//! Public, as every experiment's module is: its `run` and result types are named through it
//! (`fits::run`, `fits::FitComparison`).

use std::fmt::Write as _;

use cgtc_plot::{Figure, Style};
use serde_json::{json, Value};

use crate::free_water::FreeWater;
use crate::paper::{paper_theta, PAPER_FIG13};
use crate::{Context, Result};

/// Highest polynomial degree tried on the paper's 12 points (as for our relations).
const MAX_DEGREE: usize = 7;

/// The degree selection of one θ(δ) data set.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct DegreeFit {
    /// Pearson's correlation of δ and θ.
    pub correlation: f64,
    /// The degree the level-off rule chooses.
    pub chosen_degree: usize,
    /// Residual standard deviation (deg) of the fits of degree 1, 2, ….
    pub std_by_degree_deg: Vec<f64>,
}

/// Figs. 13/14: the paper's table against our cells.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct FitComparison {
    /// The paper's Fig. 13 table, fitted by `cgtc-fit` (the paper reports r = 0.9957, degree 3).
    pub paper: DegreeFit,
    /// θ(δ) of our library (its stored relation).
    pub ours: DegreeFit,
    /// Our θ(δ) polynomial in powers of δ, ascending.
    pub ours_coefficients: Vec<f64>,
    /// Our interpolated θ (deg) at each of the paper's rudder angles; `None` beyond our range.
    pub ours_at_paper_rudders: Vec<(f64, Option<f64>)>,
    /// Our heading change (deg) at δ = −5°.
    pub ours_theta_at_minus_5_deg: f64,
    /// Our starboard cut: the largest rudder angle (deg) of the library.
    pub rudder_max_deg: f64,
    /// (rudder δ, heading change θ) of every cell (deg), in library order.
    pub cells: Vec<(f64, f64)>,
}

/// Fits the paper's table and reads our library's θ(δ).
pub fn run(ctx: &Context) -> Result<FitComparison> {
    let lib = &ctx.library;
    let pd: Vec<f64> = PAPER_FIG13.iter().map(|p| p.0).collect();
    let pt: Vec<f64> = PAPER_FIG13.iter().map(|p| p.1).collect();
    let paper_sel = cgtc_fit::select_degree(&pd, &pt, MAX_DEGREE)?;
    let paper = DegreeFit {
        correlation: cgtc_fit::pearson(&pd, &pt)?,
        chosen_degree: paper_sel.chosen_fit().degree(),
        std_by_degree_deg: paper_sel.fits.iter().map(|f| f.residual_std).collect(),
    };
    let rel = &lib.fits().theta_of_delta;
    Ok(FitComparison {
        paper,
        ours: DegreeFit {
            correlation: rel.correlation,
            chosen_degree: rel.degree(),
            std_by_degree_deg: rel.std_by_degree_deg.clone(),
        },
        ours_coefficients: rel.fit.polynomial.power_coefficients(),
        ours_at_paper_rudders: PAPER_FIG13
            .iter()
            .map(|(d, _)| (*d, lib.interpolate(*d).ok().map(|c| c.heading_change_deg)))
            .collect(),
        ours_theta_at_minus_5_deg: lib.angles(-5.0).map_or(f64::NAN, |a| a.0),
        rudder_max_deg: lib.rudder_max_deg(),
        cells: lib
            .cells()
            .iter()
            .map(|c| (c.rudder_deg, c.heading_change_deg))
            .collect(),
    })
}

impl FitComparison {
    /// The report's section "Fig. 13 / 14".
    pub fn report(&self) -> String {
        let mut r = String::new();
        let (paper, ours) = (&self.paper, &self.ours);
        let _ = writeln!(r, "## Fig. 13 / 14: rudder angle and heading, fits by degree\n\n| δ (°) | paper θ (°) | ours θ (°) | difference |\n|---|---|---|---|");
        for ((d, p), (_, o)) in PAPER_FIG13.iter().zip(&self.ours_at_paper_rudders) {
            match o {
                Some(o) => {
                    let _ = writeln!(r, "| {d} | {p:.2} | {o:.2} | {:+.2} |", o - p);
                }
                None => {
                    let _ = writeln!(
                        r,
                        "| {d} | {p:.2} | — (beyond our starboard cut at {:.2}°) | |",
                        self.rudder_max_deg
                    );
                }
            }
        }
        let std_row = |v: &[f64]| {
            v.iter()
                .map(|x| format!("{x:.3}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let n = self.cells.len();
        let _ = writeln!(r, "\n| | correlation r | chosen degree | residual std by degree 1… (°) |\n|---|---|---|---|\n| paper's table (fitted by cgtc-fit) | {:.4} (paper: 0.9957) | {} (paper: 3) | {} |\n| our library ({n} cells) | {:.4} | {} | {} |\n", paper.correlation, paper.chosen_degree, std_row(&paper.std_by_degree_deg), ours.correlation, ours.chosen_degree, std_row(&ours.std_by_degree_deg));
        let diffs: Vec<(f64, f64)> = PAPER_FIG13
            .iter()
            .zip(&self.ours_at_paper_rudders)
            .filter_map(|((d, p), (_, o))| o.map(|o| (*d, o - p)))
            .collect();
        let rms =
            (diffs.iter().map(|(_, e)| e * e).sum::<f64>() / diffs.len().max(1) as f64).sqrt();
        let (worst_at, worst) =
            diffs
                .iter()
                .copied()
                .fold((f64::NAN, 0.0f64), |(wd, w), (d, e)| {
                    if e.abs() > w.abs() {
                        (d, e)
                    } else {
                        (wd, w)
                    }
                });
        // The identification's parameter count, from its own list (`cgtc_cells::identify`).
        let identified = cgtc_cells::identify::PAPER_SHIP_PARAMETERS.len();
        let _ = writeln!(r, "The paper's ship data are not public. Ours (`paper-usv`) has {identified} parameters identified from these twelve points and the first and second commands of Table 1 (`cargo xtask identify-paper-ship`, docs/vessels.md): its cells differ from the paper's by {rms:.2}° RMS over the {} points of our range, at most {worst:+.2}° at δ = {worst_at}° (at −5° ours turn {:.1}°, the paper's {:.1}°), and reach +90° at {:+.2}° instead of +31°. Our {n} noise-free points keep improving to degree {} by the same level-off rule that gives the paper's degree {} on its 12 points.\n", diffs.len(), self.ours_theta_at_minus_5_deg, paper_theta(-5.0), self.rudder_max_deg, ours.chosen_degree, paper.chosen_degree);
        r
    }

    /// Fig. 13 (θ against δ, our cells and the paper's points) and Fig. 14 (residual std by
    /// degree): (file name, SVG).
    pub fn figures(&self) -> Vec<(String, String)> {
        let mut f = Figure::new(640.0, 440.0, (-38.0, 34.0), (-100.0, 100.0), false);
        f.labels(
            "Fig. 13: heading change against rudder angle",
            "rudder δ (deg)",
            "heading change θ (deg)",
        );
        f.polyline(&self.cells, Style::line("#1f77b4", 1.8));
        for (d, t) in PAPER_FIG13 {
            f.dot(d, t, 3.5, "#d62728");
        }
        f.legend("#1f77b4", "our cells");
        f.legend("#d62728", "the paper's Fig. 13 table");
        let (paper_std, ours_std) = (&self.paper.std_by_degree_deg, &self.ours.std_by_degree_deg);
        let ymax = paper_std
            .iter()
            .chain(ours_std)
            .copied()
            .fold(0.0, f64::max);
        let mut g = Figure::new(640.0, 440.0, (0.5, 7.5), (0.0, 1.05 * ymax), false);
        g.labels(
            "Fig. 14: residual standard deviation by degree",
            "degree",
            "residual std (deg)",
        );
        let by_degree = |v: &[f64]| -> Vec<(f64, f64)> {
            v.iter()
                .enumerate()
                .map(|(k, v)| ((k + 1) as f64, *v))
                .collect()
        };
        g.polyline(&by_degree(paper_std), Style::line("#d62728", 1.8));
        g.polyline(&by_degree(ours_std), Style::line("#1f77b4", 1.8));
        g.legend("#d62728", "paper's data");
        g.legend("#1f77b4", "our library");
        vec![
            ("fig13-theta-of-delta.svg".into(), f.to_svg()),
            ("fig14-std-vs-degree.svg".into(), g.to_svg()),
        ]
    }

    /// `results.json`'s `fit`: both degree selections, our coefficients, and the neutral and
    /// settled rudder angles of the free-water experiment (Table 1).
    pub fn to_json(&self, free_water: &FreeWater) -> Value {
        let (paper, ours) = (&self.paper, &self.ours);
        json!({
            "paper": {"correlation": paper.correlation, "chosen_degree": paper.chosen_degree, "std_by_degree_deg": paper.std_by_degree_deg},
            "ours": {"correlation": ours.correlation, "chosen_degree": ours.chosen_degree, "std_by_degree_deg": ours.std_by_degree_deg, "coefficients": self.ours_coefficients, "neutral_rudder_deg": free_water.neutral_rudder_deg, "neutral_rudder_eq8_deg": free_water.neutral_rudder_eq8_deg, "table1_settled_rudder_deg": free_water.procedure.shape.settled_rudder_deg},
            "ours_at_paper_rudders": self.ours_at_paper_rudders.iter().map(|(d, t)| json!([d, t])).collect::<Vec<_>>(),
        })
    }
}
