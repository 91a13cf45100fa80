//! `wetmodes import FE_MESH FE_MODES -o MODEL.json [options]`: an FE model's dry modes mapped
//! onto the wetted panels, written as a wetmodes model.

use std::path::PathBuf;

use anyhow::Context;

use wetmodes::import::{self, ImportOptions, LengthUnit, MassUnit, ModeRange};
use wetmodes::output::vtk;

#[derive(clap::Args)]
pub struct ImportArgs {
    /// The FE mesh: an Abaqus/CalculiX deck (.inp) or Nastran bulk data (.bdf, .dat, .nas).
    fe_mesh: PathBuf,
    /// The FE modes: CalculiX results (.frd, ASCII, written with *NODE FILE, OUTPUT=2D and U) or
    /// a Nastran punch file (.pch, DISPLACEMENT(PUNCH) = ALL).
    fe_modes: PathBuf,
    /// The model file to write (wetmodes-model JSON).
    #[arg(short, long)]
    output: PathBuf,
    /// Height Z of the free surface, in the FE model's length unit.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    free_surface_z: f64,
    /// Fluid density in kg/m³.
    #[arg(long, default_value_t = 1025.0)]
    density: f64,
    /// The element set whose shells are the wetted surface (an ELSET, a Nastran property id, or
    /// a Gmsh physical group's name or tag; with --panels: the shells the panel nodes are
    /// projected onto).
    #[arg(long)]
    wetted: Option<String>,
    /// A separate panel mesh (.inp or Nastran shells, a WAMIT .gdf or a Gmsh .msh), in the FE
    /// model's length unit.
    #[arg(long)]
    panels: Option<PathBuf>,
    /// Modes below this frequency in Hz are rigid-body modes and skipped.
    #[arg(long, default_value_t = 0.05)]
    min_frequency_hz: f64,
    /// Keep the modes below --min-frequency-hz.
    #[arg(long)]
    keep_rigid: bool,
    /// Only the FE modes A to B (FE numbers), e.g. 7-20.
    #[arg(long)]
    modes: Option<ModeRange>,
    /// The FE model's length unit.
    #[arg(long, value_enum, default_value = "m")]
    length_unit: LengthArg,
    /// The FE model's mass unit.
    #[arg(long, value_enum, default_value = "kg")]
    mass_unit: MassArg,
    /// Largest distance of a panel node from the FE surface, as a fraction of the size of the
    /// FE element it lands on.
    #[arg(long, default_value_t = 0.01)]
    map_tolerance: f64,
    /// A named point NAME=NODE (FE node id) whose displacements go into the model; repeatable.
    /// NAME=NODE,radius=R also gives it rotations: in each mode the least-squares rigid rotation
    /// of every shell node within R (the FE model's length unit) of the node (RBE3; see
    /// docs/fe-import.md#named-points).
    #[arg(long = "point", value_parser = parse_point)]
    points: Vec<import::NamedPoint>,
    /// Also write the whole FE surface the modes are taken from (the --wetted shells, all
    /// shells without it), with the kept FE modes, as VTK files (fe_NN.vtu, fe_modes.pvd) into
    /// DIR.
    #[arg(long, value_name = "DIR")]
    vtk: Option<PathBuf>,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum LengthArg {
    M,
    Mm,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum MassArg {
    Kg,
    T,
}

fn parse_point(text: &str) -> Result<import::NamedPoint, String> {
    let (name, rest) = text
        .split_once('=')
        .ok_or_else(|| format!("\"{text}\" is not NAME=NODE or NAME=NODE,radius=R"))?;
    let (node, radius) = match rest.split_once(',') {
        Some((node, setting)) => {
            let value = setting
                .strip_prefix("radius=")
                .ok_or_else(|| format!("\"{text}\": \"{setting}\" is not radius=R"))?;
            let radius = value
                .trim()
                .parse::<f64>()
                .ok()
                .filter(|r| *r > 0.0 && r.is_finite())
                .ok_or_else(|| {
                    format!("\"{text}\": the radius \"{value}\" is not a length above 0")
                })?;
            (node, Some(radius))
        }
        None => (rest, None),
    };
    let node = node
        .trim()
        .parse()
        .map_err(|_| format!("\"{text}\": the node \"{node}\" is not an FE node id"))?;
    if name.trim().is_empty() {
        return Err(format!("\"{text}\": the name is empty"));
    }
    Ok(import::NamedPoint {
        name: name.trim().to_string(),
        node,
        radius,
    })
}

pub fn run(args: &ImportArgs) -> anyhow::Result<()> {
    let options = ImportOptions {
        free_surface_z: args.free_surface_z,
        density: args.density,
        wetted: args.wetted.clone(),
        panels: args.panels.clone(),
        min_frequency_hz: args.min_frequency_hz,
        keep_rigid: args.keep_rigid,
        modes: args.modes,
        length_unit: match args.length_unit {
            LengthArg::M => LengthUnit::M,
            LengthArg::Mm => LengthUnit::Mm,
        },
        mass_unit: match args.mass_unit {
            MassArg::Kg => MassUnit::Kg,
            MassArg::T => MassUnit::T,
        },
        map_tolerance: args.map_tolerance,
        points: args.points.clone(),
    };
    let steps = super::progress::import_steps();
    let imported = import::import_fe(&args.fe_mesh, &args.fe_modes, &options, &steps)?;
    let (model, s) = (&imported.model, &imported.summary);
    std::fs::write(&args.output, model.to_json())
        .with_context(|| format!("{}: cannot write", args.output.display()))?;
    if let Some(dir) = &args.vtk {
        let numbers: Vec<u32> = s.kept.iter().map(|(n, _)| *n).collect();
        let surface = import::fe_surface(&imported.fe, &imported.fe_modes, &options, &numbers)?;
        let written = vtk::write_fe_surface(
            dir,
            &vtk::SurfaceModes {
                points: &surface.nodes,
                cells: &surface.cells,
                modes: &surface.modes,
            },
        )
        .context("the FE surface as VTK")?;
        eprintln!(
            "wetmodes: wrote the FE surface ({} shells, {} nodes) as {} VTK files into {}",
            surface.cells.len(),
            surface.nodes.len(),
            written.len(),
            dir.display()
        );
    }
    println!(
        "FE model   {} nodes, {} elements ({} shells); {} modes in {}{}",
        s.fe_nodes,
        s.fe_elements,
        s.fe_shells,
        s.fe_modes,
        args.fe_modes.display(),
        if s.other_steps > 0 {
            format!(" ({} result blocks of other steps left out)", s.other_steps)
        } else {
            String::new()
        }
    );
    println!(
        "wetted     {} panels, {} nodes below z = {}; {} panels cut, {} dropped above; \
         {} nodes merged, {} moved onto the waterline; displaced volume {:.6} m³",
        s.panels,
        s.panel_nodes,
        args.free_surface_z,
        s.cut,
        s.dropped,
        s.merged_nodes,
        s.snapped_nodes,
        s.volume
    );
    let list = |modes: &[(u32, f64)]| {
        modes
            .iter()
            .map(|(n, f)| format!("{n} ({f:.3} Hz)"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    println!("modes      {} kept: {}", s.kept.len(), list(&s.kept));
    if !s.skipped.is_empty() {
        let skipped: Vec<String> = s
            .skipped
            .iter()
            .map(|(n, f, why)| format!("{n} ({f:.3} Hz, {why})"))
            .collect();
        println!(
            "           {} skipped: {}",
            s.skipped.len(),
            skipped.join(", ")
        );
    }
    println!(
        "mapping    distance to the FE surface: largest {:.3e} m, mean {:.3e} m",
        s.max_distance, s.mean_distance
    );
    println!(
        "time       {:.2} s; wrote {}",
        s.elapsed_s,
        args.output.display()
    );
    Ok(())
}
