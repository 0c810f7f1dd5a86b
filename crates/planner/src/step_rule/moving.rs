//! Moving ships: eqs. 12–20, a ship on a conflicting course as a virtual static disc at the
//! crossing point, passed astern.

use cgtc_cells::Pose;
use cgtc_fit::find_root;
use cgtc_mmg::frame::{deg_to_rad, rad_to_deg};
use nalgebra::{Point2, Vector2};

use crate::context::geometry::{bearing_deg, dir};
use crate::context::PlanContext;
use crate::plan::Side;

#[derive(Debug, Clone, Copy, PartialEq)]
/// Whose disc it is.
pub(crate) enum Owner {
    Obstacle(usize),
    Ship(usize),
}

#[derive(Debug, Clone, Copy)]
/// A disc the tangent rule avoids: an obstacle grown by the margin, or a ship's virtual disc.
pub(crate) struct Disc {
    pub(super) center: Point2<f64>,
    pub(super) radius_m: f64,
    pub(super) owner: Owner,
    pub(super) forced: Option<Side>,
    /// R_x for a virtual disc (the radius of the paper; `radius_m` is the equivalent radius of
    /// the heading eq. 17 gives).
    pub(super) rx_m: f64,
}

impl PlanContext {
    /// True when ship `j` is behind the closest point of approach and the distance is opening.
    pub(super) fn past_and_opening(&self, j: usize, pose: &Pose, t: f64) -> bool {
        let (o, vo) = self.ship_at(j, t);
        let w = vo - dir(pose.heading_deg) * self.speed_mps;
        (o - pose.point()).dot(&w) >= 0.0
    }

    /// Eqs. 12–20 for ship `j`: `None` when the own ship may keep the heading `heading_deg`.
    pub(super) fn virtual_disc(
        &self,
        j: usize,
        pose: &Pose,
        t: f64,
        heading_deg: f64,
        scale: f64,
    ) -> Option<Disc> {
        let (ship, ship_velocity) = self.ship_at(j, t);
        let e = Encounter {
            own: pose.point(),
            own_heading_deg: heading_deg,
            own_speed_mps: self.speed_mps,
            own_domain_m: self.domain_m,
            ship,
            ship_velocity,
            ship_speed_mps: self.scenario.ships[j].speed_mps,
            ship_domain_m: self.scenario.ships[j].domain_radius_m,
        };
        virtual_disc(&e, scale).map(|v| Disc {
            center: v.center,
            radius_m: v.radius_m,
            owner: Owner::Ship(j),
            forced: Some(v.side),
            rx_m: v.rx_m,
        })
    }
}

/// The own ship and one moving ship at one instant, as eqs. 12–20 see them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Encounter {
    /// Own position C (m).
    pub(crate) own: Point2<f64>,
    /// The own heading considered (deg).
    pub(crate) own_heading_deg: f64,
    /// Own speed V_S (m/s).
    pub(crate) own_speed_mps: f64,
    /// Own domain radius (m; the paper's R in eqs. 16–17).
    pub(crate) own_domain_m: f64,
    /// The ship's position O (m).
    pub(crate) ship: Point2<f64>,
    /// The ship's velocity (m/s, east/north).
    pub(crate) ship_velocity: Vector2<f64>,
    /// The ship's speed V_O (m/s; the velocity's norm).
    pub(crate) ship_speed_mps: f64,
    /// The ship's domain radius R_o (m).
    pub(crate) ship_domain_m: f64,
}

/// A moving ship's virtual static disc: centre M, the paper's radius R_x, the equivalent radius
/// (of the disc at M whose tangent from C is the heading eq. 17 gives) and the side to pass on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct VirtualDisc {
    pub(crate) center: Point2<f64>,
    pub(crate) radius_m: f64,
    pub(crate) rx_m: f64,
    pub(crate) side: Side,
}

/// Eqs. 12–20: `None` when the own ship may keep its heading (the ship is past and opening,
/// or eq. 12 or 13 holds and the closest approach keeps the domains apart); else the virtual
/// disc at the crossing point M of least R_x (scaled by `scale`) that eq. 14 allows, passed
/// astern of the ship (toward the side it comes from).
pub(crate) fn virtual_disc(e: &Encounter, scale: f64) -> Option<VirtualDisc> {
    let c = e.own;
    let u = dir(e.own_heading_deg);
    let vs = e.own_speed_mps;
    let (o, vo) = (e.ship, e.ship_velocity);
    let v_o = vo.norm();
    let p = o - c;
    let w = vo - u * vs;
    if p.dot(&w) >= 0.0 {
        return None; // past and opening
    }
    let rsum = e.own_domain_m + e.ship_domain_m;
    let tcpa = -p.dot(&w) / w.norm_squared().max(1e-12);
    let dcpa = (p + w * tcpa).norm();
    // Crossing point M of the own heading line and the ship's course line, both ahead.
    let m = {
        let oh = if v_o > 0.0 {
            vo / v_o
        } else {
            Vector2::zeros()
        };
        let det = -u.x * oh.y + oh.x * u.y;
        let crossing = if det.abs() > 1e-9 {
            let s = (-(p.x) * oh.y + oh.x * p.y) / det;
            let q = (u.x * p.y - u.y * p.x) / det;
            (s > 0.0 && q > 0.0).then(|| c + u * s)
        } else {
            None
        };
        match crossing {
            Some(m) => m,
            // Parallel or diverging lines: the own position at the closest approach.
            None if dcpa < rsum => c + u * (vs * tcpa),
            None => return None,
        }
    };
    let l_cm = (m - c).norm();
    let l_om = (m - o).norm();
    let keep12 = v_o <= (l_om - rsum) / l_cm * vs;
    let keep13 = l_cm > rsum && v_o >= l_om / (l_cm - rsum) * vs;
    if (keep12 || keep13) && dcpa >= rsum {
        return None;
    }
    // Pass astern: turn toward the side the ship comes from.
    let stbd = Vector2::new(u.y, -u.x);
    let across = vo.dot(&stbd);
    let side = if across > 1e-9 {
        Side::Port
    } else {
        Side::Starboard
    };
    let r = e.own_domain_m;
    let beta_cm = bearing_deg(&c, &m);
    let heading_for = |rx: f64| -> (f64, f64) {
        let ls = (l_cm * l_cm - rx * rx + r * r).max(0.0).sqrt();
        let ang =
            rad_to_deg((rx / l_cm).clamp(-1.0, 1.0).asin() + (r / ls).clamp(-1.0, 1.0).asin());
        (ls, ang)
    };
    let h = |rx: f64| -> f64 {
        let (ls, ang) = heading_for(rx);
        let cx = c + dir(beta_cm + side.sign() * ang) * ls;
        let ox = o + vo * (ls / vs);
        (ox - cx).norm() - rsum
    };
    let top = 0.999 * l_cm;
    const SCAN: usize = 400;
    let mut rx = top;
    let mut prev = (0.0, h(0.0));
    if prev.1 >= 0.0 {
        rx = 0.0;
    } else {
        for i in 1..=SCAN {
            let x = top * i as f64 / SCAN as f64;
            let hx = h(x);
            if hx >= 0.0 {
                rx = find_root(h, prev.0, x, 1e-6).unwrap_or(x);
                break;
            }
            prev = (x, hx);
        }
    }
    let rx = (rx * scale).min(top);
    let (_, ang) = heading_for(rx);
    Some(VirtualDisc {
        center: m,
        radius_m: l_cm * deg_to_rad(ang.min(89.9)).sin(),
        rx_m: rx,
        side,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An encounter from positions, headings and speeds (deg, m/s).
    #[allow(clippy::too_many_arguments)]
    fn encounter(
        own: (f64, f64),
        heading_deg: f64,
        own_speed: f64,
        own_domain: f64,
        ship: (f64, f64),
        course_deg: f64,
        ship_speed: f64,
        ship_domain: f64,
    ) -> Encounter {
        Encounter {
            own: Point2::new(own.0, own.1),
            own_heading_deg: heading_deg,
            own_speed_mps: own_speed,
            own_domain_m: own_domain,
            ship: Point2::new(ship.0, ship.1),
            ship_velocity: dir(course_deg) * ship_speed,
            ship_speed_mps: ship_speed,
            ship_domain_m: ship_domain,
        }
    }

    /// The expected values of these cases were worked out by a colleague from the paper's
    /// eqs. 12–20 alone (a Python script that never saw this code: M from the two course
    /// lines, eqs. 12/13, the least R_x with eq. 14 by a 400 001-point scan and bisection to
    /// 1e-9 m). Case A also in closed form: equal speeds and distances to M = (0, 3000), so
    /// R_x = r = 300 m puts O_x on M and C_x at 2·3000·sin(asin 0.1) = 600 m = R_sum from it;
    /// the equivalent radius is 3000 sin(2 asin 0.1) = 596.992462 m.
    #[test]
    fn virtual_discs_of_hand_solved_crossings() {
        let cases = [
            // A: a ship from starboard on a collision course, equal speeds.
            (
                encounter(
                    (0.0, 0.0),
                    0.0,
                    6.1733,
                    300.0,
                    (3000.0, 3000.0),
                    270.0,
                    6.1733,
                    300.0,
                ),
                Some((Side::Starboard, (0.0, 3000.0), 300.0, 596.992462)),
            ),
            // B: a slower ship from port.
            (
                encounter(
                    (0.0, 0.0),
                    0.0,
                    6.0,
                    300.0,
                    (-2500.0, 4000.0),
                    90.0,
                    4.0,
                    300.0,
                ),
                Some((Side::Port, (0.0, 4000.0), 127.252118, 426.054310)),
            ),
            // C: a slow ship from starboard: eq. 12 holds and the closest approach is 1897 m.
            (
                encounter(
                    (0.0, 0.0),
                    0.0,
                    6.0,
                    300.0,
                    (3000.0, 3000.0),
                    270.0,
                    2.0,
                    300.0,
                ),
                None,
            ),
            // D: oblique courses, larger domains.
            (
                encounter(
                    (100.0, -200.0),
                    30.0,
                    6.0,
                    600.0,
                    (4000.0, 1500.0),
                    300.0,
                    5.0,
                    900.0,
                ),
                Some((
                    Side::Starboard,
                    (1811.12159, 2763.74954),
                    575.831304,
                    1157.66312,
                )),
            ),
            // E: a ship behind, crossing astern: past and opening.
            (
                encounter(
                    (0.0, 0.0),
                    0.0,
                    6.0,
                    300.0,
                    (0.0, -2000.0),
                    90.0,
                    6.0,
                    300.0,
                ),
                None,
            ),
        ];
        for (k, (e, want)) in cases.iter().enumerate() {
            let got = virtual_disc(e, 1.0);
            match (got, want) {
                (None, None) => {}
                (Some(v), Some((side, m, rx, radius))) => {
                    assert_eq!(v.side, *side, "case {k}");
                    assert!(
                        (v.center - Point2::new(m.0, m.1)).norm() < 1e-4,
                        "case {k}: {v:?}"
                    );
                    assert!(
                        (v.rx_m - rx).abs() < 1e-5,
                        "case {k}: R_x {} vs {rx}",
                        v.rx_m
                    );
                    assert!(
                        (v.radius_m - radius).abs() < 1e-5,
                        "case {k}: radius {} vs {radius}",
                        v.radius_m
                    );
                }
                _ => panic!("case {k}: got {got:?}, want {want:?}"),
            }
        }
    }

    #[test]
    fn a_larger_scale_grows_the_disc() {
        let e = encounter(
            (0.0, 0.0),
            0.0,
            6.0,
            300.0,
            (-2500.0, 4000.0),
            90.0,
            4.0,
            300.0,
        );
        let (a, b) = (
            virtual_disc(&e, 1.0).expect("disc"),
            virtual_disc(&e, 1.25).expect("disc"),
        );
        assert!((b.rx_m - 1.25 * a.rx_m).abs() < 1e-9);
        assert!(b.radius_m > a.radius_m);
    }
}
