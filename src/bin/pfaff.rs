//! The `pfaff` command-line tool: the command line over the built-in robots.

use std::process::ExitCode;

fn main() -> ExitCode {
    pfaff::cli::main_with(pfaff::registry::Registry::builtin())
}
