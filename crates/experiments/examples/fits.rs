//! One experiment of the paper's Section 5 on its own: Figs. 13/14, the degree chosen for θ(δ)
//! on the paper's table and on our cells. `cargo run -p cgtc-experiments --example fits`.

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let ctx = cgtc_experiments::Context::new(cgtc_cells::default_library()?)?;
    let fits = cgtc_experiments::fits::run(&ctx)?;
    println!(
        "θ(δ): the paper's table r = {:.4}, degree {}; our {} cells r = {:.4}, degree {}",
        fits.paper.correlation,
        fits.paper.chosen_degree,
        fits.cells.len(),
        fits.ours.correlation,
        fits.ours.chosen_degree
    );
    Ok(())
}
