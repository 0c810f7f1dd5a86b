//! The relational functions (paper Section 4.2, Fig. 16): six polynomial fits linking rudder
//! angle δ, end heading change θ and central angle α, each with its degree chosen by the
//! level-off rule of `cgtc-fit`, and the correlations of eq. 2.

use cgtc_fit::{pearson, select_degree, Fit};
use serde::{Deserialize, Serialize};

use crate::cell::Cell;
use crate::error::CellError;

/// One fitted relation y = f(x).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Relation {
    /// Name, e.g. `theta_of_delta`.
    pub name: String,
    /// The chosen fit.
    pub fit: Fit,
    /// Residual standard deviation (deg) by degree 1, 2, … (the paper's Fig. 14 (b)).
    pub std_by_degree_deg: Vec<f64>,
    /// Pearson correlation of x and y.
    pub correlation: f64,
}

impl Relation {
    fn build(name: &str, x: &[f64], y: &[f64], max_degree: usize) -> Result<Relation, CellError> {
        let err = |source| CellError::Fit {
            relation: name.to_string(),
            source,
        };
        let sel = select_degree(x, y, max_degree).map_err(err)?;
        Ok(Relation {
            name: name.to_string(),
            std_by_degree_deg: sel.fits.iter().map(|f| f.residual_std).collect(),
            correlation: pearson(x, y).map_err(err)?,
            fit: sel.chosen_fit().clone(),
        })
    }

    /// f(x), with x clamped to the fitted domain (a polynomial must not be extrapolated).
    pub fn eval(&self, x: f64) -> f64 {
        let (lo, hi) = self.fit.domain;
        self.fit.polynomial.eval(x.clamp(lo, hi))
    }

    /// The chosen degree.
    pub fn degree(&self) -> usize {
        self.fit.degree()
    }
}

/// The six relations of Fig. 16.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RelationalFunctions {
    /// θ(δ) (eq. 3).
    pub theta_of_delta: Relation,
    /// α(δ).
    pub alpha_of_delta: Relation,
    /// δ(θ).
    pub delta_of_theta: Relation,
    /// δ(α).
    pub delta_of_alpha: Relation,
    /// θ(α): the f of eq. 7–8.
    pub theta_of_alpha: Relation,
    /// α(θ).
    pub alpha_of_theta: Relation,
}

impl RelationalFunctions {
    /// Fits all six relations to the cells.
    pub fn fit(cells: &[Cell], max_degree: usize) -> Result<Self, CellError> {
        let d: Vec<f64> = cells.iter().map(|c| c.rudder_deg).collect();
        let t: Vec<f64> = cells.iter().map(|c| c.heading_change_deg).collect();
        let a: Vec<f64> = cells.iter().map(|c| c.central_angle_deg).collect();
        Ok(RelationalFunctions {
            theta_of_delta: Relation::build("theta_of_delta", &d, &t, max_degree)?,
            alpha_of_delta: Relation::build("alpha_of_delta", &d, &a, max_degree)?,
            delta_of_theta: Relation::build("delta_of_theta", &t, &d, max_degree)?,
            delta_of_alpha: Relation::build("delta_of_alpha", &a, &d, max_degree)?,
            theta_of_alpha: Relation::build("theta_of_alpha", &a, &t, max_degree)?,
            alpha_of_theta: Relation::build("alpha_of_theta", &t, &a, max_degree)?,
        })
    }

    /// All six, in a fixed order.
    pub fn all(&self) -> [&Relation; 6] {
        [
            &self.theta_of_delta,
            &self.alpha_of_delta,
            &self.delta_of_theta,
            &self.delta_of_alpha,
            &self.theta_of_alpha,
            &self.alpha_of_theta,
        ]
    }
}
