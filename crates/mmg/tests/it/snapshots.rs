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
    rounded(json!({
        "turn_stbd_35": serde_json::to_value(s.turning_circle(35.0).expect("turn")).expect("json"),
        "turn_port_35": serde_json::to_value(s.turning_circle(-35.0).expect("turn")).expect("json"),
        "zigzag_10": serde_json::to_value(s.zigzag(10.0).expect("zigzag")).expect("json"),
        "zigzag_20": serde_json::to_value(s.zigzag(20.0).expect("zigzag")).expect("json"),
        "initial_turning": serde_json::to_value(s.initial_turning().expect("initial")).expect("json"),
        "linear_stability": serde_json::to_value(s.ship().linear_stability(s.ship().vessel().service_speed_mps).expect("lin")).expect("json"),
    }))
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

#[test]
fn paper_usv_empirical_indices() {
    // The empirical estimate (what `paper-usv` was before the identification): its snapshot is
    // the one `paper_usv_indices` held until then.
    insta::assert_json_snapshot!(indices("paper-usv-empirical"));
}
