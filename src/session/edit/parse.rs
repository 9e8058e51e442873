//! Reading what is typed: [`Parser`] collects a problem (naming the design-file field) for
//! every number that does not read; [`num`] is the text shown for a number, [`short`] user
//! text shortened for messages. Shared by the edit model and its forces part, so that neither
//! imports the other's parsing.

use crate::design::limits;
use crate::error::Error;

/// Reads the numbers of an edit, collecting a problem for every one that does not read.
#[derive(Default)]
pub(crate) struct Parser {
    pub(crate) problems: Vec<Error>,
}

impl Parser {
    pub(crate) fn number(&mut self, field: String, text: &str, what: &str) -> f64 {
        let t = text.trim();
        if t.is_empty() {
            self.problems
                .push(Error::field(field, format!("is empty: type {what}")));
            return 0.0;
        }
        t.parse::<f64>().unwrap_or_else(|_| {
            let msg = format!("\"{}\" is not a number: type {what}", short(t));
            self.problems.push(Error::field(field, msg));
            0.0
        })
    }

    pub(crate) fn cells(&mut self, field: &str, text: &str) -> usize {
        let t = text.trim();
        t.parse::<usize>().unwrap_or_else(|_| {
            let msg = format!(
                "\"{}\" is not a whole number: give between 1 and {} cells",
                short(t),
                limits::MAX_GRID_SIDE
            );
            self.problems.push(Error::field(field, msg));
            1
        })
    }
}

/// At most 40 characters of user text, for messages.
pub(crate) fn short(s: &str) -> String {
    let mut out: String = s.chars().take(40).collect();
    if s.chars().count() > 40 {
        out.push('…');
    }
    out
}

/// The text shown for a number: the shortest that reads back as the same f64, except that
/// floating-point noise such as 0.15000000000000002 (= 0.05 + 0.1) is shown with 12
/// significant digits.
pub fn num(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let plain = format!("{v}");
    if plain.len() <= 12 || !v.is_finite() {
        return plain;
    }
    let digits = (11 - v.abs().log10().floor() as i32).clamp(0, 15) as usize;
    let r = format!("{v:.digits$}");
    let r = if r.contains('.') {
        r.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        r
    };
    match r.parse::<f64>() {
        Ok(p) if (p - v).abs() <= 1e-11 * v.abs() => r,
        _ => plain,
    }
}
