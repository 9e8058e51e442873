//! `cdpr link DESIGN.json [--url BASE]` prints the share-link fragment of a design (the same
//! encoder as the page's Copy link button); `cdpr unlink LINK [--state]` reads a link (its
//! fragment, with or without `#`, or a whole URL) back into a design file.

use super::args::{LinkArgs, UnlinkArgs};
use super::{Io, Outcome, printable, read_design, usage, write_json};
use crate::link::{self, LinkState};

/// `cdpr link DESIGN.json [--url BASE]`.
pub fn run_link(args: &LinkArgs, io: &mut Io<'_>) -> Outcome {
    let design = read_design(&args.design, io.stdin)?;
    let fragment = link::encode(&LinkState::of(design));
    let base = args.url.as_deref().unwrap_or("");
    if base.contains('#') {
        return Err(usage(format!(
            "--url: '{}' already has a fragment (#...): give the page's address without it",
            printable(base)
        )));
    }
    writeln!(io.stdout, "{base}#{fragment}")?;
    Ok(())
}

/// `cdpr unlink LINK [--state]`.
pub fn run_unlink(args: &UnlinkArgs, io: &mut Io<'_>) -> Outcome {
    let state = link::decode(&args.link)?;
    if args.state {
        write_json(io.stdout, &state, false)
    } else {
        write_json(io.stdout, &state.design, false)
    }
}
