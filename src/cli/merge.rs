//! `cdpr merge PART.json... [--rank R] [--top N] [--min-* X] [--pareto A,B] [--csv]`: merges
//! the JSON outputs of `cdpr explore --shard I/N` runs (or any runs of the same enumeration)
//! into one ranked list. A candidate present in several parts counts once.
//!
//! Each part keeps only its own best `--top`, so the merge is the whole run's best `--top` when
//! the parts were made with the same `--rank`, filters and a `--top` at least as large; to
//! rank differently afterwards, make the parts with `--top 0` (every candidate).
//!
//! `--distinct DESIGN.json` keeps one candidate of each physically distinct design (cables of
//! the design with the same anchors are interchangeable), as `cdpr explore --distinct` does.

use super::args::MergeArgs;
use super::explore::{refuse_forces_without_forces, selection_of, write_candidates};
use super::{Failure, Io, Outcome, Source, one_line, printable, read_capped, usage};
use crate::explore::{self, Candidate};
use std::io::Read;

/// Largest part read, bytes (a whole k = 12, m = 5 run with `--top 0` is about 250 MB).
pub const MAX_PART: u64 = 1 << 30;

fn read_part(path: &str, stdin: &mut dyn Read) -> Result<Vec<Candidate>, Failure> {
    let source = Source {
        name: "PART.json",
        cap: MAX_PART,
        remedy: "give the output of a `cdpr explore` run",
    };
    let (bytes, shown) = read_capped(path, stdin, &source)?;
    let list: Vec<Candidate> = serde_json::from_slice(&bytes).map_err(|e| {
        usage(format!(
            "PART.json: {shown} is not the JSON output of `cdpr explore` ({}); run explore \
             without --csv",
            one_line(&e.to_string())
        ))
    })?;
    for c in &list {
        let m = c.transmission.len();
        let ok = (1..=crate::design::limits::MAX_ACTUATORS).contains(&m)
            && c.transmission
                .iter()
                .all(|r| r.len() <= crate::design::limits::MAX_CABLES && r.iter().all(|&v| v <= 1))
            && (0.0..=1.0).contains(&c.global.wcw)
            && c.global.wfw.is_none_or(|v| (0.0..=1.0).contains(&v))
            && c.global.capacity.is_none_or(f64::is_finite);
        if !ok {
            return Err(usage(format!(
                "PART.json: candidate {} in {shown} is not a 0/1 transmission with WCW (and \
                 WFW) ratios in [0, 1]: give the unedited output of `cdpr explore`",
                c.index
            )));
        }
    }
    Ok(list)
}

/// `cdpr merge`.
pub fn run(args: &MergeArgs, io: &mut Io<'_>) -> Outcome {
    if args.parts.iter().filter(|p| *p == "-").count() > 1 {
        return Err(usage(
            "arguments: - (standard input) given twice: give it at most once",
        ));
    }
    let sel = selection_of(&args.selection, args.distinct.is_some());
    let mut parts = Vec::with_capacity(args.parts.len());
    for p in &args.parts {
        parts.push(read_part(p, io.stdin)?);
    }
    // everything of every part, deduplicated and checked; then the one selection pipeline
    let all = explore::merge_parts(parts)?;
    let mut legs = Vec::new();
    if let Some(path) = &args.distinct {
        let design = super::read_design(path, io.stdin)?;
        legs = explore::legs_of(&design);
        if let Some(c) = all.iter().find(|c| c.transmission[0].len() != legs.len()) {
            return Err(usage(format!(
                "--distinct: '{}' has {} cables but candidate {} has {}: give the design the \
                 parts were explored from",
                printable(path),
                legs.len(),
                c.index,
                c.transmission[0].len()
            )));
        }
    }
    // the parts of a design with forces carry wfw (a ratio, always defined there)
    let forces = all.iter().any(|c| c.global.wfw.is_some());
    if !forces && !all.is_empty() {
        refuse_forces_without_forces(
            &sel,
            "no candidate of the parts has wfw: explore a design with a forces section, or \
             select by gdi, gsi, gsm or wcw",
        )?;
    }
    let kept = sel.apply(all, &legs);
    write_candidates(io.stdout, &kept.candidates, args.selection.csv, forces)
}
