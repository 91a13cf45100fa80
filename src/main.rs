//! The `wetmodes` command line.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod cli;
mod cli_example;
mod cli_fmu;
mod cli_import;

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
    },
    /// Package a model as an FMI 2.0 co-simulation FMU.
    Fmu(cli_fmu::FmuArgs),
    /// Import an FE model's dry modes onto the wetted panels as a model file.
    Import(Box<cli_import::ImportArgs>),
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
        Command::PaperTables { mesh } => cli_example::paper_tables(mesh),
        Command::Fmu(args) => cli_fmu::fmu(&args),
        Command::Import(args) => cli_import::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("wetmodes: {message}");
            ExitCode::FAILURE
        }
    }
}
