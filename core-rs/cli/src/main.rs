//! `gelenk`: the native command line for .gelenk files. See `gelenk help`.

mod args;
mod commands;
mod mesh;
mod render;
mod simulate;
mod spine;

use std::process::ExitCode;

fn main() -> ExitCode {
    let argv: Vec<String> = std::env::args().skip(1).collect();
    match commands::run(&argv) {
        Ok(()) => ExitCode::SUCCESS,
        Err(commands::CliError::Usage(message)) => {
            eprintln!("error: {message}\n\n{}", commands::USAGE);
            ExitCode::from(2)
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
