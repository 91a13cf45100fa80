//! The `wetmodes` command line.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod cli;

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
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Analyze { model, json } => cli::analyze(&model, json),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("wetmodes: {message}");
            ExitCode::FAILURE
        }
    }
}
