//! The `cdpr` command, as a library function so that tests drive it without spawning a
//! process: [`run`] takes the arguments (without the program name) and the three streams and
//! returns the exit status.
//!
//! - 0: done, the answer is on standard output (JSON for `eval`, `pose`, `preset`).
//! - 2: bad input (an argument, the design file, a pose): exactly one line on standard error
//!   that names the field or argument and says what to change.
//! - 1: the output could not be written.
//!
//! The arguments are declared and parsed with `clap` (`args`): every subcommand answers
//! `--help`, and `cdpr help CMD` prints the same. Each subcommand lives in its own file with
//! `pub fn run(args: &XArgs, io: &mut Io<'_>) -> Outcome`; [`run`] parses and dispatches.
//! Helpers shared by subcommands: [`read_capped`] (a path or `-` for standard input, capped),
//! [`read_design`], [`write_json`].

use crate::design::Design;
use crate::error::Error;
use args::Command;
use clap::error::ErrorKind;
use std::io::{Read, Write};

pub mod args;
mod bench;
mod eval;
mod explore;
mod import;
mod link;
mod merge;
mod motion;
mod pose;
mod presets;
mod progress;
mod synth;
mod table1;

/// The three streams of a command.
pub struct Io<'a> {
    /// Standard input (a design file when the path is `-`).
    pub stdin: &'a mut dyn Read,
    /// Standard output: the answer.
    pub stdout: &'a mut dyn Write,
    /// Standard error: one line when the input is bad; notes of long runs.
    pub stderr: &'a mut dyn Write,
    /// Whether the process's standard error is a terminal (a progress bar may be drawn).
    pub stderr_is_terminal: bool,
}

/// Why a subcommand stopped early.
#[derive(Debug)]
pub enum Failure {
    /// Bad input: exit status 2 and the error's message on one line.
    Input(Error),
    /// Writing the answer failed: exit status 1.
    Output(std::io::Error),
}

impl From<Error> for Failure {
    fn from(e: Error) -> Self {
        Failure::Input(e)
    }
}

/// Only for writes to standard output: errors reading input are [`Failure::Input`].
impl From<std::io::Error> for Failure {
    fn from(e: std::io::Error) -> Self {
        Failure::Output(e)
    }
}

/// What a subcommand returns.
pub type Outcome = std::result::Result<(), Failure>;

/// A usage error naming the argument, as a [`Failure`].
pub fn usage(message: impl Into<String>) -> Failure {
    Failure::Input(Error::Usage(message.into()))
}

/// Runs the `cdpr` command with `args` (without the program name); returns the exit status.
pub fn run(
    args: &[String],
    stdin: &mut dyn Read,
    stdout: &mut dyn Write,
    stderr: &mut dyn Write,
) -> i32 {
    run_with(args, stdin, stdout, stderr, false)
}

/// As [`run`]; `stderr_is_terminal` lets long runs draw a progress bar on the process's
/// standard error instead of writing a few plain lines to `stderr`.
pub fn run_with(
    args: &[String],
    stdin: &mut dyn Read,
    stdout: &mut dyn Write,
    stderr: &mut dyn Write,
    stderr_is_terminal: bool,
) -> i32 {
    let mut io = Io {
        stdin,
        stdout,
        stderr,
        stderr_is_terminal,
    };
    let outcome = match parse(args) {
        Ok(Parsed::Run(cli)) => dispatch(cli.command, &mut io),
        Ok(Parsed::Help(text)) => io.stdout.write_all(text.as_bytes()).map_err(Failure::from),
        Err(line) => Err(usage(line)),
    };
    report(io.stderr, outcome)
}

/// What the arguments ask for.
enum Parsed {
    /// A subcommand to run.
    Run(Box<args::Cli>),
    /// `help`, `--help`: the text to print.
    Help(String),
}

/// Parses the arguments with `clap`; a usage error is one line.
fn parse(args: &[String]) -> std::result::Result<Parsed, String> {
    use clap::Parser;
    if args.is_empty() {
        return Err(format!(
            "command: none given: use one of {} (see cdpr help)",
            args::command_names()
        ));
    }
    let argv = std::iter::once("cdpr".to_string()).chain(args.iter().cloned());
    match args::Cli::try_parse_from(argv) {
        Ok(cli) => Ok(Parsed::Run(Box::new(cli))),
        Err(e) if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) => {
            Ok(Parsed::Help(e.render().to_string()))
        }
        Err(e) => {
            use clap::CommandFactory;
            let typed = args[0].as_str();
            let known = args::Cli::command()
                .get_subcommands()
                .any(|c| c.get_name() == typed);
            Err(args::error_line(&e, known.then_some(typed)))
        }
    }
}

fn dispatch(command: Command, io: &mut Io<'_>) -> Outcome {
    match command {
        Command::Eval(a) => eval::run(&a, io),
        Command::Pose(a) => pose::run(&a, io),
        Command::Motion(a) => motion::run(&a, io),
        Command::Import(a) => import::run(&a, io),
        Command::Presets(a) => presets::run_list(&a, io),
        Command::Preset(a) => presets::run_one(&a, io),
        Command::Table1(a) => table1::run(&a, io),
        Command::Bench(a) => bench::run(&a, io),
        Command::Link(a) => link::run_link(&a, io),
        Command::Unlink(a) => link::run_unlink(&a, io),
        Command::Explore(a) => explore::run(&a, io),
        Command::Merge(a) => merge::run(&a, io),
        Command::BenchExplore(a) => explore::run_bench(&a, io),
        Command::Synth(a) => synth::run(&a, io),
    }
}

/// Maps an outcome to the exit status, writing the one line for bad input.
fn report(stderr: &mut dyn Write, outcome: Outcome) -> i32 {
    match outcome {
        Ok(()) => 0,
        Err(Failure::Input(e)) => {
            let _ = writeln!(stderr, "cdpr: {}", one_line(&e.to_string()));
            2
        }
        Err(Failure::Output(e)) => {
            let _ = writeln!(
                stderr,
                "cdpr: cannot write the output: {}",
                one_line(&e.to_string())
            );
            1
        }
    }
}

/// The message on one line (control characters become spaces).
pub fn one_line(s: &str) -> String {
    s.chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .collect::<String>()
        .trim()
        .to_string()
}

/// A user-typed string, shortened and on one line, for quoting in a message.
pub fn printable(s: &str) -> String {
    let s = one_line(s);
    if s.chars().count() > 40 {
        format!("{}...", s.chars().take(40).collect::<String>())
    } else {
        s
    }
}

/// Largest design file read, bytes.
pub const MAX_INPUT: u64 = 16 << 20;

/// What a file argument is, for [`read_capped`]'s messages.
pub struct Source<'a> {
    /// The argument's name, e.g. `DESIGN.json`.
    pub name: &'a str,
    /// Largest size read, bytes.
    pub cap: u64,
    /// What to give instead, e.g. "give the path of a design file".
    pub remedy: &'a str,
}

/// The bytes of `path`, or of standard input when `path` is `-`, at most `source.cap` of them;
/// with what the file is called in messages ("standard input" or the quoted path).
pub fn read_capped(
    path: &str,
    stdin: &mut dyn Read,
    source: &Source<'_>,
) -> std::result::Result<(Vec<u8>, String), Failure> {
    let Source { name, cap, remedy } = *source;
    let mut bytes = Vec::new();
    let (what, read) = if path == "-" {
        let r = stdin.take(cap + 1).read_to_end(&mut bytes);
        ("standard input".to_string(), r)
    } else {
        let shown = format!("'{}'", printable(path));
        match std::fs::File::open(path) {
            Ok(f) => {
                let r = f.take(cap + 1).read_to_end(&mut bytes);
                (shown, r)
            }
            Err(e) => {
                return Err(usage(format!(
                    "{name}: cannot open {shown} ({}): {remedy}",
                    one_line(&e.to_string())
                )));
            }
        }
    };
    if let Err(e) = read {
        return Err(usage(format!(
            "{name}: cannot read {what} ({}): {remedy}",
            one_line(&e.to_string())
        )));
    }
    if bytes.len() as u64 > cap {
        return Err(usage(format!(
            "{name}: {what} is larger than {} MiB: {remedy}",
            cap >> 20
        )));
    }
    Ok((bytes, what))
}

/// Reads and validates a design from `path`, or from standard input when `path` is `-`.
pub fn read_design(path: &str, stdin: &mut dyn Read) -> std::result::Result<Design, Failure> {
    let source = Source {
        name: "DESIGN.json",
        cap: MAX_INPUT,
        remedy: "give a design file of a few kilobytes (its path, or - to read standard input)",
    };
    let (bytes, what) = read_capped(path, stdin, &source)?;
    let text = String::from_utf8(bytes).map_err(|_| {
        usage(format!(
            "DESIGN.json: {what} is not UTF-8 text: save the design file as UTF-8 JSON"
        ))
    })?;
    if !text.trim_start().starts_with('{') {
        return Err(usage(
            "design file: is not a JSON object: write {\"platform\": ..., \"cables\": [...], \
             \"transmission\": [...], \"workspace\": {...}} (see `cdpr preset fig3a`)",
        ));
    }
    Design::from_json(&text).map_err(Failure::Input)
}

/// A core error in the command line's words: a grid too large for a cap names `--nx`/`--ny`
/// when the error's field is `workspace.nx` or `workspace.ny` and the grid came from them.
pub fn with_grid_flags(e: Error, from_flags: bool) -> Failure {
    match e.field_name() {
        Some(f @ ("workspace.nx" | "workspace.ny")) if from_flags => {
            let field = f.to_string();
            Failure::Input(Error::field(
                field,
                format!(
                    "{} (on the command line: lower --nx or --ny)",
                    message_of(&e)
                ),
            ))
        }
        _ => Failure::Input(e),
    }
}

/// The message of an error without its field.
fn message_of(e: &Error) -> String {
    match e {
        Error::Field { message, .. } => message.clone(),
        other => other.to_string(),
    }
}

/// Writes `value` as JSON (pretty unless `compact`) and a newline.
pub fn write_json<T: serde::Serialize + ?Sized>(
    out: &mut dyn Write,
    value: &T,
    compact: bool,
) -> Outcome {
    let text = if compact {
        serde_json::to_string(value)
    } else {
        serde_json::to_string_pretty(value)
    }
    .map_err(|e| Failure::Output(std::io::Error::other(e)))?;
    out.write_all(text.as_bytes())?;
    out.write_all(b"\n")?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_cap_gets_the_flags_wording_only_from_the_flags() {
        let e = Error::field(
            "workspace.nx",
            "4096 x 4096 poses is more than the cap: lower nx",
        );
        let Failure::Input(with) = with_grid_flags(e.clone(), true) else {
            panic!("not an input error");
        };
        assert_eq!(with.field_name(), Some("workspace.nx"));
        assert!(
            with.to_string()
                .ends_with("(on the command line: lower --nx or --ny)")
        );
        let Failure::Input(without) = with_grid_flags(e.clone(), false) else {
            panic!("not an input error");
        };
        assert_eq!(without, e);
        let other = Error::field("cables[0].base", "x");
        let Failure::Input(o) = with_grid_flags(other.clone(), true) else {
            panic!("not an input error");
        };
        assert_eq!(o, other);
    }
}
