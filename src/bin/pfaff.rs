//! The `pfaff` command-line tool.

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let cli = pfaff::cli::Cli::parse();
    match pfaff::cli::run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("pfaff: error: {e}");
            ExitCode::FAILURE
        }
    }
}
