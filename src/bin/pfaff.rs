//! The `pfaff` command-line tool.

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let cli = pfaff::cli::Cli::parse();
    match pfaff::cli::run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        // The reader of our output went away (`pfaff paper | head`): not an error.
        Err(pfaff::Error::Io { path, message })
            if path == "<stdout>" && message.contains("Broken pipe") =>
        {
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("pfaff: error: {e}");
            ExitCode::FAILURE
        }
    }
}
