//! Synthesis (issue 17): from a requirement (frame, motors, payload, a region the platform
//! must hold it over) to a design, anchors and transmission matrix together, with a proof
//! that it meets the requirement over the whole continuous region.
//!
//! Entry point: [`synthesize`] with [`Options`], giving a [`Synthesized`]. Parts:
//!
//! - [`spec`]: the design file's `synthesis` section ([`Synthesis`]) and its validation;
//! - [`eval`]: one candidate evaluated on a sample of the region ([`eval::Problem`]);
//! - [`wcw`]: the scale-free wrench-closure margin, n = 2 and n = 3;
//! - [`prune`]: necessary conditions that discard a C before any evaluation;
//! - [`search`]: screening over C, differential evolution over the anchors;
//! - [`certify`](mod@certify): branch and bound with a Lipschitz bound, a proven lower
//!   bound of the margin over the whole region;
//! - [`rng`]: the seeded generator (xoshiro256** from SplitMix64).
//!
//! # Objectives
//!
//! - `capacity`: the smallest capacity margin (N) over the region's sample;
//! - `wcw`: the smallest wrench-closure margin (rad, [`wcw`]) over the sample;
//! - `gdi`: the mean dexterity over the sample when the region is feasible there (capacity
//!   margin >= 0 with forces, else wrench-closure margin >= 0), else
//!   -1 + v / (1 + |v|) < -1 for the smallest margin v (below every feasible design).
//!
//! The certificate bounds the capacity margin (objectives capacity and gdi with forces) or
//! the wrench-closure margin (wcw, or gdi without forces).

pub mod certify;
pub mod eval;
pub mod prune;
pub mod rng;
pub mod search;
/// The design file's `synthesis` section, kept with the design file ([`crate::design::synthesis`]).
pub use crate::design::synthesis as spec;
pub mod wcw;

pub use certify::{Certificate, certify};
pub use spec::{Objective, Synthesis, validate};

use crate::design::Design;
use crate::error::{Error, Result};
use eval::{Problem, Sample};
use serde::{Deserialize, Serialize};

/// Box centres a certificate may evaluate by default.
pub const DEFAULT_BOXES: usize = 200_000;

/// How a run is done; `None` takes the section's value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// The seed (default the section's `seed`).
    pub seed: Option<u64>,
    /// The evaluations (default the section's `budget.evaluations`).
    pub evaluations: Option<u64>,
    /// Designs listed in `top`.
    pub top: usize,
    /// Box centres the certificate may evaluate.
    pub max_boxes: usize,
    /// The certificate stops splitting when its bound is within this fraction of the
    /// smallest value met.
    pub rel_gap: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            seed: None,
            evaluations: None,
            top: 5,
            max_boxes: DEFAULT_BOXES,
            rel_gap: 0.01,
        }
    }
}

/// One of the best designs: its C, anchors and objective.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TopDesign {
    /// C.
    pub transmission: Vec<Vec<u8>>,
    /// a_j.
    pub anchors: Vec<[f64; 2]>,
    /// b_j (rigid platforms).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub platform: Option<Vec<[f64; 2]>>,
    /// The objective on the search's finest sample.
    pub objective: f64,
}

/// A point of the Pareto front: actuators used against the objective.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParetoPoint {
    /// m.
    pub actuators: usize,
    /// The best objective found with m actuators.
    pub objective: f64,
    /// Its C.
    pub transmission: Vec<Vec<u8>>,
}

/// The outcome of [`synthesize`].
#[derive(Debug, Clone, PartialEq)]
pub struct Synthesized {
    /// The design found: the input with the anchors, platform points and C replaced (the
    /// `synthesis` section kept).
    pub design: Design,
    /// Its objective on the search's finest sample.
    pub objective: f64,
    /// The proof over the whole region.
    pub certificate: Certificate,
    /// Designs evaluated by the search (never more than the budget).
    pub evaluations: u64,
    /// Candidate matrices, and how many the necessary conditions discarded.
    pub candidates: usize,
    /// Discarded by [`prune::hopeless`].
    pub pruned: usize,
    /// The best designs, one per C, best first.
    pub top: Vec<TopDesign>,
    /// With a range of actuators: the non-dominated (fewer actuators, larger objective).
    pub pareto: Option<Vec<ParetoPoint>>,
}

/// Progress: evaluations so far, the budget, the best objective so far.
pub type Report<'a> = &'a mut dyn FnMut(u64, u64, f64);

/// What a live report hears after each generation of the search ([`synthesize_live`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Live {
    /// Evaluations so far.
    pub evaluations: u64,
    /// The budget.
    pub budget: u64,
    /// The best objective of the current run (what [`Report`] hears).
    pub best: f64,
    /// The best design met so far over the whole search (its objective on the sample it was
    /// evaluated on), once there is one.
    pub design: Option<TopDesign>,
}

/// A live report: see [`Live`].
pub type LiveReport<'a> = &'a mut dyn FnMut(&Live);

/// Synthesises the design of a design file with a `synthesis` section (see the module
/// docs); `progress` hears from the search after each generation.
pub fn synthesize(
    design: &Design,
    opts: &Options,
    progress: Option<Report<'_>>,
) -> Result<Synthesized> {
    match progress {
        Some(r) => synthesize_live(
            design,
            opts,
            Some(&mut |l: &Live| r(l.evaluations, l.budget, l.best)),
        ),
        None => synthesize_live(design, opts, None),
    }
}

/// As [`synthesize`], `progress` also handed the best design met so far (for a live view;
/// the search and its result are the same with or without it).
pub fn synthesize_live(
    design: &Design,
    opts: &Options,
    mut progress: Option<LiveReport<'_>>,
) -> Result<Synthesized> {
    design.validate()?;
    let Some(s) = &design.synthesis else {
        return Err(Error::field(
            "synthesis",
            "is missing: add a synthesis section (region, anchors, ...) to the design file",
        ));
    };
    let total = opts.evaluations.unwrap_or_else(|| s.evaluations());
    if total == 0 || total > spec::MAX_EVALUATIONS {
        return Err(Error::Usage(format!(
            "--evaluations: {total} is not within 1..={}",
            spec::MAX_EVALUATIONS
        )));
    }
    let seed = opts.seed.unwrap_or(s.seed);
    let p = Problem::new(design, s);
    let [lo, hi] = s.actuator_range(design);
    let counts = (hi - lo + 1) as u64;
    let mut all: Vec<(TopDesign, usize, eval::Cand, eval::Geometry)> = Vec::new();
    let (mut used, mut ncand, mut pruned) = (0u64, 0usize, 0usize);
    let mut pareto = Vec::new();
    let mut live = Live {
        evaluations: 0,
        budget: total,
        best: f64::NEG_INFINITY,
        design: None,
    };
    for (q, m) in (lo..=hi).enumerate() {
        let mut sm = s.clone();
        if hi > lo {
            sm.actuators = Some(spec::Actuators::Count(m));
        }
        // an even share of what is left for the counts not yet searched
        let share = (total - used) / (counts - q as u64);
        let base = used;
        let mut cb = |u: u64, best: f64, at: Option<(&eval::Cand, &[f64])>| {
            let Some(r) = progress.as_mut() else { return };
            if let Some((c, x)) = at
                && live.design.as_ref().is_none_or(|d| best > d.objective)
            {
                live.design = Some(top_of(&p, &p.geometry(x), c, best));
            }
            (live.evaluations, live.budget, live.best) = (base + u, total, best);
            r(&live);
        };
        let seed_m = seed ^ (m as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ lo as u64;
        let out = search::search(&p, &sm, share.max(1), seed_m, Some(&mut cb))?;
        used += out.evaluations;
        ncand += out.cands.len();
        pruned += out.pruned;
        if let Some(b) = out.ranked.first() {
            pareto.push(ParetoPoint {
                actuators: m,
                objective: b.value,
                transmission: out.cands[b.cand].transmission.clone(),
            });
        }
        for f in &out.ranked {
            let g = p.geometry(&f.x);
            let c = out.cands[f.cand].clone();
            all.push((top_of(&p, &g, &c, f.value), m, c, g));
        }
    }
    // best first; ties: fewer actuators, then the order found
    all.sort_by(|a, b| b.0.objective.total_cmp(&a.0.objective).then(a.1.cmp(&b.1)));
    if s.require.interference_free {
        all = interference_free(&p, all, opts.top.max(1));
    }
    let Some((best, _, cand, geom)) = all.first().cloned() else {
        return Err(Error::Usage(
            "--evaluations: the budget allowed no evaluation: give more".into(),
        ));
    };
    let certificate = certify(&p, &geom, &cand, opts.max_boxes, opts.rel_gap);
    let design_out = p.design_of(&geom, &cand.transmission);
    let pareto = (hi > lo).then(|| front(pareto));
    Ok(Synthesized {
        design: design_out,
        objective: best.objective,
        certificate,
        evaluations: used,
        candidates: ncand,
        pruned,
        top: all.into_iter().take(opts.top).map(|t| t.0).collect(),
        pareto,
    })
}

/// The designs (in order) whose cables touch nowhere on the finest sample, as many as `want`;
/// all of them when none is free (the best then comes back, uncertified for the constraint).
fn interference_free<T>(
    p: &Problem,
    all: Vec<(TopDesign, usize, T, eval::Geometry)>,
    want: usize,
) -> Vec<(TopDesign, usize, T, eval::Geometry)> {
    let [x, y, phi] = p.region;
    let (n, f) = search::LEVELS[2];
    let sample = Sample::grid(
        x,
        y,
        phi,
        n,
        if p.dof == 3 && phi[1] > phi[0] { f } else { 1 },
    );
    let free = |t: &(TopDesign, usize, T, eval::Geometry)| {
        let d = p.design_of(&t.3, &t.0.transmission);
        crate::interference::Interference::new(&d)
            .is_ok_and(|i| sample.poses.iter().all(|q| i.free_at(q[0], q[1], q[2])))
    };
    let mut kept = Vec::new();
    let mut rest = Vec::new();
    for t in all {
        if kept.len() < want && free(&t) {
            kept.push(t);
        } else {
            rest.push(t);
        }
    }
    if kept.is_empty() { rest } else { kept }
}

fn top_of(p: &Problem, g: &eval::Geometry, c: &eval::Cand, value: f64) -> TopDesign {
    TopDesign {
        transmission: c.transmission.clone(),
        anchors: g.anchors.clone(),
        platform: (p.dof == 3).then(|| g.platform.clone()),
        objective: value,
    }
}

/// The non-dominated points (sorted by actuators): a point stays when no point with at most
/// as many actuators has an objective at least as large.
fn front(mut pts: Vec<ParetoPoint>) -> Vec<ParetoPoint> {
    pts.sort_by_key(|p| p.actuators);
    let mut out: Vec<ParetoPoint> = Vec::new();
    for p in pts {
        if out.last().is_none_or(|l| p.objective > l.objective) {
            out.push(p);
        }
    }
    out
}

/// The objective of a design file's own anchors and C over the search's finest sample of
/// its `synthesis` region, and its certificate: what [`synthesize`] would say of the design
/// itself (for comparisons).
pub fn assess(design: &Design, opts: &Options) -> Result<(f64, Certificate)> {
    design.validate()?;
    let Some(s) = &design.synthesis else {
        return Err(Error::field(
            "synthesis",
            "is missing: add a synthesis section",
        ));
    };
    let mut p = Problem::new(design, s);
    p.spacing = 0.0; // the margin alone, whatever the anchors' spacing
    let c = eval::Cand::new(&p, design.transmission.clone());
    let g = eval::Geometry {
        anchors: design.cables.iter().map(|c| c.base).collect(),
        platform: design.cables.iter().map(|c| c.platform_point()).collect(),
    };
    let [x, y, phi] = p.region;
    let (n, f) = search::LEVELS[2];
    let nphi = if p.dof == 3 && phi[1] > phi[0] { f } else { 1 };
    let sample = Sample::grid(x, y, phi, n, nphi);
    let value = p.value(&g, &c, &sample);
    Ok((value, certify(&p, &g, &c, opts.max_boxes, opts.rel_gap)))
}
