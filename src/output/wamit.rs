//! The infinite-frequency added mass in the layout of a WAMIT `.1` file, and a header file that
//! names the modes.
//!
//! WAMIT's `.1` file has one line per coefficient, `PER I J Ā(I,J)` (followed by B̄(I,J) at
//! finite periods), free-format numbers. `PER` is the wave period in s; the two limits are
//! coded: `PER = -1` is the zero period (infinite frequency), `PER = 0` the infinite period
//! (zero frequency), and at both only Ā is given. wetmodes' A is the infinite-frequency limit,
//! so every line has `PER = -1` (as Capytaine's WAMIT exporter and the readers of WEC-Sim's
//! BEMIO and OpenFAST's HydroDyn take it).
//!
//! Mode numbers follow WAMIT: 1–6 are the rigid-body modes surge, sway, heave, roll, pitch, yaw
//! and generalized modes are 7 and up (WAMIT's NEWMDS modes). A model whose zero-frequency
//! modes are exactly wetmodes' six rigid-body modes (`wetmodes model add-rigid`: named surge …
//! yaw, unit translations and unit rotations about the principal axes through G) has them as
//! 1–6; every other mode is generalized, numbered 7, 8, … in the model's order. A model without
//! that block numbers all its modes from 7 and has no lines for 1–6.
//!
//! Nondimensionalization: WAMIT writes Ā_ij = A_ij / (ρ L^k) with L = ULEN and k = 3, 4 or 5 as
//! i and j are translations or rotations. wetmodes writes with ULEN = 1 m, so Ā_ij = A_ij / ρ
//! whatever k: the numbers are the dimensional A (kg, kg·m, kg·m², and for generalized modes
//! kg·m², since their shapes are in m per unit dimensionless coordinate) divided by ρ.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use nalgebra::DMatrix;

use super::{OutputError, write};
use crate::model::Model;
use crate::rigid_body;

/// WAMIT's period code for the infinite-frequency limit (zero period).
pub const INFINITE_FREQUENCY_PERIOD: f64 = -1.0;
/// The length scale ULEN the coefficients are made nondimensional with, in m.
pub const ULEN: f64 = 1.0;

/// The WAMIT mode number (1-based) of each of the model's modes: 1–6 for wetmodes' rigid-body
/// block, 7 and up for the others (see the module documentation).
pub fn mode_numbers(model: &Model) -> Vec<usize> {
    let rigid: Vec<usize> = (0..model.mode_count())
        .filter(|&r| model.modes[r].frequency_hz == 0.0)
        .collect();
    let is_rigid_block = rigid.len() == 6
        && rigid
            .iter()
            .zip(rigid_body::NAMES)
            .all(|(&r, name)| model.modes[r].name == name);
    let mut next = 7;
    (0..model.mode_count())
        .map(|r| match rigid.iter().position(|&s| s == r) {
            Some(k) if is_rigid_block => k + 1,
            _ => {
                next += 1;
                next - 1
            }
        })
        .collect()
}

/// Writes `PREFIX.1` (A at infinite frequency in WAMIT's layout, rows I ascending then J) and
/// `PREFIX.modes` (what each mode number is); returns the two paths.
pub fn write_added_mass(
    prefix: &Path,
    model: &Model,
    added_mass: &DMatrix<f64>,
) -> Result<[PathBuf; 2], OutputError> {
    let m = model.mode_count();
    if added_mass.shape() != (m, m) {
        return Err(OutputError::Sizes {
            what: "added mass (modes × modes)",
            expected: m * m,
            found: added_mass.len(),
        });
    }
    let numbers = mode_numbers(model);
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by_key(|&r| numbers[r]);
    let scale = model.fluid.density * ULEN.powi(3);
    let mut one = String::new();
    for &i in &order {
        for &j in &order {
            let _ = writeln!(
                one,
                "{:>14.6E} {:>5} {:>5} {:>23.15E}",
                INFINITE_FREQUENCY_PERIOD,
                numbers[i],
                numbers[j],
                added_mass[(i, j)] / scale
            );
        }
    }
    let with_extension = |extension: &str| {
        let mut name = prefix.as_os_str().to_owned();
        name.push(extension);
        PathBuf::from(name)
    };
    let one_path = with_extension(".1");
    write(&one_path, one.as_bytes())?;

    let mut header = String::new();
    let _ = writeln!(
        header,
        "% wetmodes {}: {}",
        env!("CARGO_PKG_VERSION"),
        model.name
    );
    let _ = writeln!(
        header,
        "% {}: generalized added mass at infinite frequency, WAMIT .1 layout (PER I J Abar)",
        one_path
            .file_name()
            .map_or(String::new(), |n| n.to_string_lossy().into_owned())
    );
    let _ = writeln!(
        header,
        "% PER = {INFINITE_FREQUENCY_PERIOD} (zero period, infinite frequency); \
         Abar = A / (rho ULEN^k) with RHO = {} kg/m^3, ULEN = {ULEN} m",
        model.fluid.density
    );
    let _ = writeln!(
        header,
        "% {}7+ generalized (shape in m per unit coordinate)",
        if numbers.contains(&1) {
            "1-6 rigid body (unit translation in m, unit rotation in rad about the principal \
             axes through G), "
        } else {
            "no rigid-body modes 1-6, "
        }
    );
    let _ = writeln!(
        header,
        "% I  model_mode  dry_frequency_hz  generalized_mass_kg_m2  name"
    );
    for &r in &order {
        let mode = &model.modes[r];
        let _ = writeln!(
            header,
            "{:>3} {:>3} {:.6e} {:.6e} {}",
            numbers[r],
            r + 1,
            mode.frequency_hz,
            mode.generalized_mass,
            mode.name
        );
    }
    let header_path = with_extension(".modes");
    write(&header_path, header.as_bytes())?;
    Ok([one_path, header_path])
}
