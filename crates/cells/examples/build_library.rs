//! Builds the trajectory-cell library of a ship in memory, writes it, loads it back and prints
//! its fan of cells: δ0 → end heading change θ and central angle α.
//!
//!     cargo run --release -p cgtc-cells --example build_library [RADIUS_M]

use cgtc_cells::{BuildOptions, CellLibrary, CellSettings};
use cgtc_mmg::{Ship, Simulator, Vessel};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let radius_m: f64 = match std::env::args().nth(1) {
        Some(r) => r.parse()?,
        None => 600.0,
    };
    let vessel = Vessel::bundled("paper-usv")?;
    let step_s = Simulator::default_step_s(&Ship::new(vessel.clone())?);
    let settings = CellSettings::new(radius_m, step_s);
    let library = CellLibrary::build(&vessel, &settings, BuildOptions::default())?;
    let path = std::env::temp_dir().join(format!("cgtc-example-r{radius_m}.ron"));
    std::fs::write(&path, library.to_file_text())?;
    let loaded = CellLibrary::load(&path)?;
    assert_eq!(loaded.content_checksum(), library.content_checksum());
    println!(
        "{} cells for {} at R = {radius_m} m (hold time {:.2} s), written to {}",
        loaded.cells().len(),
        loaded.vessel(),
        loaded.hold_time_s(),
        path.display()
    );
    for c in loaded
        .cells()
        .iter()
        .step_by(loaded.cells().len().div_ceil(9))
    {
        println!(
            "  δ0 {:+7.2}°  θ {:+7.2}°  α {:+7.2}°",
            c.rudder_deg, c.heading_change_deg, c.central_angle_deg
        );
    }
    std::fs::remove_file(&path)?;
    Ok(())
}
