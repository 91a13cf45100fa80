//! The `wetmodes` command line; the subcommands live in src/cli/.
#![forbid(unsafe_code)]

mod cli;

fn main() -> std::process::ExitCode {
    cli::main()
}
