//! The identification: the empirical ship's misfit as measured on main, the recovery of known
//! parameters from data made by a known ship, and the committed identified vessel.

use cgtc_cells::identify::{
    fig13_response, identify, paper_settings, round_significant, Parameter, FIG13_HEADING_DEG,
    PAPER_SHIP_PARAMETERS,
};
use cgtc_mmg::Vessel;

fn parameter(field: &str) -> Parameter {
    *PAPER_SHIP_PARAMETERS
        .iter()
        .find(|p| p.field == field)
        .expect("a parameter of the identification")
}

#[test]
fn rounding_keeps_significant_digits() {
    let check = |v: f64, d: i32, want: f64| assert_eq!(round_significant(v, d), want, "{v}");
    check(-0.067_449, 4, -0.06745);
    check(15.365_39, 4, 15.37);
    check(6.999_96, 4, 7.0);
    check(0.0, 4, 0.0);
    check(-1234.5, 2, -1200.0);
}

#[test]
fn the_empirical_ship_misses_fig13_as_the_issue_measured() {
    // Issue 11, measured on main with the committed library of the time (the empirical estimate,
    // then called paper-usv): RMS 13.3°, worst 21.3° at −17°.
    let v = Vessel::bundled("paper-usv-empirical").expect("vessel");
    let r = fig13_response(&v, &paper_settings(&v).expect("settings")).expect("response");
    let (rms, worst) = r.rms_and_worst_deg();
    assert!((rms - 13.3).abs() < 0.05, "rms {rms}");
    assert!((worst - 21.3).abs() < 0.05, "worst {worst}");
    let res = r.residuals_deg();
    assert!(
        (res[3].abs() - worst).abs() < 1e-12,
        "worst at −17°: {res:?}"
    );
    // And the library's calibration: −90° at the port limit.
    assert!((r.heading_deg[0] + 90.0).abs() < 1e-6);
}

#[test]
fn known_parameters_are_recovered_from_data_made_with_them() {
    // Data made by a ship whose parameters are known (`two_parameter_truth`, inside the
    // stability margin, so the constraint is not active). Fitting those two parameters of
    // paper-usv-empirical to that ship's θ(δ) must find them again, with a residual at the
    // level of the calibration's tolerance.
    let (base, params, truth_values, target) = two_parameter_truth();
    let id = identify(&base, &params, &target, None, "recovered", "test").expect("identifies");
    for (k, want) in truth_values.iter().enumerate() {
        let got = id.solution.params[k];
        assert!(
            (got - want).abs() < 1e-6,
            "{}: {got} vs {want}",
            params[k].field
        );
    }
    let ssr: f64 = id.solution.residuals[..12].iter().map(|r| r * r).sum();
    assert!(ssr < 1e-12, "ssr {ssr}");
    assert_eq!(
        id.solution.residuals[12], 0.0,
        "the stability constraint is not active"
    );
    assert!(id.std_errors.iter().all(Option::is_some));
    // The target was not the paper's.
    assert_ne!(target, FIG13_HEADING_DEG);
}

#[test]
fn the_committed_identified_vessel_keeps_its_promises() {
    // The bundled identified vessel (written by `cargo xtask identify-paper-ship`): the same
    // ship as paper-usv-empirical but for the identified fields, and cells within the stability
    // margin.
    let base = Vessel::bundled("paper-usv-empirical").expect("vessel");
    let v = Vessel::bundled("paper-usv").expect("identified vessel");
    let mut same = v.clone();
    for p in PAPER_SHIP_PARAMETERS {
        (p.set)(&mut same, (p.get)(&base));
    }
    same.name = base.name.clone();
    same.description = base.description.clone();
    // The γ split keeps the mean (to rounding): compare the mean, then the rest exactly.
    let mean = |v: &Vessel| 0.5 * (v.rudder.gamma_minus + v.rudder.gamma_plus);
    assert!((mean(&v) - mean(&base)).abs() < 1e-12);
    same.rudder.gamma_minus = base.rudder.gamma_minus;
    same.rudder.gamma_plus = base.rudder.gamma_plus;
    assert_eq!(same, base, "only the identified fields differ");
    for p in PAPER_SHIP_PARAMETERS {
        let x = (p.get)(&v);
        assert!((p.lower..=p.upper).contains(&x), "{} = {x}", p.field);
    }
    let r = fig13_response(&v, &paper_settings(&v).expect("settings")).expect("response");
    // Every rule-1 residual (yaw rate, sway, speed) of the Fig. 13 cells within its tolerance.
    assert!(r.max_rule1_ratio <= 1.0, "{}", r.max_rule1_ratio);
    // Issue 11's bars for θ(δ) against the paper's Fig. 13.
    let (rms, worst) = r.rms_and_worst_deg();
    assert!(rms <= 2.0 && worst <= 4.0, "rms {rms}, worst {worst}");
}

fn two_parameter_truth() -> (Vessel, [Parameter; 2], [f64; 2], [f64; 12]) {
    // paper-usv-empirical with N'_rrr = −0.04 and a γ split of +0.06 (inside the stability
    // margin), and the θ(δ) that ship gives.
    let base = Vessel::bundled("paper-usv-empirical").expect("vessel");
    let params = [
        parameter("hull.n_rrr"),
        parameter("rudder.gamma_minus - rudder.gamma_plus"),
    ];
    let truth_values = [-0.04, 0.06];
    let mut truth = base.clone();
    for (p, v) in params.iter().zip(truth_values) {
        (p.set)(&mut truth, v);
    }
    let settings = paper_settings(&truth).expect("settings");
    let data = fig13_response(&truth, &settings).expect("truth response");
    let target: [f64; 12] = data.heading_deg.clone().try_into().expect("12 points");
    (base, params, truth_values, target)
}

#[test]
fn extra_data_rows_enter_the_fit_after_the_fig13_rows() {
    // An extra row that pulls N'_rrr toward −0.02 with a weight far above the Fig. 13 rows'
    // sensitivity to it: the optimum moves from the truth (−0.04, found without the row) to
    // within a few per cent of −0.02, and the solution's residuals hold 12 + 1 + 1 rows in
    // that order (data, extra, stability penalty).
    use cgtc_cells::identify::ExtraData;
    let (base, params, truth_values, target) = two_parameter_truth();
    let pull =
        |v: &Vessel, _: &cgtc_cells::CellSettings, _: &cgtc_cells::identify::Fig13Response| {
            Ok(vec![1e4 * (v.hull.n_rrr + 0.02)])
        };
    let extra = ExtraData {
        name: "a pull on N'_rrr",
        rows: 1,
        residuals: &pull,
    };
    let id = identify(&base, &params, &target, Some(&extra), "pulled", "test").expect("fit");
    assert_eq!(id.extra_rows, 1);
    assert_eq!(id.solution.residuals.len(), 14);
    let n_rrr = id.solution.params[0];
    assert!((n_rrr + 0.02).abs() < 1e-3, "{n_rrr}");
    assert!((n_rrr - truth_values[0]).abs() > 0.015);
    // The row is the extra one: its value is the pull at the optimum.
    assert!((id.solution.residuals[12] - 1e4 * (n_rrr + 0.02)).abs() < 1e-9);
}

#[test]
fn extra_data_with_the_wrong_number_of_rows_is_refused_by_name() {
    use cgtc_cells::identify::ExtraData;
    let (base, params, _, target) = two_parameter_truth();
    let two = |_: &Vessel,
               _: &cgtc_cells::CellSettings,
               _: &cgtc_cells::identify::Fig13Response| { Ok(vec![0.0, 0.0]) };
    let extra = ExtraData {
        name: "two rows announced as three",
        rows: 3,
        residuals: &two,
    };
    let err = identify(&base, &params, &target, Some(&extra), "x", "test").expect_err("refused");
    let msg = err.to_string();
    assert!(
        msg.contains("two rows announced as three") && msg.contains("2 residuals"),
        "{msg}"
    );
    // An error of the data is passed on with its name.
    let failing =
        |_: &Vessel, _: &cgtc_cells::CellSettings, _: &cgtc_cells::identify::Fig13Response| {
            Err("the candidate's cells cannot be laid".to_string())
        };
    let extra = ExtraData {
        name: "Table 1",
        rows: 1,
        residuals: &failing,
    };
    let err = identify(&base, &params, &target, Some(&extra), "x", "test").expect_err("refused");
    assert!(
        err.to_string()
            .contains("Table 1: the candidate's cells cannot be laid"),
        "{err}"
    );
}
