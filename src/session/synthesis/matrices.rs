//! The section's `transmission` as a list of matrices, as the panel's text shows it and the
//! user types it: one matrix per paragraph (matrices apart by a blank line), rows apart by a
//! new line, `;` or `/`, entries 0 or 1 apart by spaces or commas (a run of 0/1 digits such
//! as `1100`, as the top designs show C, is one entry per digit).
//!
//! [`parse`] reads the text into the list (a problem at the field for what is not 0/1 or an
//! empty row or matrix); the checks of the matrices themselves (one entry per cable, a 1 in
//! every row and column, the rows against `actuators`) are the core's
//! ([`crate::design::synthesis::validate`]), at `synthesis.transmission[q][i]`. [`text`] is
//! what [`parse`] reads back to the same list.

use super::super::edit::short;
use crate::error::{Error, Result};

/// The text of a list of matrices: rows on their own lines, entries apart by a space,
/// matrices apart by a blank line.
pub fn text(list: &[Vec<Vec<u8>>]) -> String {
    list.iter()
        .map(|c| {
            c.iter()
                .map(|row| {
                    row.iter()
                        .map(|v| v.to_string())
                        .collect::<Vec<_>>()
                        .join(" ")
                })
                .collect::<Vec<_>>()
                .join("\n")
        })
        .collect::<Vec<_>>()
        .join("\n\n")
}

/// The list of matrices `text` gives (see the [module docs](self)); a problem at `field`
/// naming the matrix and row to change otherwise.
pub fn parse(field: &str, text: &str) -> Result<Vec<Vec<Vec<u8>>>> {
    let bad = |m: String| Error::field(field, m);
    // paragraphs: runs of lines apart by blank lines
    let mut paragraphs: Vec<Vec<&str>> = vec![Vec::new()];
    for line in text.lines() {
        if line.trim().is_empty() {
            if !paragraphs.last().is_some_and(Vec::is_empty) {
                paragraphs.push(Vec::new());
            }
        } else if let Some(p) = paragraphs.last_mut() {
            p.push(line);
        }
    }
    paragraphs.retain(|p| !p.is_empty());
    if paragraphs.is_empty() {
        return Err(bad(
            "has no matrix: give at least one, its rows on their own lines (or apart by ;) \
             and their entries 0 or 1, or choose any C or the design's"
                .into(),
        ));
    }
    let mut list = Vec::with_capacity(paragraphs.len());
    for (q, lines) in paragraphs.iter().enumerate() {
        let mut c = Vec::new();
        let rows = lines.iter().flat_map(|l| l.split([';', '/']));
        for (i, row) in rows.enumerate() {
            let at = format!("matrix {}, row {}", q + 1, i + 1);
            let mut entries = Vec::new();
            for tok in row.split(|ch: char| ch.is_whitespace() || ch == ',') {
                if tok.is_empty() {
                    continue;
                }
                if !tok.chars().all(|ch| ch == '0' || ch == '1') {
                    return Err(bad(format!(
                        "{at}: \"{}\" is not 0 or 1: entries of C are 0 or 1, apart by spaces \
                         or commas",
                        short(tok)
                    )));
                }
                entries.extend(tok.bytes().map(|b| b - b'0'));
            }
            if entries.is_empty() {
                return Err(bad(format!(
                    "{at} is empty: give its entries (0 or 1, one per cable), or remove the \
                     extra ; or /"
                )));
            }
            c.push(entries);
        }
        list.push(c);
    }
    Ok(list)
}
