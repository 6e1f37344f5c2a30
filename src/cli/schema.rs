//! `flightmech schema`: print or write the JSON Schema of a command's `--format json`
//! output (the published copies are docs/schema/COMMAND.json).

use super::{CliError, Outcome};
use crate::report::schema::{schema_json, COMMANDS};
use std::io::Write;
use std::path::PathBuf;

/// Print the JSON Schema of a command's `--format json` output.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The command (atmosphere, turn, climb, range, trim, modes, verify; trim_moments for `trim
    /// --moments-only`), or `all` with -o DIR.
    pub command: String,
    /// Write to FILE (for `all`: the directory that receives COMMAND.json for each).
    #[arg(short = 'o', long = "output", value_name = "PATH")]
    pub output: Option<PathBuf>,
}

fn unknown(c: &str) -> CliError {
    CliError::input_msg(format!(
        "no published schema for `{c}`; commands with one: {}, or `all`",
        COMMANDS.join(", ")
    ))
}

fn write(path: &std::path::Path, text: &str) -> Result<(), CliError> {
    crate::report::output::write_atomic(path, text.as_bytes())
        .map_err(|e| CliError::io(&format!("cannot write {}", path.display()), e))
}

pub fn run(args: Args) -> Result<Outcome, CliError> {
    if args.command == "all" {
        let dir = args.output.ok_or_else(|| {
            CliError::input_msg("`flightmech schema all` needs -o DIR (e.g. -o docs/schema)")
        })?;
        if !dir.is_dir() {
            return Err(CliError::input_msg(format!(
                "-o {}: not a directory (create it first)",
                dir.display()
            )));
        }
        for c in COMMANDS {
            let text = schema_json(c).ok_or_else(|| unknown(c))?;
            write(&dir.join(format!("{c}.json")), &text)?;
        }
        return Ok(Outcome::Success);
    }
    let text = schema_json(&args.command).ok_or_else(|| unknown(&args.command))?;
    match &args.output {
        Some(p) => write(p, &text)?,
        None => std::io::stdout()
            .write_all(text.as_bytes())
            .map_err(|e| CliError::io("cannot write to stdout", e))?,
    }
    Ok(Outcome::Success)
}
