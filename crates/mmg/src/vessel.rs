//! The vessel description: everything the MMG model needs to know about one ship, stored as RON.
//!
//! Field names follow the MMG standard method's symbols (Yasukawa & Yoshimura 2015) so that a
//! naval architect can check a file against a paper line by line. Dimensional fields carry their
//! unit in the name; the hull and interaction coefficients are non-dimensional (primes dropped).
//! Loading validates every field (finite, sign, range) and names the field at fault.

use serde::{Deserialize, Serialize};

use crate::error::MmgError;

/// One ship: main particulars, inertia, hull, propeller, rudder, steering gear and engine.
///
/// ```
/// use cgtc_mmg::{MmgError, Vessel};
/// let v = Vessel::bundled("paper-usv")?;
/// // A vessel file is RON: what `to_ron` writes, `from_ron` reads back (and validates).
/// assert_eq!(Vessel::from_ron(&v.to_ron(), "round trip")?, v);
/// // A field out of range is refused with its path.
/// let bad = v.to_ron().replacen("lpp_m: ", "lpp_m: -", 1);
/// match Vessel::from_ron(&bad, "bad.ron") {
///     Err(MmgError::InvalidField { field, .. }) => assert_eq!(field, "particulars.lpp_m"),
///     other => panic!("expected an invalid field, got {other:?}"),
/// }
/// # Ok::<(), MmgError>(())
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Vessel {
    /// Short identifier, e.g. `kvlcc2-l7`. Cell libraries record it.
    pub name: String,
    /// One line saying what ship this is and where its data come from.
    pub description: String,
    /// Main particulars.
    pub particulars: Particulars,
    /// Added masses and yaw inertia.
    pub inertia: Inertia,
    /// Hull force coefficients (non-dimensional, cubic MMG basis).
    pub hull: Hull,
    /// Propeller.
    pub propeller: Propeller,
    /// Rudder and hull–rudder interaction.
    pub rudder: Rudder,
    /// Steering gear.
    pub steering: SteeringGear,
    /// Engine limits and speed governor tuning.
    pub engine: Engine,
    /// Service (approach) speed in m/s: the steady straight-running speed of State A.
    pub service_speed_mps: f64,
}

/// Main particulars.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Particulars {
    /// Length between perpendiculars L_pp.
    pub lpp_m: f64,
    /// Moulded breadth B.
    pub breadth_m: f64,
    /// Draft d (even keel).
    pub draft_m: f64,
    /// Displacement volume ∇.
    pub displacement_m3: f64,
    /// Longitudinal centre of gravity from midship, positive forward (x_G).
    pub lcg_m: f64,
    /// Water density ρ.
    pub water_density_kgpm3: f64,
}

/// Added masses (non-dimensional on ½ρL²d and ½ρL⁴d) and the yaw radius of gyration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Inertia {
    /// Surge added mass m'_x.
    pub m_x: f64,
    /// Sway added mass m'_y.
    pub m_y: f64,
    /// Added yaw moment of inertia J'_z.
    pub j_z: f64,
    /// Yaw radius of gyration k_zz as a fraction of L_pp.
    pub k_zz_over_lpp: f64,
}

/// Hull force coefficients of the MMG standard method (non-dimensional).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct Hull {
    /// Straight-running resistance coefficient R'_0 (on ½ρLdU²).
    pub r0: f64,
    pub x_vv: f64,
    pub x_vr: f64,
    pub x_rr: f64,
    pub x_vvvv: f64,
    pub y_v: f64,
    pub y_r: f64,
    pub y_vvv: f64,
    pub y_vvr: f64,
    pub y_vrr: f64,
    pub y_rrr: f64,
    pub n_v: f64,
    pub n_r: f64,
    pub n_vvv: f64,
    pub n_vvr: f64,
    pub n_vrr: f64,
    pub n_rrr: f64,
}

/// Propeller and its wake.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Propeller {
    /// Diameter D_P.
    pub diameter_m: f64,
    /// Thrust coefficient K_T(J) = k0 + k1 J + k2 J².
    pub k_t: [f64; 3],
    /// Thrust deduction factor t_P.
    pub t_p: f64,
    /// Wake fraction in straight running w_P0.
    pub w_p0: f64,
    /// Longitudinal position of the propeller x'_P (fraction of L, from midship, forward positive).
    pub x_p: f64,
    /// How the wake fraction changes with the drift angle at the propeller.
    pub wake_model: WakeModel,
}

/// Propeller wake models; both appear in public MMG implementations.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum WakeModel {
    /// The standard method's form: (1 − w_P)/(1 − w_P0) = 1 + (1 − exp(−C1|β_P|))(C2 − 1),
    /// C2 = `c2_plus` for β_P > 0 and `c2_minus` otherwise.
    Standard {
        /// C1.
        c1: f64,
        /// C2 for β_P > 0.
        c2_plus: f64,
        /// C2 for β_P ≤ 0.
        c2_minus: f64,
    },
    /// The simpler variant w_P = w_P0 exp(−k β_P²) (k = 4 in the implementations that use it).
    Exponential {
        /// The exponent's coefficient k.
        k: f64,
    },
}

/// Rudder and its interaction with hull and propeller.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rudder {
    /// Profile area A_R.
    pub area_m2: f64,
    /// Span H_R.
    pub height_m: f64,
    /// Normal-force lift gradient f_α.
    pub f_alpha: f64,
    /// Ratio of rudder to propeller wake, ε.
    pub epsilon: f64,
    /// Propeller slipstream factor κ.
    pub kappa: f64,
    /// Steering resistance deduction t_R.
    pub t_r: f64,
    /// Rudder force increase factor a_H.
    pub a_h: f64,
    /// Position of the additional lateral force x'_H (fraction of L).
    pub x_h: f64,
    /// Rudder position x'_R (fraction of L; the force uses x_R = x'_R L).
    pub x_r: f64,
    /// Flow-straightening coefficient for β_R < 0, γ_R⁻.
    pub gamma_minus: f64,
    /// Flow-straightening coefficient for β_R ≥ 0, γ_R⁺.
    pub gamma_plus: f64,
    /// Effective longitudinal rudder position for the inflow angle, l'_R.
    pub l_r: f64,
}

/// Steering gear: a rate-limited actuator with a hard limit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SteeringGear {
    /// Largest rudder angle each side.
    pub limit_deg: f64,
    /// Largest rudder rate.
    pub rate_degps: f64,
}

/// Engine limits and the speed governor's closed-loop time constant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Engine {
    /// Lowest propeller rate the governor may set, as a fraction of the self-propulsion rate.
    pub min_rps_ratio: f64,
    /// Highest propeller rate the governor may set, as a fraction of the self-propulsion rate.
    pub max_rps_ratio: f64,
    /// Closed-loop time constant of the speed governor (critically damped design).
    pub governor_time_constant_s: f64,
}

/// The vessels bundled with the crate: name and RON text.
const BUNDLED: &[(&str, &str)] = &[
    ("kvlcc2-l7", include_str!("../vessels/kvlcc2-l7.ron")),
    ("kvlcc2", include_str!("../vessels/kvlcc2.ron")),
    ("paper-usv", include_str!("../vessels/paper-usv.ron")),
    (
        "paper-usv-empirical",
        include_str!("../vessels/paper-usv-empirical.ron"),
    ),
];

impl Vessel {
    /// Names of the bundled vessels.
    pub fn bundled_names() -> Vec<&'static str> {
        BUNDLED.iter().map(|(n, _)| *n).collect()
    }

    /// A bundled vessel by name.
    pub fn bundled(name: &str) -> Result<Vessel, MmgError> {
        let (_, text) =
            BUNDLED
                .iter()
                .find(|(n, _)| *n == name)
                .ok_or_else(|| MmgError::UnknownVessel {
                    name: name.to_string(),
                    known: Self::bundled_names().join(", "),
                })?;
        Self::from_ron(text, &format!("bundled vessel `{name}`"))
    }

    /// A bundled vessel by name, or a vessel file when `name_or_path` names an existing file or
    /// ends in `.ron`.
    pub fn load(name_or_path: &str) -> Result<Vessel, MmgError> {
        if BUNDLED.iter().any(|(n, _)| *n == name_or_path) {
            return Self::bundled(name_or_path);
        }
        let path = std::path::Path::new(name_or_path);
        if path.exists() || name_or_path.ends_with(".ron") {
            let text = crate::io::read_text_file(path, crate::io::MAX_INPUT_FILE_BYTES)?;
            return Self::from_ron(&text, name_or_path);
        }
        Err(MmgError::UnknownVessel {
            name: name_or_path.to_string(),
            known: Self::bundled_names().join(", "),
        })
    }

    /// Parses and validates RON text; `origin` names the source in errors.
    pub fn from_ron(text: &str, origin: &str) -> Result<Vessel, MmgError> {
        let vessel: Vessel = ron::from_str(text).map_err(|source| MmgError::Parse {
            origin: origin.to_string(),
            source: Box::new(source),
        })?;
        vessel.validate(origin)?;
        Ok(vessel)
    }

    /// The vessel as pretty RON (the format of the bundled files).
    pub fn to_ron(&self) -> String {
        let config = ron::ser::PrettyConfig::new().struct_names(true);
        // Serialising plain structs of floats and strings cannot fail.
        ron::ser::to_string_pretty(self, config).unwrap_or_default()
    }

    /// Checks every field: finite, of the right sign and in a physically meaningful range.
    pub fn validate(&self, origin: &str) -> Result<(), MmgError> {
        let c = Checker { origin };
        if self.name.trim().is_empty() {
            return Err(MmgError::InvalidText {
                origin: origin.to_string(),
                field: "name".into(),
                requirement: "must not be empty",
            });
        }
        let p = &self.particulars;
        c.positive("particulars.lpp_m", p.lpp_m)?;
        c.positive("particulars.breadth_m", p.breadth_m)?;
        c.positive("particulars.draft_m", p.draft_m)?;
        c.positive("particulars.displacement_m3", p.displacement_m3)?;
        c.range(
            "particulars.lcg_m",
            p.lcg_m,
            -0.2 * p.lpp_m,
            0.2 * p.lpp_m,
            "within ±0.2 L of midship",
        )?;
        c.range(
            "particulars.water_density_kgpm3",
            p.water_density_kgpm3,
            900.0,
            1100.0,
            "between 900 and 1100 kg/m³",
        )?;
        c.range(
            "particulars.displacement_m3",
            p.displacement_m3,
            0.3 * p.lpp_m * p.breadth_m * p.draft_m,
            p.lpp_m * p.breadth_m * p.draft_m,
            "block coefficient ∇/(L B d) between 0.3 and 1",
        )?;
        let i = &self.inertia;
        c.non_negative("inertia.m_x", i.m_x)?;
        c.non_negative("inertia.m_y", i.m_y)?;
        c.non_negative("inertia.j_z", i.j_z)?;
        c.range(
            "inertia.k_zz_over_lpp",
            i.k_zz_over_lpp,
            0.1,
            0.5,
            "between 0.1 and 0.5",
        )?;
        let h = &self.hull;
        c.positive("hull.r0", h.r0)?;
        for (name, value) in [
            ("hull.x_vv", h.x_vv),
            ("hull.x_vr", h.x_vr),
            ("hull.x_rr", h.x_rr),
            ("hull.x_vvvv", h.x_vvvv),
            ("hull.y_r", h.y_r),
            ("hull.y_vvv", h.y_vvv),
            ("hull.y_vvr", h.y_vvr),
            ("hull.y_vrr", h.y_vrr),
            ("hull.y_rrr", h.y_rrr),
            ("hull.n_vvv", h.n_vvv),
            ("hull.n_vvr", h.n_vvr),
            ("hull.n_vrr", h.n_vrr),
            ("hull.n_rrr", h.n_rrr),
        ] {
            c.finite(name, value)?;
        }
        c.negative("hull.y_v", h.y_v)?;
        c.negative("hull.n_v", h.n_v)?;
        c.negative("hull.n_r", h.n_r)?;
        let pr = &self.propeller;
        c.positive("propeller.diameter_m", pr.diameter_m)?;
        c.range(
            "propeller.diameter_m",
            pr.diameter_m,
            0.0,
            p.draft_m * 1.2,
            "smaller than 1.2 × draft",
        )?;
        c.positive("propeller.k_t[0]", pr.k_t[0])?;
        c.finite("propeller.k_t[1]", pr.k_t[1])?;
        c.finite("propeller.k_t[2]", pr.k_t[2])?;
        if pr.k_t[1] > 0.0 || pr.k_t[2] > 0.0 {
            return Err(c.invalid(
                "propeller.k_t",
                pr.k_t[1].max(pr.k_t[2]),
                "K_T must fall with J: k1 and k2 must not be positive",
            ));
        }
        c.range("propeller.t_p", pr.t_p, 0.0, 0.6, "between 0 and 0.6")?;
        c.range("propeller.w_p0", pr.w_p0, 0.0, 0.7, "between 0 and 0.7")?;
        c.range(
            "propeller.x_p",
            pr.x_p,
            -0.6,
            0.0,
            "between −0.6 and 0 (aft of midship)",
        )?;
        match pr.wake_model {
            WakeModel::Standard {
                c1,
                c2_plus,
                c2_minus,
            } => {
                c.positive("propeller.wake_model.c1", c1)?;
                c.positive("propeller.wake_model.c2_plus", c2_plus)?;
                c.positive("propeller.wake_model.c2_minus", c2_minus)?;
            }
            WakeModel::Exponential { k } => c.non_negative("propeller.wake_model.k", k)?,
        }
        let r = &self.rudder;
        c.positive("rudder.area_m2", r.area_m2)?;
        c.positive("rudder.height_m", r.height_m)?;
        c.positive("rudder.f_alpha", r.f_alpha)?;
        c.positive("rudder.epsilon", r.epsilon)?;
        c.range("rudder.kappa", r.kappa, 0.0, 1.0, "between 0 and 1")?;
        c.range("rudder.t_r", r.t_r, 0.0, 1.0, "between 0 and 1")?;
        c.range("rudder.a_h", r.a_h, 0.0, 1.5, "between 0 and 1.5")?;
        c.range("rudder.x_h", r.x_h, -0.7, 0.0, "between −0.7 and 0 (aft)")?;
        c.range(
            "rudder.x_r",
            r.x_r,
            -0.7,
            -0.3,
            "between −0.7 and −0.3 (aft)",
        )?;
        c.range(
            "rudder.gamma_minus",
            r.gamma_minus,
            0.0,
            2.0,
            "between 0 and 2",
        )?;
        c.range(
            "rudder.gamma_plus",
            r.gamma_plus,
            0.0,
            2.0,
            "between 0 and 2",
        )?;
        c.range("rudder.l_r", r.l_r, -2.0, 0.0, "between −2 and 0")?;
        let s = &self.steering;
        c.range(
            "steering.limit_deg",
            s.limit_deg,
            1.0,
            60.0,
            "between 1 and 60",
        )?;
        c.positive("steering.rate_degps", s.rate_degps)?;
        let e = &self.engine;
        c.range(
            "engine.min_rps_ratio",
            e.min_rps_ratio,
            0.05,
            1.0,
            "between 0.05 and 1",
        )?;
        c.range(
            "engine.max_rps_ratio",
            e.max_rps_ratio,
            1.0,
            5.0,
            "between 1 and 5",
        )?;
        c.positive(
            "engine.governor_time_constant_s",
            e.governor_time_constant_s,
        )?;
        c.positive("service_speed_mps", self.service_speed_mps)?;
        Ok(())
    }

    /// A copy with every port/starboard asymmetry removed (γ_R⁻ = γ_R⁺ = their mean, C2⁻ = C2⁺),
    /// used by tests that need mirror-image turns.
    pub fn symmetric(&self) -> Vessel {
        let mut v = self.clone();
        let g = 0.5 * (v.rudder.gamma_minus + v.rudder.gamma_plus);
        v.rudder.gamma_minus = g;
        v.rudder.gamma_plus = g;
        if let WakeModel::Standard {
            c2_plus, c2_minus, ..
        } = &mut v.propeller.wake_model
        {
            let m = 0.5 * (*c2_plus + *c2_minus);
            *c2_plus = m;
            *c2_minus = m;
        }
        v.name = format!("{}-symmetric", self.name);
        v
    }
}

struct Checker<'a> {
    origin: &'a str,
}

impl Checker<'_> {
    fn invalid(&self, field: &str, value: f64, requirement: &'static str) -> MmgError {
        MmgError::InvalidField {
            origin: self.origin.to_string(),
            field: field.to_string(),
            value,
            requirement,
        }
    }
    fn finite(&self, field: &str, v: f64) -> Result<(), MmgError> {
        if v.is_finite() {
            Ok(())
        } else {
            Err(self.invalid(field, v, "must be a finite number"))
        }
    }
    fn positive(&self, field: &str, v: f64) -> Result<(), MmgError> {
        self.finite(field, v)?;
        if v > 0.0 {
            Ok(())
        } else {
            Err(self.invalid(field, v, "must be positive"))
        }
    }
    fn negative(&self, field: &str, v: f64) -> Result<(), MmgError> {
        self.finite(field, v)?;
        if v < 0.0 {
            Ok(())
        } else {
            Err(self.invalid(field, v, "must be negative"))
        }
    }
    fn non_negative(&self, field: &str, v: f64) -> Result<(), MmgError> {
        self.finite(field, v)?;
        if v >= 0.0 {
            Ok(())
        } else {
            Err(self.invalid(field, v, "must not be negative"))
        }
    }
    fn range(
        &self,
        field: &str,
        v: f64,
        lo: f64,
        hi: f64,
        requirement: &'static str,
    ) -> Result<(), MmgError> {
        self.finite(field, v)?;
        if v >= lo && v <= hi {
            Ok(())
        } else {
            Err(self.invalid(field, v, requirement))
        }
    }
}
