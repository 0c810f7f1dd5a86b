//! Fits noisy samples of a cubic with every degree up to 6, lets the degree selection choose,
//! and inverts the chosen polynomial.
//!
//!     cargo run --release -p cgtc-fit --example fit_polynomial

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // y = 2 + 0.5 x − 0.03 x³ on [−5, 5], with a small deterministic "noise".
    let x: Vec<f64> = (0..41).map(|i| -5.0 + 0.25 * f64::from(i)).collect();
    let y: Vec<f64> = x
        .iter()
        .enumerate()
        .map(|(i, &x)| 2.0 + 0.5 * x - 0.03 * x.powi(3) + 1e-3 * ((i * 7919 % 13) as f64 - 6.0))
        .collect();
    let selection = cgtc_fit::select_degree(&x, &y, 6)?;
    let best = selection.chosen_fit();
    println!(
        "chosen degree {} (residual std {:.2e}); coefficients (power basis) {:?}",
        best.degree(),
        best.residual_std,
        best.polynomial
            .power_coefficients()
            .iter()
            .map(|c| format!("{c:.4}"))
            .collect::<Vec<_>>()
    );
    let x_at_1 = best.polynomial.invert(1.0, -5.0, 5.0)?;
    println!("y = 1 at x = {x_at_1:.4}");
    Ok(())
}
