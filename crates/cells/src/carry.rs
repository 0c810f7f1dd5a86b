//! The state a cell hands on at its end ([`Carry`]: the residual of steady straight running
//! rule 1 allows) and a cell's first-order response to it ([`Sensitivity`]): plain data and
//! arithmetic, below the cells that store them and the poses that carry them. How they are
//! measured and why they splice cells exactly is `splice`'s story.

use serde::{Deserialize, Serialize};

/// Relative size of the start perturbations of [`crate::CellSimulator::sensitivity`]: 1e-3 of u₀ in
/// sway and surge and of u₀/L in yaw, the size of the rule-1 tolerances (so the derivative is
/// taken at the scale of the residuals it will be applied to).
pub const SENSITIVITY_PERTURBATION: f64 = 1e-3;

/// First-order response of a cell to a start that is not exactly steady: the derivatives of the
/// state at the cell's (nominal) end time with respect to the start's sway v, yaw rate r and surge
/// u. Rows: end x (m, cell frame), end y (m), end heading (deg), end v (m/s), end r (rad/s),
/// end u (m/s); columns: start v (m/s), r (rad/s), u (m/s).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
pub struct Sensitivity {
    /// The 6 × 3 derivative matrix, row-major.
    pub d_end: [[f64; 3]; 6],
}

impl Sensitivity {
    /// For a start carrying `c`: the change of the end (x m and y m in the cell frame, heading
    /// deg) and of the end state (v m/s, r rad/s, u m/s).
    pub fn apply(&self, c: &Carry) -> ([f64; 3], [f64; 3]) {
        let x = [c.v_mps, c.r_radps, c.du_mps];
        let row =
            |i: usize| self.d_end[i][0] * x[0] + self.d_end[i][1] * x[1] + self.d_end[i][2] * x[2];
        ([row(0), row(1), row(2)], [row(3), row(4), row(5)])
    }

    /// Linear interpolation towards `other` by `w` (0: self, 1: other).
    pub fn lerp(&self, other: &Sensitivity, w: f64) -> Sensitivity {
        let mut d_end = self.d_end;
        for (row, o) in d_end.iter_mut().zip(&other.d_end) {
            for (a, b) in row.iter_mut().zip(o) {
                *a += (b - *a) * w;
            }
        }
        Sensitivity { d_end }
    }
}

/// A cell of sensitivity `s` and own end state `own` laid from `carry`: the end's shift (cell
/// frame x m, y m, heading deg) and the end state.
pub(crate) fn carry_through(s: &Sensitivity, own: &Carry, carry: &Carry) -> ([f64; 3], Carry) {
    let (d, e) = s.apply(carry);
    (
        d,
        Carry {
            v_mps: own.v_mps + e[0],
            r_radps: own.r_radps + e[1],
            du_mps: own.du_mps + e[2],
        },
    )
}

/// The ship's state at a cell end relative to steady straight running at u₀: sway, yaw rate and
/// surge excess. Rule 1 bounds it (|v|/u₀, |r| L/U and |u − u₀|/u₀ below the tolerances); laid
/// end to end, each cell passes it to the next through its [`Sensitivity`], and a pose that
/// carries it ([`crate::Pose::carry`]) describes the ship completely to first order.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Carry {
    /// Sway v (m/s).
    pub v_mps: f64,
    /// Yaw rate r (rad/s, positive to starboard).
    pub r_radps: f64,
    /// Surge u − u₀ (m/s).
    pub du_mps: f64,
}

impl Carry {
    /// Steady straight running: nothing carried.
    pub const STEADY: Carry = Carry {
        v_mps: 0.0,
        r_radps: 0.0,
        du_mps: 0.0,
    };

    /// Linear interpolation towards `other` by `w`.
    pub fn lerp(&self, other: &Carry, w: f64) -> Carry {
        let l = |a: f64, b: f64| a + (b - a) * w;
        Carry {
            v_mps: l(self.v_mps, other.v_mps),
            r_radps: l(self.r_radps, other.r_radps),
            du_mps: l(self.du_mps, other.du_mps),
        }
    }

    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        self.v_mps.is_finite() && self.r_radps.is_finite() && self.du_mps.is_finite()
    }
}
