//! The `pfaff` command line (clap).

pub mod eval_cmd;
pub mod parse;

use clap::{Parser, Subcommand};

/// pfaff: nonholonomic mechanical systems — AD Lie derivatives and robust adaptive
/// feedback-linearizing tracking control (Shojaei et al., ISME2010).
#[derive(Debug, Parser)]
#[command(name = "pfaff", version, about)]
pub struct Cli {
    /// The command.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Print the model, Lie-derivative and control quantities at one state as JSON
    /// (keys and conventions of the spec's wmr_reference.json).
    Eval(eval_cmd::EvalArgs),
}

/// Runs a parsed command line.
pub fn run(cli: Cli) -> Result<(), crate::Error> {
    match cli.command {
        Command::Eval(args) => eval_cmd::run(&args),
    }
}
