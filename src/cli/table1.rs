//! `cdpr table1 [--json]`: the paper's Table 1 beside ours, with the difference of each number.
//!
//! Ours: each preset on its 101 x 101 grid of cell centres over [0, 1] x [0, 1] m, E S = 1 N,
//! GDI/GSI/GSM averaged over the wrench-closure poses (the default of `cdpr eval`).

use super::args::JsonArg;
use super::{Io, Outcome, write_json};
use crate::grid::{self, AverageOver, Grid};
use crate::presets::{self, TABLE1};
use crate::robot::Robot;
use serde::Serialize;

const NAMES: [&str; 4] = ["GDI", "GSI", "GSM", "WCW"];

#[derive(Serialize)]
struct Values {
    gdi: Option<f64>,
    gsi: Option<f64>,
    gsm: Option<f64>,
    wcw: Option<f64>,
}

impl Values {
    fn from(v: [Option<f64>; 4]) -> Values {
        Values {
            gdi: v[0],
            gsi: v[1],
            gsm: v[2],
            wcw: v[3],
        }
    }
}

#[derive(Serialize)]
struct Row {
    id: &'static str,
    category: &'static str,
    design: &'static str,
    paper: Values,
    ours: Values,
    difference: Values,
}

/// Our [GDI, GSI, GSM, WCW] for a preset id, as Table 1 is read.
pub fn ours(id: &str) -> [Option<f64>; 4] {
    let Some(d) = presets::get(id) else {
        return [None; 4];
    };
    let Ok(r) = Robot::new(&d) else {
        return [None; 4];
    };
    let g = grid::global_indices(&r, &Grid::of(&r), AverageOver::Wcw);
    [g.gdi, g.gsi, g.gsm, Some(g.wcw)]
}

/// `cdpr table1`.
pub fn run(args: &JsonArg, io: &mut Io<'_>) -> Outcome {
    let rows: Vec<Row> = TABLE1
        .iter()
        .map(|t| {
            let o = ours(t.id);
            let diff: [Option<f64>; 4] = std::array::from_fn(|q| o[q].map(|v| v - t.values[q]));
            Row {
                id: t.id,
                category: t.category,
                design: t.design,
                paper: Values::from(t.values.map(Some)),
                ours: Values::from(o),
                difference: Values::from(diff),
            }
        })
        .collect();
    if args.json {
        return write_json(io.stdout, &rows, false);
    }
    let out = &mut *io.stdout;
    writeln!(
        out,
        "Table 1, the paper beside ours: 101 x 101 cell centres over [0, 1] x [0, 1] m, E S = 1 N,\n\
         GDI, GSI, GSM averaged over the wrench-closure poses (difference = ours - paper)\n"
    )?;
    writeln!(
        out,
        "{:<6} {:<18} {:<12} {:<5} {:>6} {:>8} {:>8}",
        "preset", "category", "design", "index", "paper", "ours", "diff"
    )?;
    let fmt = |v: Option<f64>, w: usize, p: usize| match v {
        Some(v) => format!("{v:>w$.p$}"),
        None => format!("{:>w$}", "-"),
    };
    for (t, r) in TABLE1.iter().zip(&rows) {
        let o = [r.ours.gdi, r.ours.gsi, r.ours.gsm, r.ours.wcw];
        let d = [
            r.difference.gdi,
            r.difference.gsi,
            r.difference.gsm,
            r.difference.wcw,
        ];
        for q in 0..4 {
            writeln!(
                out,
                "{:<6} {:<18} {:<12} {:<5} {:>6.2} {} {}",
                if q == 0 { t.id } else { "" },
                if q == 0 { t.category } else { "" },
                if q == 0 { t.design } else { "" },
                NAMES[q],
                t.values[q],
                fmt(o[q], 8, 4),
                match d[q] {
                    Some(v) => format!("{v:>+8.4}"),
                    None => format!("{:>8}", "-"),
                }
            )?;
        }
    }
    Ok(())
}
