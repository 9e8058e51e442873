//! `cdpr import caspr BODIES.xml CABLES.xml [TRAJECTORIES.xml] [--cable-set ID]
//! [--trajectory ID]`: a CASPR model as a design file on standard output
//! ([`crate::caspr::import`]); what the design cannot hold goes to standard error as
//! `cdpr: warning: ...` lines.

use super::args::{CasprArgs, ImportArgs, ImportFormat};
use super::{Io, MAX_INPUT, Outcome, Source, read_capped, usage};

/// `cdpr import`.
pub fn run(args: &ImportArgs, io: &mut Io<'_>) -> Outcome {
    match &args.format {
        ImportFormat::Caspr(a) => run_caspr(a, io),
    }
}

fn read_text(
    path: &str,
    name: &str,
    io: &mut Io<'_>,
) -> std::result::Result<String, super::Failure> {
    let source = Source {
        name,
        cap: MAX_INPUT,
        remedy: "give the path of a CASPR model file",
    };
    let (bytes, what) = read_capped(path, io.stdin, &source)?;
    String::from_utf8(bytes).map_err(|_| {
        usage(format!(
            "{name}: {what} is not UTF-8 text: save it as UTF-8 XML"
        ))
    })
}

fn run_caspr(a: &CasprArgs, io: &mut Io<'_>) -> Outcome {
    if a.trajectory.is_some() && a.trajectories.is_none() {
        return Err(usage(
            "--trajectory: chooses among the trajectories of TRAJECTORIES.xml: give that file too",
        ));
    }
    let bodies = read_text(&a.bodies, "BODIES.xml", io)?;
    let cables = read_text(&a.cables, "CABLES.xml", io)?;
    let trajectories = match &a.trajectories {
        Some(p) => Some(read_text(p, "TRAJECTORIES.xml", io)?),
        None => None,
    };
    let imported = crate::caspr::import(
        &bodies,
        &cables,
        trajectories.as_deref(),
        a.cable_set.as_deref(),
        a.trajectory.as_deref(),
    )?;
    for w in &imported.warnings {
        writeln!(io.stderr, "cdpr: warning: {}", super::one_line(w))?;
    }
    writeln!(io.stdout, "{}", imported.design.to_json())?;
    Ok(())
}
