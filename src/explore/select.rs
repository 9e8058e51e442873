//! Choosing among evaluated candidates: the output types ([`Candidate`], [`Global`]), the
//! indices by name ([`Index`]), ranking ([`Rank`]), lower bounds ([`Filter`]), the Pareto
//! front ([`pareto`]), one candidate per physical design ([`distinct`]), merging shards
//! ([`merge_parts`]), and the one pipeline that combines them ([`Selection`]), which
//! `cdpr explore`, `cdpr merge` and the page's Explore panel call.

use crate::design::Design;
use crate::error::{Error, Result};
use crate::grid::GlobalIndices;
use serde::{Deserialize, Serialize};

/// The global indices of a candidate: the part of [`GlobalIndices`] the explorer keeps for
/// each candidate (`Global::from`), and its JSON in `cdpr explore`, `cdpr merge` and the
/// page's worker chunks.
///
/// `wfw` and `capacity` are the force analysis's (issue 9), `None` for a design without a
/// `forces` section, and then left out of the JSON (which reads as before); with forces both
/// are written, `capacity` `null` when no pose is wrench-feasible.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
pub struct Global {
    /// GDI (eq. 12); null when no pose of the averaging set has it.
    pub gdi: Option<f64>,
    /// GSI (eq. 16).
    pub gsi: Option<f64>,
    /// GSM, N/m.
    pub gsm: Option<f64>,
    /// WCW ratio.
    pub wcw: f64,
    /// WFW ratio: wrench-feasible poses over grid poses; `None` without a `forces` section.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wfw: Option<f64>,
    /// Mean capacity margin over the wrench-feasible poses, N; `None` without a `forces`
    /// section or without a wrench-feasible pose.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub capacity: Option<f64>,
}

impl Global {
    /// The same with the force analysis's global indices: the WFW ratio and the mean capacity
    /// margin (N, `None` when no pose is wrench-feasible).
    pub fn with_forces(self, wfw: f64, capacity: Option<f64>) -> Global {
        Global {
            wfw: Some(wfw),
            capacity,
            ..self
        }
    }
}

impl From<&GlobalIndices> for Global {
    fn from(g: &GlobalIndices) -> Self {
        Global {
            gdi: g.gdi,
            gsi: g.gsi,
            gsm: g.gsm,
            wcw: g.wcw,
            wfw: g.wfw,
            capacity: g.capacity,
        }
    }
}

impl Serialize for Global {
    /// `{gdi, gsi, gsm, wcw}` (`null` where undefined), then with forces `wfw` and `capacity`.
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut m = s.serialize_struct("Global", if self.wfw.is_some() { 6 } else { 4 })?;
        m.serialize_field("gdi", &self.gdi)?;
        m.serialize_field("gsi", &self.gsi)?;
        m.serialize_field("gsm", &self.gsm)?;
        m.serialize_field("wcw", &self.wcw)?;
        if let Some(wfw) = self.wfw {
            m.serialize_field("wfw", &wfw)?;
            m.serialize_field("capacity", &self.capacity)?;
        }
        m.end()
    }
}

/// One evaluated candidate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Candidate {
    /// Its place in the enumeration (so that shards merge).
    pub index: u64,
    /// C, m x k, rows in canonical order; a left-out cable has a zero column.
    pub transmission: Vec<Vec<u8>>,
    /// Its global indices.
    pub global: Global,
}

/// The global indices, by name: the paper's four, then the force analysis's two.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Index {
    /// GDI
    Gdi,
    /// GSI
    Gsi,
    /// GSM
    Gsm,
    /// WCW ratio
    Wcw,
    /// WFW ratio (forces)
    Wfw,
    /// Mean capacity margin, N (forces)
    Capacity,
}

impl Index {
    /// All of them: the paper's four in its order, then WFW and capacity.
    pub const ALL: [Index; 6] = [
        Index::Gdi,
        Index::Gsi,
        Index::Gsm,
        Index::Wcw,
        Index::Wfw,
        Index::Capacity,
    ];

    /// The name used on the command line and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            Index::Gdi => "gdi",
            Index::Gsi => "gsi",
            Index::Gsm => "gsm",
            Index::Wcw => "wcw",
            Index::Wfw => "wfw",
            Index::Capacity => "capacity",
        }
    }

    /// The index named `s` (case-insensitive).
    pub fn parse(s: &str) -> Option<Index> {
        Index::ALL
            .into_iter()
            .find(|i| i.name().eq_ignore_ascii_case(s.trim()))
    }

    /// Its value for a candidate; `None` where undefined.
    pub fn of(self, g: &Global) -> Option<f64> {
        match self {
            Index::Gdi => g.gdi,
            Index::Gsi => g.gsi,
            Index::Gsm => g.gsm,
            Index::Wcw => Some(g.wcw),
            Index::Wfw => g.wfw,
            Index::Capacity => g.capacity,
        }
    }

    /// Whether it is one of the force analysis's (defined only for a design with `forces`).
    pub fn needs_forces(self) -> bool {
        matches!(self, Index::Wfw | Index::Capacity)
    }
}

/// What "best" means: a weighted sum of the global indices (GSM in N/m and capacity in N as
/// they are, the others in [0, 1]). A candidate with an undefined weighted index ranks last.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rank {
    /// Weights of GDI, GSI, GSM, WCW, WFW, capacity (the order of [`Index::ALL`]).
    pub weights: [f64; 6],
}

impl Rank {
    /// Rank by one index.
    pub fn by(index: Index) -> Rank {
        let mut weights = [0.0; 6];
        weights[index as usize] = 1.0;
        Rank { weights }
    }

    /// Parses `gdi`, `gdi+wcw` or `gdi=1,wcw=0.5` (weights default to 1).
    pub fn parse(s: &str) -> Result<Rank> {
        let bad = |what: String| {
            Error::Usage(format!(
                "{what}: give gdi, gsi, gsm, wcw, wfw or capacity, or weights such as \
                 gdi=1,wcw=0.5"
            ))
        };
        let mut weights = [0.0; 6];
        let mut any = false;
        for term in s.split([',', '+']) {
            let (name, w) = match term.split_once('=') {
                Some((n, w)) => (
                    n,
                    w.trim()
                        .parse::<f64>()
                        .map_err(|_| bad(format!("'{}' is not a weight", w.trim())))?,
                ),
                None => (term, 1.0),
            };
            let index = Index::parse(name)
                .ok_or_else(|| bad(format!("'{}' is not an index", name.trim())))?;
            if !w.is_finite() || w.abs() > 1.0e6 {
                return Err(bad(format!("weight {w} of {} is not usable", index.name())));
            }
            weights[index as usize] += w;
            any = true;
        }
        if !any || weights.iter().all(|&w| w == 0.0) {
            return Err(bad("no index given".into()));
        }
        Ok(Rank { weights })
    }

    /// The score of a candidate (higher is better); `None` if a weighted index is undefined.
    pub fn score(&self, g: &Global) -> Option<f64> {
        let mut s = 0.0;
        for (i, w) in Index::ALL.iter().zip(self.weights) {
            if w != 0.0 {
                s += w * i.of(g)?;
            }
        }
        Some(s)
    }

    /// The order of two candidates: the better first; ties (and undefined scores, which come
    /// last) by index.
    pub fn compare(&self, a: &Candidate, b: &Candidate) -> std::cmp::Ordering {
        let (sa, sb) = (self.score(&a.global), self.score(&b.global));
        match (sa, sb) {
            (Some(x), Some(y)) => y.total_cmp(&x),
            (Some(_), None) => std::cmp::Ordering::Less,
            (None, Some(_)) => std::cmp::Ordering::Greater,
            (None, None) => std::cmp::Ordering::Equal,
        }
        .then(a.index.cmp(&b.index))
    }

    /// Sorts best first, as [`Rank::compare`].
    pub fn sort(&self, candidates: &mut [Candidate]) {
        candidates.sort_by(|a, b| self.compare(a, b));
    }
}

impl Default for Rank {
    fn default() -> Self {
        Rank::by(Index::Gdi)
    }
}

/// Lower bounds on the global indices; a candidate passes if every bound given holds (an
/// undefined index fails its bound).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Filter {
    /// Minimum GDI, GSI, GSM, WCW, WFW, capacity (the order of [`Index::ALL`]).
    pub min: [Option<f64>; 6],
}

impl Filter {
    /// The filter with the one bound `index >= min`.
    pub fn at_least(index: Index, min: f64) -> Filter {
        let mut f = Filter::default();
        f.min[index as usize] = Some(min);
        f
    }

    /// Whether a candidate passes.
    pub fn accepts(&self, g: &Global) -> bool {
        Index::ALL
            .iter()
            .zip(self.min)
            .all(|(i, min)| min.is_none_or(|m| i.of(g).is_some_and(|v| v >= m)))
    }
}

/// The Pareto front of points, both coordinates maximised: the positions of the points that no
/// other point is at least as good as in both and better in one. NaN points are never on it.
pub fn pareto_front(points: &[(f64, f64)]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..points.len())
        .filter(|&i| !points[i].0.is_nan() && !points[i].1.is_nan())
        .collect();
    // by x descending, then y descending: a point is on the front iff its y beats every y
    // before it
    order.sort_by(|&a, &b| {
        points[b]
            .0
            .total_cmp(&points[a].0)
            .then(points[b].1.total_cmp(&points[a].1))
    });
    let mut front = Vec::new();
    let mut best_y = f64::NEG_INFINITY;
    let mut last: Option<(f64, f64)> = None;
    for i in order {
        let p = points[i];
        if p.1 > best_y {
            front.push(i);
            best_y = p.1;
        } else if last == Some(p) {
            // an exact duplicate of a front point is on the front too
            front.push(i);
        }
        if front.last() == Some(&i) {
            last = Some(p);
        }
    }
    front.sort_unstable();
    front
}

/// The positions in `candidates` of the Pareto front of indices `x` and `y` (both maximised);
/// candidates with either undefined are left out.
pub fn pareto(candidates: &[Candidate], x: Index, y: Index) -> Vec<usize> {
    let points: Vec<(f64, f64)> = candidates
        .iter()
        .map(|c| {
            (
                x.of(&c.global).unwrap_or(f64::NAN),
                y.of(&c.global).unwrap_or(f64::NAN),
            )
        })
        .collect();
    pareto_front(&points)
}

/// Cable j -> its leg: cables with the same base anchor and platform point (a parallelogram
/// pair, eq. 19) share a leg and are interchangeable.
pub fn legs_of(design: &Design) -> Vec<usize> {
    let mut firsts: Vec<usize> = Vec::new();
    let mut out = Vec::with_capacity(design.cables.len());
    for (j, c) in design.cables.iter().enumerate() {
        let key = (c.base, c.platform_point());
        match firsts.iter().position(|&f| {
            let d = &design.cables[f];
            (d.base, d.platform_point()) == key
        }) {
            Some(g) => out.push(g),
            None => {
                firsts.push(j);
                out.push(firsts.len() - 1);
            }
        }
    }
    out
}

/// What a candidate is physically: for each actuator the sorted legs it drives (with
/// repetition), the actuators sorted. Candidates that differ only by swapping interchangeable
/// cables have the same key, the same A up to the order of its columns, and so the same
/// indices (to rounding).
pub fn physical_key(transmission: &[Vec<u8>], cable_leg: &[usize]) -> Vec<Vec<usize>> {
    let mut key: Vec<Vec<usize>> = transmission
        .iter()
        .map(|row| {
            let mut legs: Vec<usize> = row
                .iter()
                .zip(cable_leg)
                .filter(|&(&c, _)| c != 0)
                .map(|(_, &g)| g)
                .collect();
            legs.sort_unstable();
            legs
        })
        .collect();
    key.sort();
    key
}

/// Keeps one candidate of each physically distinct design (see [`physical_key`]): the one
/// with the lowest index. The order of the others is kept.
pub fn distinct(candidates: Vec<Candidate>, cable_leg: &[usize]) -> Vec<Candidate> {
    let mut best: std::collections::HashMap<Vec<Vec<usize>>, u64> =
        std::collections::HashMap::new();
    for c in &candidates {
        let e = best
            .entry(physical_key(&c.transmission, cable_leg))
            .or_insert(c.index);
        *e = (*e).min(c.index);
    }
    candidates
        .into_iter()
        .filter(|c| best.get(&physical_key(&c.transmission, cable_leg)) == Some(&c.index))
        .collect()
}

/// Merges the outputs of several shards (or runs) into one list in index order: candidates
/// with the same index count once (they must agree). An error if two parts disagree on a
/// candidate or on the shape of C.
pub fn merge_parts(parts: Vec<Vec<Candidate>>) -> Result<Vec<Candidate>> {
    let mut all: Vec<Candidate> = parts.into_iter().flatten().collect();
    let shape = |c: &Candidate| {
        (
            c.transmission.len(),
            c.transmission.first().map_or(0, Vec::len),
        )
    };
    if let Some(first) = all.first() {
        let s0 = shape(first);
        if let Some(c) = all.iter().find(|c| shape(c) != s0) {
            return Err(Error::Usage(format!(
                "merge: candidate {} has a {} x {} C but others are {} x {}: merge only parts of \
                 the same run",
                c.index,
                shape(c).0,
                shape(c).1,
                s0.0,
                s0.1
            )));
        }
    }
    all.sort_by_key(|c| c.index);
    let mut out: Vec<Candidate> = Vec::with_capacity(all.len());
    for c in all {
        if let Some(last) = out.last()
            && last.index == c.index
        {
            if last.transmission != c.transmission {
                return Err(Error::Usage(format!(
                    "merge: candidate {} appears with two different C: merge only parts of the \
                     same run",
                    c.index
                )));
            }
            continue;
        }
        out.push(c);
    }
    Ok(out)
}

/// [`merge_parts`], then [`select`].
pub fn merge(
    parts: Vec<Vec<Candidate>>,
    rank: &Rank,
    filter: &Filter,
    top: Option<usize>,
) -> Result<Vec<Candidate>> {
    Ok(select(merge_parts(parts)?, rank, filter, top))
}

/// Keeps the candidates that pass `filter`, ranks them, and keeps the best `top` (all when
/// `None`): [`Selection::apply`] with only those three steps.
pub fn select(
    candidates: Vec<Candidate>,
    rank: &Rank,
    filter: &Filter,
    top: Option<usize>,
) -> Vec<Candidate> {
    let sel = Selection {
        rank: *rank,
        filter: *filter,
        top,
        ..Selection::default()
    };
    sel.apply(candidates, &[]).candidates
}

/// What the Pareto step of a [`Selection`] does with the front of two indices.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ParetoUse {
    /// Keep only the candidates on the front (`cdpr explore --pareto`).
    Keep,
    /// Keep every candidate and mark those on the front ([`Selected::on_front`]; the page).
    Mark,
}

/// The Pareto step of a [`Selection`]: the front of indices `x` and `y` (both maximised).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Pareto {
    /// The first index.
    pub x: Index,
    /// The second index.
    pub y: Index,
    /// Keep the front only, or mark it.
    pub use_: ParetoUse,
}

/// The one selection pipeline of `cdpr explore`, `cdpr merge` and the page. In this order:
///
/// 1. `distinct`: one candidate of each physically distinct design ([`distinct`]: the lowest
///    index of each [`physical_key`]);
/// 2. `filter`: the lower bounds ([`Filter::accepts`]);
/// 3. `pareto`: the front of two indices among what passed, kept or marked ([`Pareto`]);
/// 4. `rank`: best first ([`Rank::compare`], ties by index);
/// 5. `top`: the best `top` (all when `None`).
///
/// The default keeps everything and ranks by GDI.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Selection {
    /// The order, best first.
    pub rank: Rank,
    /// Lower bounds on the global indices.
    pub filter: Filter,
    /// Keep one candidate of each physically distinct design.
    pub distinct: bool,
    /// The Pareto front of two indices, kept or marked.
    pub pareto: Option<Pareto>,
    /// How many to keep after ranking (`None`: all).
    pub top: Option<usize>,
}

/// What a [`Selection`] keeps.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Selected {
    /// The candidates kept, best first, at most `top`.
    pub candidates: Vec<Candidate>,
    /// Parallel to `candidates`: on the Pareto front of the [`Selection`]'s two indices,
    /// taken over every candidate that passed steps 1-3 (all `false` without a Pareto step).
    pub on_front: Vec<bool>,
    /// How many candidates passed steps 1-3, before the cut to `top`.
    pub passed: usize,
}

impl Selection {
    /// Runs the pipeline on `candidates`; `cable_legs` ([`legs_of`] of the design explored, or
    /// [`crate::explore::Explorer::cable_legs`]) is only read by the `distinct` step.
    ///
    /// # Panics
    ///
    /// With `distinct`, if a candidate's C has more columns than `cable_legs` has entries.
    pub fn apply(&self, candidates: Vec<Candidate>, cable_legs: &[usize]) -> Selected {
        let mut all = if self.distinct {
            distinct(candidates, cable_legs)
        } else {
            candidates
        };
        all.retain(|c| self.filter.accepts(&c.global));
        let mut front = vec![false; all.len()];
        if let Some(p) = self.pareto {
            for i in pareto(&all, p.x, p.y) {
                front[i] = true;
            }
            if p.use_ == ParetoUse::Keep {
                let mut on = front.iter();
                all.retain(|_| on.next().copied().unwrap_or(false));
                front = vec![true; all.len()];
            }
        }
        let mut order: Vec<usize> = (0..all.len()).collect();
        order.sort_by(|&a, &b| self.rank.compare(&all[a], &all[b]));
        let passed = all.len();
        order.truncate(self.top.unwrap_or(usize::MAX));
        let on_front = order.iter().map(|&i| front[i]).collect();
        let mut slots: Vec<Option<Candidate>> = all.into_iter().map(Some).collect();
        let candidates = order.iter().filter_map(|&i| slots[i].take()).collect();
        Selected {
            candidates,
            on_front,
            passed,
        }
    }

    /// The indices the selection reads (ranks by with a non-zero weight, bounds, or takes the
    /// Pareto front of), in the order of [`Index::ALL`].
    pub fn indices_used(&self) -> Vec<Index> {
        Index::ALL
            .into_iter()
            .filter(|&i| {
                self.rank.weights[i as usize] != 0.0
                    || self.filter.min[i as usize].is_some()
                    || self.pareto.is_some_and(|p| p.x == i || p.y == i)
            })
            .collect()
    }

    /// [`merge_parts`], then [`Selection::apply`].
    pub fn merge(&self, parts: Vec<Vec<Candidate>>, cable_legs: &[usize]) -> Result<Selected> {
        Ok(self.apply(merge_parts(parts)?, cable_legs))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::explore::{Enumeration, transmission_of};

    fn cand(index: u64, gdi: Option<f64>, gsi: f64, wcw: f64, t: Vec<Vec<u8>>) -> Candidate {
        Candidate {
            index,
            transmission: t,
            global: Global {
                gdi,
                gsi: Some(gsi),
                gsm: Some(1.0),
                wcw,
                wfw: None,
                capacity: None,
            },
        }
    }

    fn indices(s: &Selected) -> Vec<u64> {
        s.candidates.iter().map(|c| c.index).collect()
    }

    /// Three cables, the first two on the same leg (legs [0, 0, 1]), two actuators: the three
    /// candidates are [0, 0, 1], [0, 1, 0] and [0, 1, 1], and the last two are the same
    /// physical design (one actuator drives leg 0, the other legs 0 and 1). With GDI 0.5,
    /// 0.7, 0.8 and WCW 0.9, 0.4, 0.9 and the bound WCW >= 0.5: `distinct` first drops
    /// candidate 2 (its twin 1 has the lower index), the filter then drops 1, leaving [0];
    /// without `distinct` the filter keeps 0 and 2, ranked by GDI as [2, 0].
    #[test]
    fn distinct_comes_before_the_filter() {
        let e = Enumeration::new(3, 2, false).unwrap();
        let g = [(0.5, 0.9), (0.7, 0.4), (0.8, 0.9)];
        let all: Vec<Candidate> = (0..3)
            .map(|i| {
                let a = e.unrank(i).unwrap();
                cand(
                    i,
                    Some(g[i as usize].0),
                    0.5,
                    g[i as usize].1,
                    transmission_of(&a, 2),
                )
            })
            .collect();
        assert_eq!(e.unrank(2).unwrap(), vec![0, 1, 1]);
        let legs = [0, 0, 1];
        let mut sel = Selection::default();
        sel.filter.min[Index::Wcw as usize] = Some(0.5);
        let plain = sel.apply(all.clone(), &legs);
        assert_eq!((indices(&plain), plain.passed), (vec![2, 0], 2));
        assert_eq!(plain.on_front, vec![false, false]);
        sel.distinct = true;
        let d = sel.apply(all, &legs);
        assert_eq!((indices(&d), d.passed), (vec![0], 1));
    }

    /// Six candidates with (GDI, GSI): 0 (0.9, 0.1), 1 (0.5, 0.5), 2 (0.4, 0.4) dominated by 1,
    /// 3 (0.1, 0.9), 4 (undefined, 0.95), 5 (0.5, 0.5) a duplicate of 1. The front of GDI and
    /// GSI is {0, 1, 3, 5} (4 has GDI undefined; an exact duplicate of a front point is on the
    /// front). Ranked by GSI: 4, 3, then the tie 1, 5 by index, 2, 0.
    fn six() -> Vec<Candidate> {
        [
            (Some(0.9), 0.1),
            (Some(0.5), 0.5),
            (Some(0.4), 0.4),
            (Some(0.1), 0.9),
            (None, 0.95),
            (Some(0.5), 0.5),
        ]
        .into_iter()
        .enumerate()
        .map(|(i, (gdi, gsi))| cand(i as u64, gdi, gsi, 1.0, vec![vec![1]]))
        .collect()
    }

    #[test]
    fn pareto_marks_or_keeps_then_rank_and_top() {
        let mut sel = Selection {
            rank: Rank::by(Index::Gsi),
            pareto: Some(Pareto {
                x: Index::Gdi,
                y: Index::Gsi,
                use_: ParetoUse::Mark,
            }),
            top: Some(3),
            ..Selection::default()
        };
        let marked = sel.apply(six(), &[]);
        assert_eq!(indices(&marked), vec![4, 3, 1]);
        assert_eq!(marked.on_front, vec![false, true, true]);
        assert_eq!(marked.passed, 6);
        sel.top = None;
        let marked = sel.apply(six(), &[]);
        assert_eq!(indices(&marked), vec![4, 3, 1, 5, 2, 0]);
        assert_eq!(marked.on_front, vec![false, true, true, true, false, true]);
        sel.pareto = sel.pareto.map(|p| Pareto {
            use_: ParetoUse::Keep,
            ..p
        });
        let kept = sel.apply(six(), &[]);
        assert_eq!((indices(&kept), kept.passed), (vec![3, 1, 5, 0], 4));
        assert_eq!(kept.on_front, vec![true; 4]);
        // by GDI the undefined one comes last
        sel.rank = Rank::by(Index::Gdi);
        sel.pareto = None;
        assert_eq!(indices(&sel.apply(six(), &[])), vec![0, 1, 5, 2, 3, 4]);
    }

    /// `select` and `merge` are the pipeline's filter, rank and top; a merge counts a
    /// candidate present in two parts once and refuses two different C under one index.
    #[test]
    fn select_and_merge_are_the_pipeline() {
        let f = Filter {
            min: [Some(0.3), None, None, None, None, None],
        };
        let got: Vec<u64> = select(six(), &Rank::by(Index::Gsi), &f, Some(2))
            .iter()
            .map(|c| c.index)
            .collect();
        // GDI >= 0.3 keeps 0, 1, 2, 5; by GSI: 1, 5, 2, 0
        assert_eq!(got, vec![1, 5]);
        let all = six();
        let parts = vec![all[..4].to_vec(), all[2..].to_vec()];
        let sel = Selection {
            filter: f,
            ..Selection::default()
        };
        let merged = sel.merge(parts.clone(), &[]).unwrap();
        assert_eq!(indices(&merged), vec![0, 1, 5, 2]);
        assert_eq!(
            merge(parts, &Rank::default(), &f, None).unwrap(),
            merged.candidates
        );
        let mut other = all[1].clone();
        other.transmission = vec![vec![0]];
        let e = merge_parts(vec![all.clone(), vec![other]]).unwrap_err();
        assert!(
            e.to_string()
                .contains("candidate 1 appears with two different C"),
            "{e}"
        );
    }

    /// Five candidates of a design with forces, (WCW, WFW, capacity): 0 (1.0, 0.2, 3.0),
    /// 1 (0.9, 0.6, 1.0), 2 (0.8, 0.6, 2.0), 3 (0.7, 0.0, none: no feasible pose),
    /// 4 (0.5, 0.9, 0.5), and one of a design without forces, 5 (1.0, none, none).
    fn with_forces() -> Vec<Candidate> {
        [
            (1.0, Some(0.2), Some(3.0)),
            (0.9, Some(0.6), Some(1.0)),
            (0.8, Some(0.6), Some(2.0)),
            (0.7, Some(0.0), None),
            (0.5, Some(0.9), Some(0.5)),
            (1.0, None, None),
        ]
        .into_iter()
        .enumerate()
        .map(|(i, (wcw, wfw, capacity))| {
            let mut c = cand(i as u64, Some(0.5), 0.5, wcw, vec![vec![1]]);
            if let Some(w) = wfw {
                c.global = c.global.with_forces(w, capacity);
            }
            c
        })
        .collect()
    }

    #[test]
    fn rank_and_filter_by_wfw_and_capacity() {
        let all = with_forces();
        assert_eq!(all[3].global.wfw, Some(0.0));
        assert_eq!(all[3].global.capacity, None);
        let run = |sel: Selection| indices(&sel.apply(with_forces(), &[]));
        let by = |i: Index| Selection {
            rank: Rank::by(i),
            ..Selection::default()
        };
        // WFW: 4, then the tie 1, 2 by index, 0, 3; 5 (undefined) last
        assert_eq!(run(by(Index::Wfw)), vec![4, 1, 2, 0, 3, 5]);
        // capacity: 0, 2, 1, 4; 3 and 5 undefined, by index
        assert_eq!(run(by(Index::Capacity)), vec![0, 2, 1, 4, 3, 5]);
        // wfw + capacity / 10: 0.5, 0.7, 0.8, -, 0.95
        let mixed = Rank::parse("wfw=1, capacity=0.1").unwrap();
        assert_eq!(mixed.weights, [0.0, 0.0, 0.0, 0.0, 1.0, 0.1]);
        assert_eq!(
            run(Selection {
                rank: mixed,
                ..Selection::default()
            }),
            vec![4, 2, 1, 0, 3, 5]
        );
        // bounds: an undefined index fails its bound
        let min = |i: Index, v: f64| Selection {
            rank: Rank::by(Index::Wcw),
            filter: Filter::at_least(i, v),
            ..Selection::default()
        };
        assert_eq!(run(min(Index::Wfw, 0.6)), vec![1, 2, 4]);
        assert_eq!(run(min(Index::Wfw, 0.0)), vec![0, 1, 2, 3, 4]);
        assert_eq!(run(min(Index::Capacity, 1.0)), vec![0, 1, 2]);
        // the front of WFW and capacity: 0 (best capacity), 2 (beats 1), 4 (best WFW)
        let front = Selection {
            rank: Rank::by(Index::Capacity),
            pareto: Some(Pareto {
                x: Index::Wfw,
                y: Index::Capacity,
                use_: ParetoUse::Keep,
            }),
            ..Selection::default()
        };
        assert_eq!(run(front), vec![0, 2, 4]);
        assert_eq!(front.indices_used(), vec![Index::Wfw, Index::Capacity]);
        assert_eq!(
            min(Index::Capacity, 1.0).indices_used(),
            vec![Index::Wcw, Index::Capacity]
        );
        assert!(Index::parse("Capacity").is_some_and(Index::needs_forces));
        assert!(!Index::Wcw.needs_forces());
    }

    /// Without forces the JSON of a candidate is what it always was; with them it carries wfw
    /// and capacity, and reads back the same.
    #[test]
    fn forces_in_the_json_only_with_forces() {
        let all = with_forces();
        let plain = serde_json::to_string(&all[5].global).unwrap();
        assert_eq!(plain, r#"{"gdi":0.5,"gsi":0.5,"gsm":1.0,"wcw":1.0}"#);
        let f = serde_json::to_string(&all[0].global).unwrap();
        assert_eq!(
            f,
            r#"{"gdi":0.5,"gsi":0.5,"gsm":1.0,"wcw":1.0,"wfw":0.2,"capacity":3.0}"#
        );
        for c in &all {
            let back: Candidate = serde_json::from_str(&serde_json::to_string(c).unwrap()).unwrap();
            assert_eq!(&back, c);
        }
        let e = Rank::parse("speed").unwrap_err().to_string();
        assert!(e.contains("wfw or capacity") && !e.contains("--"), "{e}");
    }
}
