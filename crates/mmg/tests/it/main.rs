//! Integration tests of the MMG layer, one binary (see STYLE.md): validation against published
//! data, properties derived independently of the code under test, bad input, snapshots.

mod bad_input;
mod hostile;
mod properties;
mod snapshots;
mod validation;
mod vessels;

use cgtc_mmg::{Ship, Simulator, Vessel};

/// A constant-rate simulator of a bundled vessel at its default step.
pub fn sim(name: &str) -> Simulator {
    let ship = Ship::new(Vessel::bundled(name).expect("bundled vessel")).expect("valid vessel");
    Simulator::constant_rate(ship).expect("self-propulsion")
}
