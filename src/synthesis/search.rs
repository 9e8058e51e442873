//! The search: discrete over C, continuous over the anchors (and platform points).
//!
//! 1. The candidates: every C of [`crate::explore::Enumeration`] for k cables and each count
//!    of actuators (`"any"`, at most [`MAX_CANDIDATES`] of them, a seeded random subset
//!    beyond), the design's C (`"fixed"`) or the list given. [`super::prune::hopeless`]
//!    discards those that cannot meet the requirement at the region's centre.
//! 2. Screening (at most a quarter of the budget): each surviving C scored by the better of
//!    two random anchor sets (the design's own C also by its own anchors) on a coarse sample
//!    (4 x 4 positions, 3 orientations), then successive halving (the best quarter gets twice
//!    the anchor sets) until eight C remain.
//! 3. Racing with differential evolution (DE/rand-to-best/1/bin, F dithered in [0.5, 0.8],
//!    CR 0.9, restarts from random populations keeping the best when the population has
//!    collapsed or stalled): short runs on the eight and the design's own C, longer runs on
//!    the best four and the own C, then the best gets the rest; each run refines its sample
//!    (8 x 8, then 16 x 16 and 5 orientations) as it narrows. C are compared on the finest
//!    sample.
//!
//! The budget counts every evaluation of a design on a sample and is never exceeded.
//! Determinism: every random number is drawn on the calling thread in a fixed order; only
//! the evaluations of one generation run in parallel (natively, with rayon), and their
//! results are taken in index order, so the answer does not depend on the thread count.

use super::eval::{Cand, Geometry, Problem, Sample};
use super::prune::hopeless;
use super::rng::Rng;
use super::spec::{Synthesis, TransmissionChoice, TransmissionKind};
use crate::design::Design;
use crate::error::Result;
use crate::explore::{Enumeration, transmission_of};

/// Most candidate matrices per count of actuators.
pub const MAX_CANDIDATES: usize = 4096;

/// One design found: its C, its free coordinates and its objective on the finest sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Found {
    /// Index of the C among the candidates.
    pub cand: usize,
    /// The free coordinates.
    pub x: Vec<f64>,
    /// The objective on the sample it was last evaluated on.
    pub value: f64,
}

/// The levels of the region's sample: positions a side and orientations.
pub const LEVELS: [(usize, usize); 3] = [(4, 3), (8, 3), (16, 5)];

/// What the search hands back.
#[derive(Debug, Clone)]
pub struct SearchOutcome {
    /// The candidates (compiled C).
    pub cands: Vec<Cand>,
    /// The candidates discarded by the necessary conditions.
    pub pruned: usize,
    /// The best design per C searched, best first, values on the finest sample.
    pub ranked: Vec<Found>,
    /// Evaluations spent.
    pub evaluations: u64,
}

/// Progress reports: evaluations so far, the best objective so far, and the design it is of
/// (its C and free coordinates) when there is one.
pub type Progress<'a> = &'a mut dyn FnMut(u64, f64, Option<(&Cand, &[f64])>);

/// Evaluates `xs` with `cand` on `sample`, in parallel natively; results in index order.
fn evaluate_all(p: &Problem, cand: &Cand, sample: &Sample, xs: &[Vec<f64>]) -> Vec<f64> {
    let one = |x: &Vec<f64>| p.value(&p.geometry(x), cand, sample);
    #[cfg(not(target_arch = "wasm32"))]
    {
        use rayon::prelude::*;
        xs.par_iter().map(one).collect()
    }
    #[cfg(target_arch = "wasm32")]
    {
        xs.iter().map(one).collect()
    }
}

/// The budget: evaluations used and allowed.
struct Budget {
    used: u64,
    total: u64,
}

impl Budget {
    fn left(&self) -> u64 {
        self.total - self.used
    }
}

/// The candidates of the section's `transmission` and `actuators`.
pub fn candidates(design: &Design, s: &Synthesis, rng: &mut Rng) -> Result<Vec<Vec<Vec<u8>>>> {
    let k = design.cable_count();
    Ok(match &s.transmission {
        TransmissionChoice::Kind(TransmissionKind::Fixed) => vec![design.transmission.clone()],
        TransmissionChoice::List(l) => l.clone(),
        TransmissionChoice::Kind(TransmissionKind::Any) => {
            let [lo, hi] = s.actuator_range(design);
            let mut all = Vec::new();
            for m in lo..=hi {
                let e = Enumeration::new(k, m, false)?;
                if e.count() <= MAX_CANDIDATES as u64 {
                    all.extend(e.iter().map(|a| transmission_of(&a, m)));
                } else {
                    let mut seen = std::collections::BTreeSet::new();
                    while seen.len() < MAX_CANDIDATES {
                        let r = rng.next_u64() % e.count();
                        seen.insert(r);
                    }
                    all.extend(
                        seen.into_iter()
                            .filter_map(|r| e.unrank(r))
                            .map(|a| transmission_of(&a, m)),
                    );
                }
            }
            all
        }
    })
}

/// A random point of the search space.
fn random_point(p: &Problem, rng: &mut Rng) -> Vec<f64> {
    p.lo.iter()
        .zip(&p.hi)
        .map(|(&l, &h)| rng.uniform(l, h))
        .collect()
}

/// Screening: the best of a few random anchor sets for each C, on the coarse sample.
#[allow(clippy::too_many_arguments)]
fn screen(
    p: &Problem,
    cands: &[Cand],
    alive: &[usize],
    per: usize,
    sample: &Sample,
    rng: &mut Rng,
    budget: &mut Budget,
    (stop, with_start): (u64, bool),
) -> Vec<Found> {
    let mut out = Vec::new();
    for (n, &ci) in alive.iter().enumerate() {
        let mut xs: Vec<Vec<f64>> = (0..per.max(1)).map(|_| random_point(p, rng)).collect();
        if (n == 0 && with_start) || p.free.is_empty() {
            xs[0] = p.start();
        }
        if p.free.is_empty() {
            xs.truncate(1);
        }
        let take = (xs.len() as u64).min(stop.saturating_sub(budget.used)) as usize;
        if take == 0 {
            break;
        }
        xs.truncate(take);
        let v = evaluate_all(p, &cands[ci], sample, &xs);
        budget.used += take as u64;
        let (bi, bv) = v
            .iter()
            .enumerate()
            .fold((0, f64::NEG_INFINITY), |(bi, bv), (i, &x)| {
                if x > bv { (i, x) } else { (bi, bv) }
            });
        out.push(Found {
            cand: ci,
            x: xs[bi].clone(),
            value: bv,
        });
    }
    out
}

/// Differential evolution on one C from `seeds`, spending at most `allow` evaluations.
#[allow(clippy::too_many_arguments)]
fn evolve(
    p: &Problem,
    cand: &Cand,
    ci: usize,
    seeds: &[Vec<f64>],
    samples: &[Sample],
    allow: u64,
    rng: &mut Rng,
    budget: &mut Budget,
    progress: &mut Option<Progress<'_>>,
) -> Found {
    let d = p.free.len();
    let np = (4 + 2 * d).clamp(10, 40);
    let stop = budget.used + allow.min(budget.left());
    let mut level = 0usize;
    let spend = |n: usize, budget: &Budget| (n as u64).min(stop.saturating_sub(budget.used));
    // the first population: the seeds, then random points
    let mut pop: Vec<Vec<f64>> = seeds.iter().take(np).cloned().collect();
    while pop.len() < np {
        pop.push(random_point(p, rng));
    }
    let n0 = spend(np, budget) as usize;
    pop.truncate(n0.max(1));
    if n0 == 0 {
        return Found {
            cand: ci,
            x: pop.swap_remove(0),
            value: f64::NEG_INFINITY,
        };
    }
    let mut val = evaluate_all(p, cand, &samples[level], &pop);
    budget.used += pop.len() as u64;
    let best_of = |val: &[f64]| {
        (0..val.len())
            .reduce(|a, b| if val[b] > val[a] { b } else { a })
            .unwrap_or(0)
    };
    let mut best = best_of(&val);
    let mut stall = 0usize;
    let level_at = |used: u64, start: u64| -> usize {
        // refine at a third and at two thirds of this run's evaluations
        let span = (stop - start).max(1);
        ((3 * (used - start)) / span).min(2) as usize
    };
    let start = budget.used - pop.len() as u64;
    while d > 0 && pop.len() >= 4 {
        let want = level_at(budget.used, start).max(level);
        let spread = spread(p, &pop);
        let want = if spread < 1e-3 {
            want.max(level + 1).min(2)
        } else {
            want
        };
        if want != level {
            let n = spend(pop.len(), budget) as usize;
            if n < pop.len() {
                break;
            }
            level = want;
            val = evaluate_all(p, cand, &samples[level], &pop);
            budget.used += n as u64;
            best = best_of(&val);
        }
        if spread < 1e-6 || stall > 40 {
            // restart around nothing: random points, the best kept
            for (i, x) in pop.iter_mut().enumerate() {
                if i != best {
                    *x = random_point(p, rng);
                }
            }
            let others: Vec<usize> = (0..pop.len()).filter(|&i| i != best).collect();
            let xs: Vec<Vec<f64>> = others.iter().map(|&i| pop[i].clone()).collect();
            let n = spend(xs.len(), budget) as usize;
            if n < xs.len() {
                break;
            }
            let v = evaluate_all(p, cand, &samples[level], &xs);
            budget.used += n as u64;
            for (q, &i) in others.iter().enumerate() {
                val[i] = v[q];
            }
            best = best_of(&val);
            stall = 0;
        }
        let n = spend(pop.len(), budget) as usize;
        if n == 0 {
            break;
        }
        let f = 0.5 + 0.3 * rng.unit();
        let trials: Vec<Vec<f64>> = (0..n).map(|i| trial(p, &pop, i, best, f, rng)).collect();
        let tv = evaluate_all(p, cand, &samples[level], &trials);
        budget.used += n as u64;
        let before = val[best];
        for (i, (t, v)) in trials.into_iter().zip(tv).enumerate() {
            if v >= val[i] {
                pop[i] = t;
                val[i] = v;
            }
        }
        best = best_of(&val);
        stall = if val[best] > before { 0 } else { stall + 1 };
        if let Some(cb) = progress.as_mut() {
            cb(budget.used, val[best], Some((cand, &pop[best])));
        }
    }
    Found {
        cand: ci,
        x: pop[best].clone(),
        value: val[best],
    }
}

/// The largest spread of the population along a free coordinate, relative to its range.
fn spread(p: &Problem, pop: &[Vec<f64>]) -> f64 {
    (0..p.free.len())
        .map(|q| {
            let (lo, hi) = pop
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                    (a.min(x[q]), b.max(x[q]))
                });
            (hi - lo) / (p.hi[q] - p.lo[q])
        })
        .fold(0.0, f64::max)
}

/// The DE/rand-to-best/1/bin trial vector of member `i`.
fn trial(p: &Problem, pop: &[Vec<f64>], i: usize, best: usize, f: f64, rng: &mut Rng) -> Vec<f64> {
    let n = pop.len();
    let mut pick = |avoid: &[usize]| loop {
        let r = rng.below(n);
        if !avoid.contains(&r) {
            return r;
        }
    };
    let r1 = pick(&[i]);
    let r2 = pick(&[i, r1]);
    let r3 = pick(&[i, r1, r2]);
    let d = p.free.len();
    let forced = rng.below(d);
    (0..d)
        .map(|q| {
            let keep = q != forced && rng.unit() >= 0.9;
            if keep {
                return pop[i][q];
            }
            let v = pop[r1][q] + f * (pop[best][q] - pop[r1][q]) + f * (pop[r2][q] - pop[r3][q]);
            let (lo, hi) = (p.lo[q], p.hi[q]);
            if v < lo {
                0.5 * (lo + pop[i][q])
            } else if v > hi {
                0.5 * (hi + pop[i][q])
            } else {
                v
            }
        })
        .collect()
}

/// Screening: a quarter of the budget; every C (a seeded subset when there are more C than
/// evaluations) scored by two anchor sets (the design's own C first, with its own anchors),
/// then successive halving: the best quarter gets twice the anchor sets, until eight remain.
/// The screened (best first) and the remaining pool.
fn screening(
    p: &Problem,
    cands: &[Cand],
    alive: &[usize],
    sample: &Sample,
    rng: &mut Rng,
    budget: &mut Budget,
) -> (Vec<Found>, Vec<Found>) {
    let evaluations = budget.total;
    // screening: a quarter of the budget, at most 8 anchor sets per C, at least one
    let quarter = (evaluations / 4).max(1);
    let per = (quarter / alive.len() as u64).clamp(1, 8) as usize;
    let mut order = alive.to_vec();
    if (alive.len() as u64) > quarter {
        // more C than a quarter of the budget: a seeded random subset (own C kept first)
        for i in (2..order.len()).rev() {
            let j = 1 + rng.below(i);
            order.swap(i, j);
        }
        order.truncate(quarter as usize);
    }
    let stop = quarter.min(budget.total);
    let mut screened = screen(
        p,
        cands,
        &order,
        per.min(2),
        sample,
        rng,
        budget,
        (stop, true),
    );
    sort_found(&mut screened);
    // successive halving: the best quarter gets twice the anchor sets, until eight remain
    let mut per_round = 2 * per.min(2);
    let mut pool = screened.clone();
    while pool.len() > 8 && budget.used < stop && !p.free.is_empty() {
        pool.truncate((pool.len() / 4).max(8));
        let ids: Vec<usize> = pool.iter().map(|f| f.cand).collect();
        let more = screen(
            p,
            cands,
            &ids,
            per_round,
            sample,
            rng,
            budget,
            (stop, false),
        );
        for (f, g) in pool.iter_mut().zip(more) {
            if g.value > f.value {
                *f = g;
            }
        }
        sort_found(&mut pool);
        per_round *= 2;
    }
    (screened, pool)
}

/// The candidates compiled, those the necessary conditions keep (all when none is kept; the
/// design's own C first, so that its own anchors are screened with it) and how many were
/// discarded.
fn prepare(p: &Problem, s: &Synthesis, rng: &mut Rng) -> Result<(Vec<Cand>, Vec<usize>, usize)> {
    let matrices = candidates(&p.design, s, rng)?;
    let cands: Vec<Cand> = matrices.into_iter().map(|c| Cand::new(p, c)).collect();
    let mut alive: Vec<usize> = (0..cands.len())
        .filter(|&i| !hopeless(p, &cands[i]))
        .collect();
    let pruned = cands.len() - alive.len();
    if alive.is_empty() {
        alive = (0..cands.len()).collect();
    }
    if let Some(own) = alive
        .iter()
        .position(|&i| cands[i].transmission == p.design.transmission)
    {
        alive[..=own].rotate_right(1);
    }
    Ok((cands, alive, pruned))
}

/// The whole search (see the module docs).
pub fn search(
    p: &Problem,
    s: &Synthesis,
    evaluations: u64,
    seed: u64,
    mut progress: Option<Progress<'_>>,
) -> Result<SearchOutcome> {
    let mut rng = Rng::new(seed);
    let (cands, alive, pruned) = prepare(p, s, &mut rng)?;
    let [x, y, phi] = p.region;
    let nphi = |n: usize| if p.dof == 3 && phi[1] > phi[0] { n } else { 1 };
    let samples: Vec<Sample> = LEVELS
        .iter()
        .map(|&(n, f)| Sample::grid(x, y, phi, n, nphi(f)))
        .collect();
    let mut budget = Budget {
        used: 0,
        total: evaluations,
    };
    let (screened, pool) = screening(p, &cands, &alive, &samples[0], &mut rng, &mut budget);
    if let Some(cb) = progress.as_mut() {
        let first = pool.first();
        cb(
            budget.used,
            first.map_or(f64::NEG_INFINITY, |f| f.value),
            first.map(|f| (&cands[f.cand], &f.x[..])),
        );
    }
    // racing with DE: short runs on the screening's best (eight) and the design's own C, a
    // third of what is left; longer runs on the best 4 of them, another third; the best gets
    // the rest
    let mut chosen: Vec<Found> = pool.iter().take(16).cloned().collect();
    let own = screened
        .iter()
        .find(|f| cands[f.cand].transmission == p.design.transmission);
    if let Some(o) = own
        && !chosen.iter().any(|f| f.cand == o.cand)
    {
        chosen.push(o.clone());
    }
    let mut results = chosen.clone();
    if !p.free.is_empty() {
        let third = budget.left() / 3;
        results = race(
            p,
            &cands,
            &chosen,
            &samples,
            third,
            &mut rng,
            &mut budget,
            &mut progress,
        );
        rank_on(p, &cands, &mut results, &samples[2], &mut budget);
        let mut keep: Vec<Found> = results.iter().take(4).cloned().collect();
        if let Some(o) = own
            && !keep.iter().any(|f| f.cand == o.cand)
            && let Some(r) = results.iter().find(|f| f.cand == o.cand)
        {
            keep.push(r.clone());
        }
        let second = race(
            p,
            &cands,
            &keep,
            &samples,
            third,
            &mut rng,
            &mut budget,
            &mut progress,
        );
        merge_better(&mut results, second, p, &cands, &samples[2], &mut budget);
        if let Some(top) = results.first().cloned() {
            let allow = budget.left().saturating_sub(screened.len().min(16) as u64);
            let last = race(
                p,
                &cands,
                &[top],
                &samples,
                allow,
                &mut rng,
                &mut budget,
                &mut progress,
            );
            merge_better(&mut results, last, p, &cands, &samples[2], &mut budget);
        }
    } else {
        rank_on(p, &cands, &mut results, &samples[2], &mut budget);
    }
    // the rest of the screened C, on the finest sample, while the budget lasts
    let mut rest: Vec<Found> = screened
        .into_iter()
        .filter(|f| !results.iter().any(|c| c.cand == f.cand))
        .take(budget.left() as usize)
        .collect();
    rank_on(p, &cands, &mut rest, &samples[2], &mut budget);
    results.extend(rest);
    results.sort_by(|a, b| b.value.total_cmp(&a.value).then(a.cand.cmp(&b.cand)));
    Ok(SearchOutcome {
        cands,
        pruned,
        ranked: results,
        evaluations: budget.used,
    })
}

/// DE runs on each of `list` (seeded with its point), `allow` evaluations among them.
#[allow(clippy::too_many_arguments)]
fn race(
    p: &Problem,
    cands: &[Cand],
    list: &[Found],
    samples: &[Sample],
    allow: u64,
    rng: &mut Rng,
    budget: &mut Budget,
    progress: &mut Option<Progress<'_>>,
) -> Vec<Found> {
    let share = allow / list.len().max(1) as u64;
    list.iter()
        .map(|f| {
            let r = evolve(
                p,
                &cands[f.cand],
                f.cand,
                std::slice::from_ref(&f.x),
                samples,
                share,
                rng,
                budget,
                progress,
            );
            // a run the budget starved keeps the point it started from
            if r.value > f64::NEG_INFINITY {
                r
            } else {
                f.clone()
            }
        })
        .collect()
}

/// Ranks `new` on the finest sample and puts each in `list` in place of the entry of its C
/// when better there; `list` is sorted again.
fn merge_better(
    list: &mut Vec<Found>,
    mut new: Vec<Found>,
    p: &Problem,
    cands: &[Cand],
    sample: &Sample,
    budget: &mut Budget,
) {
    rank_on(p, cands, &mut new, sample, budget);
    for n in new {
        match list.iter_mut().find(|f| f.cand == n.cand) {
            Some(f) if n.value > f.value => *f = n,
            Some(_) => {}
            None => list.push(n),
        }
    }
    sort_found(list);
}

/// Best first; ties by candidate.
fn sort_found(list: &mut [Found]) {
    list.sort_by(|a, b| b.value.total_cmp(&a.value).then(a.cand.cmp(&b.cand)));
}

/// Re-evaluates `list` on `sample` (as far as the budget goes; the rest keep the value of
/// their last sample) and sorts it, best first.
fn rank_on(p: &Problem, cands: &[Cand], list: &mut [Found], sample: &Sample, budget: &mut Budget) {
    let n = (list.len() as u64).min(budget.left()) as usize;
    let values: Vec<f64> = {
        let one = |f: &Found| p.value(&p.geometry(&f.x), &cands[f.cand], sample);
        #[cfg(not(target_arch = "wasm32"))]
        {
            use rayon::prelude::*;
            list[..n].par_iter().map(one).collect()
        }
        #[cfg(target_arch = "wasm32")]
        {
            list[..n].iter().map(one).collect()
        }
    };
    budget.used += n as u64;
    for (f, v) in list.iter_mut().zip(values) {
        f.value = v;
    }
    list.sort_by(|a, b| b.value.total_cmp(&a.value).then(a.cand.cmp(&b.cand)));
}

/// The geometry of a found design.
pub fn geometry_of(p: &Problem, f: &Found) -> Geometry {
    p.geometry(&f.x)
}

/// Plain random search, the baseline of `cdpr bench`: `evaluations` designs, each a C drawn
/// uniformly from the candidates and anchors uniformly in their boxes, evaluated on the
/// finest sample; the best (the first of equals). Deterministic for a seed, in parallel
/// natively in blocks whose draws are made first.
pub fn random_search(
    p: &Problem,
    s: &Synthesis,
    evaluations: u64,
    seed: u64,
) -> Result<(Vec<Cand>, Found)> {
    let mut rng = Rng::new(seed);
    let cands: Vec<Cand> = candidates(&p.design, s, &mut rng)?
        .into_iter()
        .map(|c| Cand::new(p, c))
        .collect();
    let [x, y, phi] = p.region;
    let (n, f) = LEVELS[2];
    let sample = Sample::grid(
        x,
        y,
        phi,
        n,
        if p.dof == 3 && phi[1] > phi[0] { f } else { 1 },
    );
    let mut best = Found {
        cand: 0,
        x: random_point(p, &mut rng),
        value: f64::NEG_INFINITY,
    };
    let mut done = 0u64;
    while done < evaluations {
        let block = (evaluations - done).min(4096) as usize;
        let draws: Vec<(usize, Vec<f64>)> = (0..block)
            .map(|_| (rng.below(cands.len()), random_point(p, &mut rng)))
            .collect();
        let one = |(c, x): &(usize, Vec<f64>)| p.value(&p.geometry(x), &cands[*c], &sample);
        #[cfg(not(target_arch = "wasm32"))]
        let values: Vec<f64> = {
            use rayon::prelude::*;
            draws.par_iter().map(one).collect()
        };
        #[cfg(target_arch = "wasm32")]
        let values: Vec<f64> = draws.iter().map(one).collect();
        for ((c, x), v) in draws.into_iter().zip(values) {
            if v > best.value {
                best = Found {
                    cand: c,
                    x,
                    value: v,
                };
            }
        }
        done += block as u64;
    }
    Ok((cands, best))
}
