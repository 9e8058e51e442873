//! The summary of a [`Path`]: min, max and mean of every column of its samples (WireX's
//! table), and per actuator the greatest |q̇_i| and tau_i with the time each occurs.

use super::path::Path;
use serde::Serialize;

/// min, max and mean of one column over the samples where it is defined.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ColumnSummary {
    /// The column's name, as in the CSV header.
    pub name: String,
    /// Smallest value; `None` when the column is nowhere defined.
    pub min: Option<f64>,
    /// Largest value.
    pub max: Option<f64>,
    /// Mean value.
    pub mean: Option<f64>,
    /// Samples where the column is defined.
    pub defined: usize,
}

/// One actuator's extremes along the path.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ActuatorSummary {
    /// The actuator, from 1.
    pub actuator: usize,
    /// The greatest |q̇_i|, m/s.
    pub max_speed: Option<f64>,
    /// The first time it occurs, s.
    pub max_speed_t: Option<f64>,
    /// The greatest tau_i, N, over the samples with tensions.
    pub max_tension: Option<f64>,
    /// The first time it occurs, s.
    pub max_tension_t: Option<f64>,
}

/// The summary of a path.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Summary {
    /// Number of samples.
    pub samples: usize,
    /// t_end - t_0, s.
    pub duration: f64,
    /// Samples that are infeasible.
    pub infeasible_samples: usize,
    /// Every column of the CSV, in its order.
    pub columns: Vec<ColumnSummary>,
    /// Per actuator.
    pub actuators: Vec<ActuatorSummary>,
}

/// The largest value of `v(i)` over the samples and the first time it occurs.
fn argmax(path: &Path, v: impl Fn(usize) -> Option<f64>) -> (Option<f64>, Option<f64>) {
    let mut best: Option<(f64, f64)> = None;
    for i in 0..path.len() {
        if let Some(x) = v(i).filter(|x| !x.is_nan())
            && best.is_none_or(|(b, _)| x > b)
        {
            best = Some((x, path.t[i]));
        }
    }
    (best.map(|b| b.0), best.map(|b| b.1))
}

impl Summary {
    /// The summary of `path`'s samples.
    pub fn of(path: &Path) -> Summary {
        let names = path.columns();
        let mut acc: Vec<(f64, f64, f64, usize)> =
            vec![(f64::INFINITY, f64::NEG_INFINITY, 0.0, 0); names.len()];
        let mut row = Vec::with_capacity(names.len());
        for i in 0..path.len() {
            path.row(i, &mut row);
            for (a, v) in acc.iter_mut().zip(&row) {
                if let Some(v) = *v {
                    a.0 = a.0.min(v);
                    a.1 = a.1.max(v);
                    a.2 += v;
                    a.3 += 1;
                }
            }
        }
        let columns = names
            .into_iter()
            .zip(acc)
            .map(|(name, (lo, hi, sum, n))| ColumnSummary {
                name,
                min: (n > 0).then_some(lo),
                max: (n > 0).then_some(hi),
                mean: (n > 0).then(|| sum / n as f64),
                defined: n,
            })
            .collect();
        let actuators = (0..path.m)
            .map(|a| {
                let (max_speed, max_speed_t) =
                    argmax(path, |i| Some(path.actuator_speeds(i)[a].abs()));
                let (max_tension, max_tension_t) = argmax(path, |i| path.tensions(i).map(|t| t[a]));
                ActuatorSummary {
                    actuator: a + 1,
                    max_speed,
                    max_speed_t,
                    max_tension,
                    max_tension_t,
                }
            })
            .collect();
        Summary {
            samples: path.len(),
            duration: path.duration(),
            infeasible_samples: path.infeasible_samples.iter().filter(|&&b| b).count(),
            columns,
            actuators,
        }
    }
}
