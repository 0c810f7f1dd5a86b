//! Reviewed snapshots of the standard-manoeuvre indices of every bundled vessel. Values are
//! rounded to 6 significant digits so that a snapshot pins the physics, not the last bit.

use serde_json::{json, Value};

use crate::sim;

fn round(v: f64) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let digits = 6 - v.abs().log10().ceil() as i32;
    let f = 10f64.powi(digits);
    (v * f).round() / f
}

fn rounded(v: Value) -> Value {
    match v {
        Value::Number(n) => n.as_f64().map_or(Value::Number(n), |f| json!(round(f))),
        Value::Object(m) => Value::Object(m.into_iter().map(|(k, v)| (k, rounded(v))).collect()),
        Value::Array(a) => Value::Array(a.into_iter().map(rounded).collect()),
        other => other,
    }
}

fn indices(name: &str) -> Value {
    let s = sim(name);
    let j = |x: &dyn erased::Ser| x.to_value();
    rounded(json!({
        "turn_stbd_35": j(&s.turning_circle(35.0).expect("turn")),
        "turn_port_35": j(&s.turning_circle(-35.0).expect("turn")),
        "zigzag_10": j(&s.zigzag(10.0).expect("zigzag")),
        "zigzag_20": j(&s.zigzag(20.0).expect("zigzag")),
        "initial_turning": j(&s.initial_turning().expect("initial")),
        "linear_stability": j(&s.ship().linear_stability(s.ship().vessel().service_speed_mps).expect("lin")),
    }))
}

mod erased {
    pub trait Ser {
        fn to_value(&self) -> serde_json::Value;
    }
    impl<T: serde::Serialize> Ser for T {
        fn to_value(&self) -> serde_json::Value {
            serde_json::to_value(self).unwrap_or(serde_json::Value::Null)
        }
    }
}

#[test]
fn kvlcc2_l7_indices() {
    insta::assert_json_snapshot!(indices("kvlcc2-l7"));
}

#[test]
fn kvlcc2_indices() {
    insta::assert_json_snapshot!(indices("kvlcc2"));
}

#[test]
fn paper_usv_indices() {
    insta::assert_json_snapshot!(indices("paper-usv"));
}
