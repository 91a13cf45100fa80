//! The `wetmodes` command line.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod cli;
mod cli_example;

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
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Analyze { model, json } => cli::analyze(&model, json),
        Command::Example { example } => cli_example::example(example),
        Command::PaperTables { mesh } => cli_example::paper_tables(mesh),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("wetmodes: {message}");
            ExitCode::FAILURE
        }
    }
}
