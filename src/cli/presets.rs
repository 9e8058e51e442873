//! `cdpr presets [--json]` lists the built-in designs; `cdpr preset NAME` prints one as a
//! design file.

use super::args::{JsonArg, PresetArgs};
use super::{Io, Outcome, printable, usage, write_json};
use crate::presets;
use serde::Serialize;

#[derive(Serialize)]
struct Entry<'a> {
    id: &'a str,
    name: &'a str,
    platform: crate::Platform,
    cables: usize,
    actuators: usize,
}

/// `cdpr presets`.
pub fn run_list(args: &JsonArg, io: &mut Io<'_>) -> Outcome {
    let all = presets::all();
    if args.json {
        let list: Vec<Entry> = all
            .iter()
            .map(|p| Entry {
                id: p.id,
                name: &p.design.name,
                platform: p.design.platform,
                cables: p.design.cable_count(),
                actuators: p.design.actuator_count(),
            })
            .collect();
        return write_json(io.stdout, &list, false);
    }
    let width = all.iter().map(|p| p.id.len()).max().unwrap_or(0);
    for p in &all {
        writeln!(
            io.stdout,
            "{:<width$} {:<6} k={:<2} m={:<2} {}",
            p.id,
            match p.design.platform {
                crate::Platform::Point => "point",
                crate::Platform::Rigid => "rigid",
            },
            p.design.cable_count(),
            p.design.actuator_count(),
            p.design.name
        )?;
    }
    Ok(())
}

/// `cdpr preset` (the name was checked by the argument parser).
pub fn run_one(args: &PresetArgs, io: &mut Io<'_>) -> Outcome {
    let name = &args.name;
    let Some(d) = presets::get(name) else {
        return Err(usage(format!(
            "NAME: there is no preset '{}': use one of {}",
            printable(name),
            presets::ids()
        )));
    };
    writeln!(io.stdout, "{}", d.to_json())?;
    Ok(())
}
