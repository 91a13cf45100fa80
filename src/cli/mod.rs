//! The `wetmodes` subcommands, one file each: they read their inputs, call the library and
//! print. Errors carry the library's typed errors with the file or step as context.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod analyze;
mod example;
mod fmu;
mod import;
mod model;
mod paper_tables;
mod plot;
mod progress;

#[derive(Parser)]
#[command(
    name = "wetmodes",
    version,
    about = "Wet hull-girder modes: BEM added mass, wet frequencies, FMI co-simulation FMU"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Compute the added mass and the wet frequencies of a model and print them.
    Analyze {
        /// The model file (wetmodes-model JSON).
        model: PathBuf,
        /// Print one JSON object instead of the table.
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        solver: SolverArgs,
        /// Also write the dry and wet modes and the potentials as VTK files (.vtu, .pvd) into DIR.
        #[arg(long, value_name = "DIR")]
        vtk: Option<PathBuf>,
        /// Also write the added mass in WAMIT's layout as PREFIX.1 and the mode names as PREFIX.modes.
        #[arg(long, value_name = "PREFIX")]
        wamit: Option<PathBuf>,
        #[command(flatten)]
        edge_grading: EdgeGradingArgs,
    },
    /// Generate a bundled example model.
    Example {
        #[command(subcommand)]
        example: example::Example,
    },
    /// Compare the container ship's dry and wet frequencies with the paper's Tables 3 and 4.
    PaperTables {
        /// The wetted-surface mesh density.
        #[arg(long, value_enum, default_value = "paper")]
        mesh: example::MeshArg,
        /// The 12 flexible modes only: no rigid-body modes, no hydrostatic restoring.
        #[arg(long)]
        flexible_only: bool,
        /// Where the dry modes come from: the shell FE model (bundled CalculiX modes) or the
        /// lighter Timoshenko beam.
        #[arg(long, value_enum, default_value = "shell")]
        structure: example::StructureArg,
        /// With the shell model, also the beam's analysis and the two beside each other.
        #[arg(long)]
        with_beam: bool,
        /// The dry modes of the shell FE model from CalculiX results in this directory
        /// (CONDITION-DENSITY.inp and .frd, as build/regenerate-container-ship.sh writes them)
        /// instead of the beam's.
        #[arg(long)]
        fe_dir: Option<PathBuf>,
        /// The shell model's density (with --fe-dir).
        #[arg(long, value_enum, default_value = "full")]
        fe_density: example::ShellDensityArg,
        /// One loading condition only; both by default.
        #[arg(long, value_enum)]
        condition: Option<example::ConditionArg>,
        /// Also draw each condition's pictures from the same BEM run (as `wetmodes plot`) into
        /// DIR/pictures-CONDITION/ and list them after the tables.
        #[arg(long, value_name = "DIR", conflicts_with = "fe_dir")]
        plot: Option<PathBuf>,
        #[command(flatten)]
        edge_grading: EdgeGradingArgs,
    },
    /// Package a model as an FMI 2.0 co-simulation FMU.
    Fmu(fmu::FmuArgs),
    /// Change a model file.
    Model {
        #[command(subcommand)]
        command: model::ModelCommand,
    },
    /// Import an FE model's dry modes onto the wetted panels as a model file.
    Import(Box<import::ImportArgs>),
    /// Draw PNG pictures of a model's wet analysis: frequencies, wet mode shapes (and the paper's table for the bundled ship).
    Plot(plot::PlotArgs),
}

/// The BEM's grading toward sharp edges, as `analyze`, `paper-tables` and `fmu` take it.
#[derive(Clone, Copy, Debug, clap::Args)]
pub struct EdgeGradingArgs {
    /// How the BEM grades its panels toward sharp edges and the waterline, for the solution
    /// only (docs/method.md#sharp-edges-grading-toward-them): `off` (the model's panels as they
    /// are), `edges` (the default: a zone as deep as the draught graded toward each sharp edge,
    /// β = 1 + its angle/π, and the waterline's panels split at ¼ and ½), `fixed` (the panels
    /// next to an edge or the waterline split at ¼ and ½; `fixed=L`: L levels) or `graded`,
    /// `graded=β` (β-graded zones as deep as the draught at the edges and the waterline, β = 2
    /// unless given, β > 1), each optionally followed by `,band=R` (edges, graded: a zone R
    /// times the draught), `,angle=DEG` (a sharp edge's least angle, 30°) and `,waterline=off`.
    #[arg(long, value_name = "PROFILE", default_value = "edges", value_parser = parse_edge_grading)]
    edge_grading: EdgeGradingChoice,
    /// The same as `--edge-grading off`.
    #[arg(long, conflicts_with = "edge_grading")]
    no_edge_grading: bool,
}

/// A parsed `--edge-grading` value: `None` for `off`.
#[derive(Clone, Copy, Debug)]
pub struct EdgeGradingChoice(pub Option<wetmodes::bem::EdgeGrading>);

/// `--edge-grading`: the library's spelling ([`wetmodes::bem::parse_edge_grading`]), which an
/// FMU's resources/bem_options.json shares.
pub fn parse_edge_grading(text: &str) -> Result<EdgeGradingChoice, String> {
    wetmodes::bem::parse_edge_grading(text)
        .map(EdgeGradingChoice)
        .map_err(|e| e.to_string())
}

impl EdgeGradingArgs {
    /// The BEM's `edge_grading` option.
    pub fn option(&self) -> Option<wetmodes::bem::EdgeGrading> {
        if self.no_edge_grading {
            None
        } else {
            self.edge_grading.0
        }
    }
}

/// The BEM's linear solver, as `analyze` and `fmu` take it.
#[derive(Clone, Copy, Debug, clap::Args)]
pub struct SolverArgs {
    /// Linear solver: `iterative` (GMRES, all modes together; systems of more than 8 000
    /// unknowns compressed), `compressed` (GMRES on the hierarchical-matrix system at any
    /// size, cross approximation to 1e-5, `compressed=T,aca=E` to E) or `lu` (dense LU,
    /// reference); `iterative=T`, `compressed=T`: GMRES to the relative residual T.
    #[arg(long, default_value = "iterative", value_parser = parse_solver)]
    solver: SolverChoice,
    /// Relative residual at which the iterative solver stops (1e-8; the same as
    /// `--solver iterative=T`).
    #[arg(long)]
    tolerance: Option<f64>,
}

/// A parsed `--solver` value and whether it gave the relative tolerance itself.
#[derive(Clone, Copy, Debug)]
pub struct SolverChoice {
    solver: wetmodes::bem::Solver,
    tolerance_given: bool,
}

/// `--solver`: the library's spelling (`FromStr` of [`wetmodes::bem::Solver`]), which an FMU's
/// resources/bem_options.json shares.
pub fn parse_solver(text: &str) -> Result<SolverChoice, String> {
    Ok(SolverChoice {
        solver: text
            .parse()
            .map_err(|e: wetmodes::bem::OptionTextError| e.to_string())?,
        tolerance_given: text
            .split(',')
            .next()
            .is_some_and(|name| name.contains('=')),
    })
}

impl SolverArgs {
    /// The BEM's `solver` option: `--solver` with `--tolerance`, if given.
    pub fn solver(&self) -> anyhow::Result<wetmodes::bem::Solver> {
        use wetmodes::bem::Solver;
        let Some(tolerance) = self.tolerance else {
            return Ok(self.solver.solver);
        };
        if self.solver.tolerance_given {
            anyhow::bail!("--tolerance {tolerance:e} and a tolerance in --solver: give one");
        }
        match self.solver.solver {
            Solver::DenseLu => anyhow::bail!("--tolerance {tolerance:e}: --solver lu has none"),
            Solver::Iterative { .. } => Ok(Solver::Iterative {
                relative_tolerance: tolerance,
            }),
            Solver::Compressed { aca_tolerance, .. } => Ok(Solver::Compressed {
                relative_tolerance: tolerance,
                aca_tolerance,
            }),
        }
    }
}

/// Parses the command line, runs the subcommand and prints its error, if any, on stderr.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Analyze {
            model,
            json,
            solver,
            vtk,
            wamit,
            edge_grading,
        } => solver.solver().and_then(|solver| {
            analyze::run(
                &model,
                json,
                solver,
                edge_grading.option(),
                &analyze::Outputs { vtk, wamit },
            )
        }),
        Command::Example { example } => example::run(example),
        Command::PaperTables {
            mesh,
            flexible_only,
            fe_dir,
            fe_density,
            condition,
            structure,
            with_beam,
            plot,
            edge_grading,
        } => match fe_dir {
            Some(dir) => paper_tables::run_shell(
                mesh,
                &dir,
                fe_density.into(),
                condition.map(Into::into),
                edge_grading.option(),
            ),
            None => paper_tables::run(
                mesh,
                flexible_only,
                structure.into(),
                with_beam,
                condition.map(Into::into),
                plot.as_deref(),
                edge_grading.option(),
            ),
        },
        Command::Fmu(args) => fmu::run(&args),
        Command::Model { command } => model::run(command),
        Command::Import(args) => import::run(&args),
        Command::Plot(args) => plot::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            // {:#}: the context the subcommand added, then the library's message.
            eprintln!("wetmodes: {error:#}");
            ExitCode::FAILURE
        }
    }
}
