//! The `wetmodes` command line.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod cli;
mod cli_example;
mod cli_fmu;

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
        /// Linear solver: `iterative` (GMRES, all modes together) or `lu` (dense LU, reference).
        #[arg(long, value_enum, default_value_t = SolverChoice::Iterative)]
        solver: SolverChoice,
        /// Relative residual at which the iterative solver stops.
        #[arg(long, default_value_t = 1e-8)]
        tolerance: f64,
    },
    /// Generate a bundled example model.
    Example {
        #[command(subcommand)]
        example: cli_example::Example,
    },
    /// Compare the container ship's dry and wet frequencies with the paper's Tables 3 and 4.
    PaperTables {
        /// The wetted-surface mesh density.
        #[arg(long, value_enum, default_value = "paper")]
        mesh: cli_example::MeshArg,
        /// The 12 flexible modes only: no rigid-body modes, no hydrostatic restoring.
        #[arg(long)]
        flexible_only: bool,
    },
    /// Package a model as an FMI 2.0 co-simulation FMU.
    Fmu(cli_fmu::FmuArgs),
    /// Change a model file.
    Model {
        #[command(subcommand)]
        command: ModelCommand,
    },
}

#[derive(Subcommand)]
enum ModelCommand {
    /// Append the six rigid-body modes built from the model's mass_properties (surge, sway,
    /// heave; roll, pitch, yaw about the principal axes through G) and turn on the hydrostatic
    /// restoring.
    AddRigid {
        /// The model file (wetmodes-model JSON) with mass_properties.
        model: PathBuf,
        /// The model file to write.
        #[arg(short = 'o', long = "output")]
        output: PathBuf,
        /// Leave the hydrostatic restoring out (hydrostatics: false).
        #[arg(long)]
        no_hydrostatics: bool,
    },
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum SolverChoice {
    Iterative,
    Lu,
}

impl SolverChoice {
    fn with_tolerance(self, relative_tolerance: f64) -> wetmodes::bem::Solver {
        match self {
            SolverChoice::Iterative => wetmodes::bem::Solver::Iterative { relative_tolerance },
            SolverChoice::Lu => wetmodes::bem::Solver::DenseLu,
        }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Analyze {
            model,
            json,
            solver,
            tolerance,
        } => cli::analyze(&model, json, solver.with_tolerance(tolerance)),
        Command::Example { example } => cli_example::example(example),
        Command::PaperTables {
            mesh,
            flexible_only,
        } => cli_example::paper_tables(mesh, flexible_only),
        Command::Fmu(args) => cli_fmu::fmu(&args),
        Command::Model {
            command:
                ModelCommand::AddRigid {
                    model,
                    output,
                    no_hydrostatics,
                },
        } => cli::add_rigid(&model, &output, !no_hydrostatics),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("wetmodes: {message}");
            ExitCode::FAILURE
        }
    }
}
