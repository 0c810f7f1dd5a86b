//! Standard manoeuvres and the IMO MSC.137(76) criteria.
//!
//! Every manoeuvre starts from steady straight running at the service speed with the propeller at
//! the self-propulsion rate, held constant (as in sea trials), heading north from the origin.
//! Indices are interpolated linearly between integration steps at the exact heading change.

use serde::Serialize;

use crate::error::MmgError;
use crate::frame::{deg_to_rad, rad_to_deg};
use crate::sim::{Helm, ShipState, Simulator};

/// Longest simulated time of a manoeuvre, in ship-length transit times L/U (a 35° turning circle
/// of a sluggish tanker takes about 40).
pub const MAX_MANOEUVRE_TRANSITS: f64 = 400.0;

/// Heading change (deg) at which the steady turning phase is sampled: 1.5 turns in, well past the
/// transient of any ship that turns at all.
pub const STEADY_TURN_SAMPLE_DEG: f64 = 540.0;

/// Results of a turning-circle test.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct TurningResult {
    /// Vessel name.
    pub vessel: String,
    /// Rudder angle ordered (deg, positive starboard).
    pub rudder_deg: f64,
    /// Approach speed (m/s).
    pub approach_speed_mps: f64,
    /// Propeller rate, held constant (rps).
    pub propeller_rps: f64,
    /// Advance at 90° heading change (m).
    pub advance_m: f64,
    /// Transfer at 90° heading change (m).
    pub transfer_m: f64,
    /// Tactical diameter: transfer at 180° (m).
    pub tactical_diameter_m: f64,
    /// Steady turning diameter (m), measured between the positions at 360° and 540°.
    pub steady_turning_diameter_m: f64,
    /// Advance / L.
    pub advance_over_l: f64,
    /// Transfer / L.
    pub transfer_over_l: f64,
    /// Tactical diameter / L.
    pub tactical_diameter_over_l: f64,
    /// Steady turning diameter / L.
    pub steady_turning_diameter_over_l: f64,
    /// Speed in the steady turn / approach speed.
    pub steady_speed_ratio: f64,
    /// Time to 90° heading change (s).
    pub time_to_90_s: f64,
    /// Time to 180° heading change (s).
    pub time_to_180_s: f64,
    /// Largest displacement of midship to the side opposite the turn before 90° (the kick, m).
    pub kick_m: f64,
    /// The same for the stern (the aft perpendicular, x = −L/2), where the kick is most visible.
    pub stern_kick_m: f64,
    /// IMO verdict (advance ≤ 4.5 L and tactical diameter ≤ 5 L); only for the full rudder angle.
    pub imo_pass: Option<bool>,
}

/// Results of a zig-zag test.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct ZigzagResult {
    /// Vessel name.
    pub vessel: String,
    /// Rudder and switching heading angle (deg).
    pub angle_deg: f64,
    /// Approach speed (m/s).
    pub approach_speed_mps: f64,
    /// First overshoot (deg).
    pub first_overshoot_deg: f64,
    /// Second overshoot (deg).
    pub second_overshoot_deg: f64,
    /// L/V (s), which sets the IMO limits.
    pub l_over_v_s: f64,
    /// IMO verdict for the 10/10 and 20/20 tests; `None` for other angles.
    pub imo_pass: Option<bool>,
}

/// Results of the initial turning test (10° rudder).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct InitialTurningResult {
    /// Vessel name.
    pub vessel: String,
    /// Distance travelled along the track until the heading changed 10° (m).
    pub distance_m: f64,
    /// The same over L.
    pub distance_over_l: f64,
    /// IMO verdict (≤ 2.5 L).
    pub imo_pass: bool,
}

/// Interpolates the state where |heading − ψ₀| first reaches `change_rad`.
fn at_heading_change(track: &[ShipState], psi0: f64, change_rad: f64) -> Option<ShipState> {
    let i = track
        .iter()
        .position(|s| (s.heading_rad - psi0).abs() >= change_rad)?;
    if i == 0 {
        return Some(track[0]);
    }
    let (a, b) = (&track[i - 1], &track[i]);
    let ha = (a.heading_rad - psi0).abs();
    let hb = (b.heading_rad - psi0).abs();
    let f = if hb > ha {
        (change_rad - ha) / (hb - ha)
    } else {
        1.0
    };
    Some(a.lerp(b, f))
}

fn check_angle(field: &str, angle_deg: f64, limit_deg: f64) -> Result<(), MmgError> {
    if !angle_deg.is_finite() || angle_deg == 0.0 || angle_deg.abs() > limit_deg {
        return Err(MmgError::InvalidArgument {
            field: field.into(),
            value: angle_deg,
            requirement: format!(
                "must be finite, non-zero and within the steering limit ±{limit_deg}°"
            ),
        });
    }
    Ok(())
}

impl Simulator {
    fn approach(&self) -> ShipState {
        ShipState::straight(0.0, 0.0, 0.0, self.ship().vessel().service_speed_mps)
    }

    fn max_time_s(&self) -> f64 {
        let v = self.ship().vessel();
        MAX_MANOEUVRE_TRANSITS * v.particulars.lpp_m / v.service_speed_mps
    }

    fn incomplete(&self, manoeuvre: &str, what: &str) -> MmgError {
        MmgError::Incomplete {
            manoeuvre: manoeuvre.into(),
            vessel: self.ship().vessel().name.clone(),
            limit_s: self.max_time_s(),
            what: what.into(),
        }
    }

    /// The turning-circle test with rudder `rudder_deg` (positive = starboard).
    ///
    /// ```
    /// use cgtc_mmg::{Ship, Simulator, Vessel};
    /// let sim = Simulator::constant_rate(Ship::new(Vessel::bundled("kvlcc2-l7")?)?)?;
    /// let t = sim.turning_circle(35.0)?;
    /// // The IMO criteria: advance at most 4.5 L, tactical diameter at most 5 L.
    /// assert_eq!(t.imo_pass, Some(true));
    /// assert!(t.advance_over_l < 4.5 && t.tactical_diameter_over_l < 5.0);
    /// # Ok::<(), cgtc_mmg::MmgError>(())
    /// ```
    pub fn turning_circle(&self, rudder_deg: f64) -> Result<TurningResult, MmgError> {
        self.turning_circle_track(rudder_deg).map(|(r, _)| r)
    }

    /// [`Simulator::turning_circle`] and the simulated track (to 540° of heading change).
    pub fn turning_circle_track(
        &self,
        rudder_deg: f64,
    ) -> Result<(TurningResult, Vec<ShipState>), MmgError> {
        let v = self.ship().vessel();
        check_angle("rudder_deg", rudder_deg, v.steering.limit_deg)?;
        let start = self.approach();
        let cmd = deg_to_rad(rudder_deg);
        let sample = deg_to_rad(STEADY_TURN_SAMPLE_DEG);
        let track = self.run(
            start,
            |_| Helm::Hold(cmd),
            |s| s.heading_rad.abs() >= sample,
            self.max_time_s(),
        )?;
        let name = "turning circle";
        let at90 = at_heading_change(&track, 0.0, deg_to_rad(90.0))
            .ok_or_else(|| self.incomplete(name, "the heading never changed 90°"))?;
        let at180 = at_heading_change(&track, 0.0, deg_to_rad(180.0))
            .ok_or_else(|| self.incomplete(name, "the heading never changed 180°"))?;
        let at360 = at_heading_change(&track, 0.0, deg_to_rad(360.0))
            .ok_or_else(|| self.incomplete(name, "the heading never changed 360°"))?;
        let at540 = at_heading_change(&track, 0.0, sample)
            .ok_or_else(|| self.incomplete(name, "the heading never changed 540°"))?;
        let side = rudder_deg.signum();
        // Original course is north from the origin: advance = north, transfer = east × side.
        let advance = at90.y_north_m;
        let transfer = side * at90.x_east_m;
        let tactical = side * at180.x_east_m;
        let steady = ((at540.x_east_m - at360.x_east_m).powi(2)
            + (at540.y_north_m - at360.y_north_m).powi(2))
        .sqrt();
        let kick = track
            .iter()
            .take_while(|s| s.heading_rad.abs() < deg_to_rad(90.0))
            .map(|s| -side * s.x_east_m)
            .fold(0.0, f64::max);
        let half_l = 0.5 * v.particulars.lpp_m;
        let stern_kick = track
            .iter()
            .take_while(|s| s.heading_rad.abs() < deg_to_rad(90.0))
            .map(|s| -side * (s.x_east_m - half_l * s.heading_rad.sin()))
            .fold(0.0, f64::max);
        let l = v.particulars.lpp_m;
        let imo_pass = ((rudder_deg.abs() - v.steering.limit_deg).abs() < 1e-9)
            .then_some(advance <= 4.5 * l && tactical <= 5.0 * l);
        let propeller_rps = match self.mode() {
            crate::PropellerMode::Constant { rps } => rps,
            crate::PropellerMode::Governor(g) => g.base_rps,
        };
        let result = TurningResult {
            vessel: v.name.clone(),
            rudder_deg,
            approach_speed_mps: v.service_speed_mps,
            propeller_rps,
            advance_m: advance,
            transfer_m: transfer,
            tactical_diameter_m: tactical,
            steady_turning_diameter_m: steady,
            advance_over_l: advance / l,
            transfer_over_l: transfer / l,
            tactical_diameter_over_l: tactical / l,
            steady_turning_diameter_over_l: steady / l,
            steady_speed_ratio: at540.speed_mps() / v.service_speed_mps,
            time_to_90_s: at90.t_s,
            time_to_180_s: at180.t_s,
            kick_m: kick,
            stern_kick_m: stern_kick,
            imo_pass,
        };
        Ok((result, track))
    }

    /// The zig-zag test `angle`/`angle`, first to starboard.
    pub fn zigzag(&self, angle_deg: f64) -> Result<ZigzagResult, MmgError> {
        self.zigzag_track(angle_deg).map(|(r, _)| r)
    }

    /// [`Simulator::zigzag`] and the simulated track (to the third switch of the rudder).
    pub fn zigzag_track(&self, angle_deg: f64) -> Result<(ZigzagResult, Vec<ShipState>), MmgError> {
        let v = self.ship().vessel();
        check_angle("angle_deg", angle_deg, v.steering.limit_deg)?;
        let a = deg_to_rad(angle_deg.abs());
        let mut cmd = a;
        let switches = std::cell::Cell::new(0usize);
        let mut peaks = [0.0f64; 2];
        let track = self.run(
            self.approach(),
            |s| {
                // Switch when the heading passes the check angle on the commanded side.
                let psi = s.heading_rad;
                if (cmd > 0.0 && psi >= a) || (cmd < 0.0 && psi <= -a) {
                    cmd = -cmd;
                    switches.set(switches.get() + 1);
                }
                let k = switches.get();
                if (1..=2).contains(&k) {
                    let p = &mut peaks[k - 1];
                    *p = p.max(psi.abs());
                }
                Helm::Hold(cmd)
            },
            |_| switches.get() >= 3,
            self.max_time_s(),
        )?;
        if switches.get() < 3 {
            return Err(self.incomplete("zig-zag", "the heading did not reach three switches"));
        }
        let first = rad_to_deg(peaks[0] - a);
        let second = rad_to_deg(peaks[1] - a);
        let l_over_v = v.particulars.lpp_m / v.service_speed_mps;
        let imo_pass = if (angle_deg.abs() - 10.0).abs() < 1e-9 {
            let lim1 = if l_over_v < 10.0 {
                10.0
            } else if l_over_v >= 30.0 {
                20.0
            } else {
                5.0 + 0.5 * l_over_v
            };
            let lim2 = if l_over_v < 10.0 {
                25.0
            } else if l_over_v >= 30.0 {
                40.0
            } else {
                17.5 + 0.75 * l_over_v
            };
            Some(first <= lim1 && second <= lim2)
        } else if (angle_deg.abs() - 20.0).abs() < 1e-9 {
            Some(first <= 25.0)
        } else {
            None
        };
        let result = ZigzagResult {
            vessel: v.name.clone(),
            angle_deg: angle_deg.abs(),
            approach_speed_mps: v.service_speed_mps,
            first_overshoot_deg: first,
            second_overshoot_deg: second,
            l_over_v_s: l_over_v,
            imo_pass,
        };
        Ok((result, track))
    }

    /// The initial turning test: 10° starboard rudder, distance travelled to 10° heading change.
    pub fn initial_turning(&self) -> Result<InitialTurningResult, MmgError> {
        let v = self.ship().vessel();
        let cmd = deg_to_rad(10.0);
        let target = deg_to_rad(10.0);
        let track = self.run(
            self.approach(),
            |_| Helm::Hold(cmd),
            |s| s.heading_rad >= target,
            self.max_time_s(),
        )?;
        let end = at_heading_change(&track, 0.0, target)
            .ok_or_else(|| self.incomplete("initial turning", "the heading never changed 10°"))?;
        let mut distance = 0.0;
        let mut last = track[0];
        for s in track.iter().skip(1) {
            let stop = s.t_s >= end.t_s;
            let p = if stop { &end } else { s };
            distance += ((p.x_east_m - last.x_east_m).powi(2)
                + (p.y_north_m - last.y_north_m).powi(2))
            .sqrt();
            last = *p;
            if stop {
                break;
            }
        }
        let l = v.particulars.lpp_m;
        Ok(InitialTurningResult {
            vessel: v.name.clone(),
            distance_m: distance,
            distance_over_l: distance / l,
            imo_pass: distance <= 2.5 * l,
        })
    }
}
