//! The arguments of every subcommand, declared with `clap`'s derive, and [`error_line`]: a
//! `clap` error as the command's one line on standard error.
//!
//! Values are checked by the parsers here (`whole`, `coordinate`, ...), so that a bad value is
//! a usage error that names its argument and says what to give; `clap` also writes every
//! subcommand's `--help` from the doc comments below. Negative numbers are values, not options
//! (`cdpr pose d.json -0.5 0.2`, `--min-gsi -1`).

use super::printable;
use crate::design::limits;
use crate::explore::{Index, Rank};
use crate::grid::AverageOver;
use clap::error::{ContextKind, ContextValue, ErrorKind};
use clap::{Args, Parser, Subcommand};

/// The synopsis at the top of `cdpr help`.
const SYNOPSIS: &str = "\
cdpr eval DESIGN.json [--nx N --ny N] [--maps] [--over wcw|grid]
       cdpr pose DESIGN.json X Y [PHI]
       cdpr motion DESIGN.json [--dt S] [--csv]
       cdpr import caspr BODIES.xml CABLES.xml [TRAJECTORIES.xml] [--cable-set ID] [--trajectory ID]
       cdpr presets [--json] | cdpr preset NAME | cdpr table1 [--json]
       cdpr bench [--n 512] [--preset ID] [--repeat 10] [--kernel K] [--json]
       cdpr link DESIGN.json [--url BASE] | cdpr unlink LINK [--state]
       cdpr explore DESIGN.json --actuators M [--rank R] [--top N] [--shard I/N] [...]
       cdpr merge PART.json... [--rank R] [--top N] [--distinct DESIGN.json] [...]
       cdpr bench-explore [--n 64] [--actuators 4] [--repeat 3] [--json]
       cdpr synth DESIGN.json [--seed S] [--evaluations N] [--threads T] [--top K] [--quiet]
       cdpr help [COMMAND]";

const AFTER: &str = "DESIGN.json may be - to read the design from standard input.
Exit status: 0 done (also when the reader closes the pipe early, as `| head` does), 2 bad
input (one line on standard error naming the field or argument), 1 the output could not be
written, 70 an internal fault of cdpr (a bug to report, not a mistake in the input).";

/// Kinetostatic analysis of planar cable-driven parallel robots with a transmission matrix.
#[derive(Debug, Parser)]
#[command(
    name = "cdpr",
    bin_name = "cdpr",
    override_usage = SYNOPSIS,
    after_help = AFTER,
    subcommand_required = true,
    disable_version_flag = true
)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Global indices GDI, GSI, GSM, WCW over the workspace grid (JSON)
    Eval(EvalArgs),
    /// Every matrix and index at one pose (JSON)
    #[command(allow_negative_numbers = true)]
    Pose(PoseArgs),
    /// Along the design's trajectory: winch lengths and speeds, tensions, infeasible intervals
    #[command(allow_negative_numbers = true)]
    Motion(MotionArgs),
    /// Another tool's model files as a design file (standard output)
    Import(ImportArgs),
    /// List the built-in designs
    Presets(JsonArg),
    /// Print a built-in design as a design file
    Preset(PresetArgs),
    /// The paper's Table 1 beside ours, with the differences
    Table1(JsonArg),
    /// Poses per second evaluating all four maps on an n x n grid, single-threaded
    Bench(BenchArgs),
    /// The share-link fragment (#v1....) that opens the design on the page
    Link(LinkArgs),
    /// A link (fragment or whole address) back to a design file
    Unlink(UnlinkArgs),
    /// Every transmission matrix for the design's cables and M actuators, ranked (JSON)
    #[command(allow_negative_numbers = true)]
    Explore(ExploreArgs),
    /// Merge the outputs of `cdpr explore --shard` runs into one ranked list
    #[command(allow_negative_numbers = true)]
    Merge(MergeArgs),
    /// Seconds to evaluate every candidate for fig3a's 8 cables, one thread and all cores
    BenchExplore(BenchExploreArgs),
    /// Synthesise anchors and C for the design's synthesis section, with a certificate (JSON)
    Synth(SynthArgs),
}

/// `cdpr synth`.
#[derive(Debug, Args)]
#[command(
    long_about = "Synthesises a design for the requirement in the design file's synthesis \
    section (region, anchor boxes, actuators, transmission, objective, budget): searches the \
    transmission matrices and the anchors, then proves a lower bound of the margin over the \
    whole region. Prints JSON: design, objective, certificate, evaluations, seconds, top, \
    pareto. Shows a progress bar on standard error when it is a terminal."
)]
pub struct SynthArgs {
    /// The design file (with a synthesis section), or - for standard input
    #[arg(value_name = "DESIGN.json")]
    pub design: String,
    /// The seed of the search (default: the section's seed)
    #[arg(long, value_name = "S", value_parser = seed)]
    pub seed: Option<u64>,
    /// Most design evaluations (default: the section's budget.evaluations)
    #[arg(long, value_name = "N",
          value_parser = whole(1, crate::synthesis::spec::MAX_EVALUATIONS as usize,
                               "the most design evaluations"))]
    pub evaluations: Option<usize>,
    /// Threads to use (default: every core); the result does not depend on it
    #[arg(long, value_name = "T", value_parser = whole(1, 1024, "how many threads to use"))]
    pub threads: Option<usize>,
    /// Designs listed in top
    #[arg(long, value_name = "K", default_value_t = 5,
          value_parser = whole(1, 1000, "how many designs to list"))]
    pub top: usize,
    /// No progress on standard error
    #[arg(long)]
    pub quiet: bool,
}

/// A seed: a whole number from 0 to 2^64 - 1.
fn seed(s: &str) -> Parsed<u64> {
    s.trim().parse::<u64>().map_err(|_| {
        format!(
            "'{}' is not a whole number from 0 to 18446744073709551615: give a seed",
            printable(s)
        )
    })
}

/// `--json` alone.
#[derive(Debug, Args)]
pub struct JsonArg {
    /// Print JSON instead of a table
    #[arg(long)]
    pub json: bool,
}

/// `cdpr eval`.
#[derive(Debug, Args)]
#[command(
    long_about = "Global indices GDI, GSI, GSM and WCW over the workspace grid, as JSON. \
    --maps adds the four maps (row-major, x fastest, from y_min; null where undefined)."
)]
pub struct EvalArgs {
    /// The design file, or - for standard input
    #[arg(value_name = "DESIGN.json")]
    pub design: String,
    /// Grid cells along x (default: the design's workspace.nx)
    #[arg(long, value_name = "N", value_parser = whole(1, limits::MAX_GRID_SIDE, "the cells along x"))]
    pub nx: Option<usize>,
    /// Grid cells along y (default: the design's workspace.ny)
    #[arg(long, value_name = "N", value_parser = whole(1, limits::MAX_GRID_SIDE, "the cells along y"))]
    pub ny: Option<usize>,
    /// Add the four maps to the output
    #[arg(long)]
    pub maps: bool,
    /// The poses GDI/GSI/GSM average over: wcw (the wrench-closure poses, W of eq. 12) or grid
    #[arg(long, value_name = "SET", default_value = "wcw", value_parser = average_over)]
    pub over: AverageOver,
}

/// `cdpr pose`.
#[derive(Debug, Args)]
pub struct PoseArgs {
    /// The design file, or - for standard input
    #[arg(value_name = "DESIGN.json")]
    pub design: String,
    /// The platform's x, metres
    #[arg(value_name = "X", value_parser = coordinate("the platform's x in metres"))]
    pub x: f64,
    /// The platform's y, metres
    #[arg(value_name = "Y", value_parser = coordinate("the platform's y in metres"))]
    pub y: f64,
    /// The orientation, radians: only for a rigid platform (default: the workspace's phi)
    #[arg(value_name = "PHI", value_parser = coordinate("the platform's orientation in radians"))]
    pub phi: Option<f64>,
}

/// `cdpr motion`.
#[derive(Debug, Args)]
#[command(
    long_about = "Along the design's trajectory section, at every sample: pose, velocity, \
    acceleration, cable lengths, actuator lengths q = C l and speeds q' = C l', the tensions of \
    minimum 2-norm, the tension and capacity margins, wrench feasibility and closure, cable \
    interference; a summary and the infeasible intervals (JSON), or one CSV row a sample."
)]
pub struct MotionArgs {
    /// The design file (with a trajectory section), or - for standard input
    #[arg(value_name = "DESIGN.json")]
    pub design: String,
    /// The time step, seconds (default: the trajectory's time_step)
    #[arg(long, value_name = "S", value_parser = coordinate("the time step in seconds"))]
    pub dt: Option<f64>,
    /// One CSV row a sample instead of JSON
    #[arg(long)]
    pub csv: bool,
}

/// `cdpr import`.
#[derive(Debug, Args)]
pub struct ImportArgs {
    /// The files' format.
    #[command(subcommand)]
    pub format: ImportFormat,
}

/// The formats `cdpr import` reads.
#[derive(Debug, Subcommand)]
pub enum ImportFormat {
    /// A CASPR model: its bodies and cables XML files, and optionally its trajectories
    Caspr(CasprArgs),
}

/// `cdpr import caspr`.
#[derive(Debug, Args)]
pub struct CasprArgs {
    /// The bodies file (one link_rigid, a planar joint)
    #[arg(value_name = "BODIES.xml")]
    pub bodies: String,
    /// The cables file (cable_ideal cables)
    #[arg(value_name = "CABLES.xml")]
    pub cables: String,
    /// The trajectories file
    #[arg(value_name = "TRAJECTORIES.xml")]
    pub trajectories: Option<String>,
    /// The cable set's id (default: the file's default_cable_set)
    #[arg(long, value_name = "ID")]
    pub cable_set: Option<String>,
    /// The trajectory's id (default: the first)
    #[arg(long, value_name = "ID")]
    pub trajectory: Option<String>,
}

/// `cdpr preset`.
#[derive(Debug, Args)]
pub struct PresetArgs {
    /// The preset's id (see `cdpr presets`)
    #[arg(value_name = "NAME", value_parser = preset_id)]
    pub name: String,
}

/// `cdpr bench`.
#[derive(Debug, Args)]
#[command(
    long_about = "Poses per second evaluating all four maps (and the global sums) of each \
    preset on an n x n grid over its workspace, single-threaded: the best of --repeat runs, and \
    the slowest for the spread."
)]
pub struct BenchArgs {
    /// The grid side (cells along x and y)
    #[arg(long, value_name = "N", default_value_t = 512,
          value_parser = whole(1, 2048, "the grid side (cells along x and y)"))]
    pub n: usize,
    /// Only this preset (default: every preset)
    #[arg(long, value_name = "ID", value_parser = preset_id)]
    pub preset: Option<String>,
    /// Timed runs per preset
    #[arg(long, value_name = "RUNS", default_value_t = 10,
          value_parser = whole(1, 100, "how many timed runs per preset"))]
    pub repeat: usize,
    /// The point-platform kernel build: portable, avx2 or avx512 (default: the widest this CPU runs)
    #[arg(long, value_name = "K")]
    pub kernel: Option<String>,
    /// Print JSON instead of a table
    #[arg(long)]
    pub json: bool,
}

/// `cdpr link`.
#[derive(Debug, Args)]
pub struct LinkArgs {
    /// The design file, or - for standard input
    #[arg(value_name = "DESIGN.json")]
    pub design: String,
    /// The page's address, put before the fragment
    #[arg(long, value_name = "BASE")]
    pub url: Option<String>,
}

/// `cdpr unlink`.
#[derive(Debug, Args)]
pub struct UnlinkArgs {
    /// The #v1.... fragment or the whole address
    #[arg(value_name = "LINK")]
    pub link: String,
    /// Also give the view (maps, compare partner, pose, embed flags)
    #[arg(long)]
    pub state: bool,
}

/// The options that choose and order the candidates written (`explore` and `merge`).
#[derive(Debug, Args)]
pub struct SelectionArgs {
    /// Best first by: gdi, gsi, gsm, wcw, wfw, capacity (the last two need a forces section), or
    /// weights such as gdi=1,wcw=0.5
    #[arg(long, value_name = "R", value_parser = rank)]
    pub rank: Option<Rank>,
    /// How many candidates to keep (0: all)
    #[arg(long, value_name = "N", default_value_t = 20,
          value_parser = whole(0, usize::MAX, "how many candidates to keep (0: all)"))]
    pub top: usize,
    /// Keep only candidates with GDI at least X
    #[arg(long, value_name = "X", value_parser = bound)]
    pub min_gdi: Option<f64>,
    /// Keep only candidates with GSI at least X
    #[arg(long, value_name = "X", value_parser = bound)]
    pub min_gsi: Option<f64>,
    /// Keep only candidates with GSM at least X (N/m)
    #[arg(long, value_name = "X", value_parser = bound)]
    pub min_gsm: Option<f64>,
    /// Keep only candidates with a WCW ratio at least X
    #[arg(long, value_name = "X", value_parser = bound)]
    pub min_wcw: Option<f64>,
    /// Keep only candidates with a WFW ratio at least X (a design with forces)
    #[arg(long, value_name = "X", value_parser = bound)]
    pub min_wfw: Option<f64>,
    /// Keep only candidates with a mean capacity margin at least X (N; a design with forces)
    #[arg(long, value_name = "X", value_parser = bound)]
    pub min_capacity: Option<f64>,
    /// Keep only the Pareto front of two indices, e.g. gdi,gsi
    #[arg(long, value_name = "A,B", value_parser = pareto)]
    pub pareto: Option<(Index, Index)>,
    /// Write CSV instead of JSON
    #[arg(long)]
    pub csv: bool,
}

/// `cdpr explore`.
#[derive(Debug, Args)]
#[command(
    long_about = "Every transmission matrix for the design's cables and M actuators (each \
    cable on one actuator, each actuator on at least one cable, once up to relabelling), \
    evaluated on the grid and ranked best first (JSON, one candidate per line). The count and \
    an estimate of the time are printed on standard error before a run of more than a few \
    seconds, and its progress while it runs; a run of more than --max-candidates is refused: \
    split it with --shard and merge the parts with `cdpr merge`."
)]
pub struct ExploreArgs {
    /// The design file, or - for standard input
    #[arg(value_name = "DESIGN.json")]
    pub design: String,
    /// The number of actuators m
    #[arg(long, value_name = "M",
          value_parser = whole(1, limits::MAX_ACTUATORS, "the number of actuators m"))]
    pub actuators: usize,
    /// Grid cells along x (default: the design's workspace.nx)
    #[arg(long, value_name = "N", value_parser = whole(1, limits::MAX_GRID_SIDE, "the grid cells along x"))]
    pub nx: Option<usize>,
    /// Grid cells along y (default: the design's workspace.ny)
    #[arg(long, value_name = "N", value_parser = whole(1, limits::MAX_GRID_SIDE, "the grid cells along y"))]
    pub ny: Option<usize>,
    /// Evaluate only the I-th of N slices of the candidates (I from 1)
    #[arg(long, value_name = "I/N", value_parser = shard)]
    pub shard: Option<(u64, u64)>,
    /// The poses GDI/GSI/GSM average over: wcw or grid
    #[arg(long, value_name = "SET", default_value = "wcw", value_parser = average_over)]
    pub over: AverageOver,
    /// Threads to use (default: every core)
    #[arg(long, value_name = "N", value_parser = whole(1, 1024, "how many threads to use"))]
    pub threads: Option<usize>,
    /// Let cables be driven by no actuator
    #[arg(long)]
    pub allow_unused: bool,
    /// Only print how many candidates there are
    #[arg(long)]
    pub count: bool,
    /// Keep one of each physically distinct design (cables with the same anchors are interchangeable)
    #[arg(long)]
    pub distinct: bool,
    /// Refuse a run (or shard) of more candidates than this
    #[arg(long, value_name = "N", default_value_t = DEFAULT_MAX_CANDIDATES,
          value_parser = whole(1, usize::MAX, "the most candidates one run may evaluate"))]
    pub max_candidates: usize,
    /// Print the count, the estimate and the progress on standard error even for a short run
    #[arg(long)]
    pub progress: bool,
    /// The selection
    #[command(flatten)]
    pub selection: SelectionArgs,
}

/// The default of `--max-candidates`: fig3a-sized grids evaluate some 10^5 candidates a
/// second on two cores, so ten million stays within minutes.
pub const DEFAULT_MAX_CANDIDATES: usize = 10_000_000;

/// `cdpr merge`.
#[derive(Debug, Args)]
#[command(
    long_about = "Merges the JSON outputs of `cdpr explore --shard I/N` runs into one \
    ranked list; a candidate present in several parts counts once. Each part keeps only its own \
    best --top, so make the parts with the same --rank and filters and a --top at least as \
    large (or --top 0)."
)]
pub struct MergeArgs {
    /// The outputs of `cdpr explore` runs (- for standard input, at most once)
    #[arg(value_name = "PART.json", required = true, num_args = 1..)]
    pub parts: Vec<String>,
    /// Keep one of each physically distinct design of the design the parts were explored from
    #[arg(long, value_name = "DESIGN.json")]
    pub distinct: Option<String>,
    /// The selection
    #[command(flatten)]
    pub selection: SelectionArgs,
}

/// `cdpr bench-explore`.
#[derive(Debug, Args)]
pub struct BenchExploreArgs {
    /// The grid side
    #[arg(long, value_name = "N", default_value_t = 64, value_parser = whole(1, 512, "the grid side"))]
    pub n: usize,
    /// The number of actuators
    #[arg(long, value_name = "M", default_value_t = 4,
          value_parser = whole(1, 8, "the number of actuators"))]
    pub actuators: usize,
    /// Timed runs (the best is kept)
    #[arg(long, value_name = "RUNS", default_value_t = 3,
          value_parser = whole(1, 100, "how many timed runs"))]
    pub repeat: usize,
    /// The threads of the parallel run (default: every core)
    #[arg(long, value_name = "N", value_parser = whole(1, 1024, "the threads of the parallel run"))]
    pub threads: Option<usize>,
    /// Print JSON instead of text
    #[arg(long)]
    pub json: bool,
}

// ---------------------------------------------------------------- value parsers

type Parsed<T> = Result<T, String>;

/// A whole number in `lo..=hi`.
fn whole(lo: usize, hi: usize, what: &'static str) -> impl Fn(&str) -> Parsed<usize> + Clone {
    move |s| match s.trim().parse::<usize>() {
        Ok(n) if (lo..=hi).contains(&n) => Ok(n),
        _ if hi == usize::MAX => Err(format!(
            "'{}' is not a whole number of at least {lo}: give {what}",
            printable(s)
        )),
        _ => Err(format!(
            "'{}' is not a whole number from {lo} to {hi}: give {what}",
            printable(s)
        )),
    }
}

/// A finite coordinate within the design's cap.
fn coordinate(what: &'static str) -> impl Fn(&str) -> Parsed<f64> + Clone {
    move |s| number(s, what)
}

fn number(s: &str, what: &str) -> Parsed<f64> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v.abs() <= limits::MAX_COORDINATE => Ok(v),
        _ => Err(format!(
            "'{}' is not a usable number: give {what}",
            printable(s)
        )),
    }
}

fn bound(s: &str) -> Parsed<f64> {
    number(s, "a lower bound, e.g. 0.9")
}

fn average_over(s: &str) -> Parsed<AverageOver> {
    s.parse::<AverageOver>().map_err(|e| e.to_string())
}

fn preset_id(s: &str) -> Parsed<String> {
    match crate::presets::get(s) {
        Some(_) => Ok(s.to_string()),
        None => Err(format!(
            "there is no preset '{}': use one of {}",
            printable(s),
            crate::presets::ids()
        )),
    }
}

fn rank(s: &str) -> Parsed<Rank> {
    Rank::parse(s).map_err(|e| e.to_string())
}

fn pareto(s: &str) -> Parsed<(Index, Index)> {
    let parts: Vec<Option<Index>> = s.split(',').map(Index::parse).collect();
    match parts.as_slice() {
        [Some(a), Some(b)] if a != b => Ok((*a, *b)),
        _ => Err(format!(
            "'{}' is not two different indices: write e.g. --pareto gdi,gsi",
            printable(s)
        )),
    }
}

/// `I/N` with 1 <= I <= N, as (I - 1, N).
fn shard(s: &str) -> Parsed<(u64, u64)> {
    let bad = || {
        format!(
            "'{}' is not I/N with 1 <= I <= N: write e.g. --shard 3/8 for the third of eight \
             slices",
            printable(s)
        )
    };
    let (i, n) = s.split_once('/').ok_or_else(bad)?;
    let i: u64 = i.trim().parse().map_err(|_| bad())?;
    let n: u64 = n.trim().parse().map_err(|_| bad())?;
    if i == 0 || n == 0 || i > n {
        return Err(bad());
    }
    Ok((i - 1, n))
}

// ---------------------------------------------------------------- errors on one line

/// The names of the subcommands, for messages.
pub fn command_names() -> String {
    use clap::CommandFactory;
    let mut names: Vec<String> = Cli::command()
        .get_subcommands()
        .map(|c| c.get_name().to_string())
        .collect();
    names.push("help".to_string());
    names.join(", ")
}

fn context(e: &clap::Error, kind: ContextKind) -> Option<String> {
    match e.get(kind)? {
        ContextValue::String(s) => Some(s.clone()),
        ContextValue::Strings(v) => v.first().cloned(),
        ContextValue::StyledStr(s) => Some(s.to_string()),
        ContextValue::StyledStrs(v) => v.first().map(|s| s.to_string()),
        _ => None,
    }
}

/// The argument as a message names it: `--nx` for `--nx <N>`, `X` for `<X>`.
fn arg_name(rendered: &str) -> String {
    let first = rendered.split([' ', '=']).next().unwrap_or(rendered);
    first
        .trim_start_matches('<')
        .trim_end_matches("...")
        .trim_end_matches('>')
        .to_string()
}

/// A `clap` error as one line (without the `cdpr: ` prefix): the argument, what is wrong, and
/// where the help is. `command` is the subcommand typed, if it is one.
pub fn error_line(e: &clap::Error, command: Option<&str>) -> String {
    let see = match command {
        Some(c) => format!(" (see cdpr {c} --help)"),
        None => " (see cdpr help)".to_string(),
    };
    let arg = context(e, ContextKind::InvalidArg);
    let name = arg.as_deref().map(arg_name);
    let value = context(e, ContextKind::InvalidValue).unwrap_or_default();
    let (name, what) = match e.kind() {
        ErrorKind::InvalidSubcommand => (
            "command".to_string(),
            format!(
                "unknown command '{}': use one of {}",
                printable(&context(e, ContextKind::InvalidSubcommand).unwrap_or_default()),
                command_names()
            ),
        ),
        ErrorKind::MissingSubcommand | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => (
            "command".to_string(),
            format!("none given: use one of {}", command_names()),
        ),
        ErrorKind::UnknownArgument => {
            let a = arg.unwrap_or_default();
            let hint = context(e, ContextKind::SuggestedArg)
                .map(|s| format!(": did you mean {s}?"))
                .unwrap_or_default();
            if a.starts_with('-') && a.len() > 1 {
                let for_cmd = command
                    .map(|c| format!(" for `cdpr {c}`"))
                    .unwrap_or_default();
                (printable(&a), format!("unknown option{for_cmd}{hint}"))
            } else {
                (
                    "arguments".to_string(),
                    format!("unexpected '{}'", printable(&a)),
                )
            }
        }
        ErrorKind::MissingRequiredArgument => {
            let a = arg.unwrap_or_default();
            let n = arg_name(&a);
            if n.starts_with('-') {
                (n, format!("missing: give {a}"))
            } else {
                ("arguments".to_string(), format!("missing {n}"))
            }
        }
        ErrorKind::ValueValidation => {
            let why = std::error::Error::source(e).map_or_else(
                || format!("'{}' is not a usable value", printable(&value)),
                |s| s.to_string(),
            );
            (name.unwrap_or_else(|| "arguments".to_string()), why)
        }
        ErrorKind::InvalidValue if value.is_empty() => {
            let a = arg.unwrap_or_default();
            (
                name.unwrap_or_default(),
                format!("needs a value: write {a}"),
            )
        }
        _ => {
            // The first line of clap's own message, without its "error: ".
            let text = e.render().to_string();
            let first = text
                .lines()
                .next()
                .unwrap_or("")
                .trim_start_matches("error: ");
            (
                name.unwrap_or_else(|| "arguments".to_string()),
                first.to_string(),
            )
        }
    };
    let what = what
        .strip_prefix(&format!("{name}: "))
        .map_or(what.clone(), str::to_string);
    format!("{name}: {what}{see}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn the_command_is_well_formed() {
        Cli::command().debug_assert();
    }

    #[test]
    fn argument_names() {
        assert_eq!(arg_name("--nx <N>"), "--nx");
        assert_eq!(arg_name("<X>"), "X");
        assert_eq!(arg_name("<PART.json>..."), "PART.json");
        assert_eq!(arg_name("--maps"), "--maps");
    }
}
