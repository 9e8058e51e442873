//! The explorer's results on the page: the candidates of one run over [`crate::explore`],
//! filtered, ranked and plotted.

use crate::design::{Design, Workspace};
use crate::error::{Error, Result};
use crate::explore::{
    self, Candidate, Enumeration, Filter, Index, Options, Rank, candidate_design, canonical,
};
use crate::presets;
use crate::render::scatter::ScatterLayout;
use serde::{Deserialize, Serialize};
use std::collections::{HashMap, HashSet};

/// The explorer's options for `actuators` actuators on an n x n grid (0: the design's own).
pub fn options(actuators: usize, n: usize, allow_unused: bool) -> Options {
    let mut o = Options::new(actuators);
    o.allow_unused = allow_unused;
    if n > 0 {
        o.nx = Some(n);
        o.ny = Some(n);
    }
    o
}

/// What a run enumerates, as the page sends it: `{design, actuators, n, allowUnused}`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct RunSpec {
    /// The design file (JSON text) whose cables are explored.
    pub design: String,
    /// m.
    pub actuators: usize,
    /// Cells along each side of the run's grid (0: the design's own grid).
    #[serde(default)]
    pub n: usize,
    /// Whether cables may be left out.
    #[serde(default)]
    pub allow_unused: bool,
}

impl RunSpec {
    /// The design and the explorer's options.
    pub fn parse(&self) -> Result<(Design, Options)> {
        let d = Design::from_json(&self.design)?;
        Ok((d, options(self.actuators, self.n, self.allow_unused)))
    }
}

/// Which candidates the table and the plot show, as the page sends it: `{rank, minWcw, top,
/// x, y, distinct}`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct Selection {
    /// How to rank, as [`Rank::parse`] reads it (`gdi`, `gdi+wcw`, `gdi=1,wcw=0.5`).
    pub rank: String,
    /// Smallest WCW ratio kept (none: all).
    #[serde(default)]
    pub min_wcw: Option<f64>,
    /// Rows returned.
    pub top: usize,
    /// The plot's x axis (and the Pareto front's first index).
    pub x: Index,
    /// The plot's y axis.
    pub y: Index,
    /// One candidate of each physically distinct design.
    #[serde(default)]
    pub distinct: bool,
}

/// A candidate with a name (a paper's design, the current design), ringed on the plot.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Named {
    /// Its index in the enumeration.
    pub index: u64,
    /// "Fig. 3a", "current", ...
    pub label: String,
}

/// One row of the table.
#[derive(Debug, Serialize)]
pub struct Row<'a> {
    /// 1 for the best.
    pub rank: usize,
    /// The candidate.
    #[serde(flatten)]
    pub candidate: &'a Candidate,
    /// Its name, if named.
    pub label: Option<&'a str>,
    /// Whether it is on the Pareto front of the two plotted indices.
    pub pareto: bool,
}

/// The evaluated candidates of one run.
#[derive(Debug, Clone)]
pub struct ExploreRun {
    /// The design the run started from, and the explorer's options.
    source: Design,
    options: Options,
    base: Design,
    /// The workspace and grid of the design the run started from: an opened candidate keeps
    /// them (the run itself may use a coarser grid), so only C changes.
    workspace: Workspace,
    enumeration: Enumeration,
    cable_leg: Vec<usize>,
    all: Vec<Candidate>,
    named: Vec<Named>,
    /// Set by [`ExploreRun::select`]: the filtered candidates (positions in `all`), ranked.
    shown: Vec<usize>,
    /// Set by [`ExploreRun::plot`]: the plotted points and their positions in `all`.
    points: Vec<(f64, f64)>,
    point_of: Vec<usize>,
}

/// The index named `s` (gdi, gsi, gsm, wcw).
pub fn parse_index(s: &str) -> Result<Index> {
    Index::parse(s).ok_or_else(|| {
        Error::Usage(format!(
            "explore: '{s}' is not an index: use gdi, gsi, gsm or wcw"
        ))
    })
}

impl ExploreRun {
    /// A run over a design's cables with `actuators` actuators on an n x n grid (0: the
    /// design's); nothing is evaluated here. The paper's designs with the same cables, and the
    /// design itself, are named.
    pub fn new(d: &Design, actuators: usize, n: usize, allow_unused: bool) -> Result<ExploreRun> {
        ExploreRun::with_options(d, options(actuators, n, allow_unused))
    }

    /// A run of [`RunSpec`].
    pub fn of(spec: &RunSpec) -> Result<ExploreRun> {
        let (d, opts) = spec.parse()?;
        ExploreRun::with_options(&d, opts)
    }

    fn with_options(d: &Design, opts: Options) -> Result<ExploreRun> {
        let base = explore::base_design(d, &opts)?;
        let enumeration = Enumeration::new(base.cable_count(), opts.actuators, opts.allow_unused)?;
        let mut named = Vec::new();
        let mut name = |t: &[Vec<u8>], label: String| {
            if let Some(index) = canonical(t).and_then(|a| enumeration.rank(&a))
                && !named.iter().any(|n: &Named| n.index == index)
            {
                named.push(Named { index, label });
            }
        };
        for p in presets::all() {
            if p.design.cables == d.cables && p.design.platform == d.platform {
                let id = p.id.strip_prefix("fig");
                let id = id.map_or(p.id.to_string(), |f| format!("Fig. {f}"));
                name(&p.design.transmission, id);
            }
        }
        name(&d.transmission, "current".into());
        Ok(ExploreRun {
            source: d.clone(),
            options: opts,
            workspace: d.workspace.clone(),
            cable_leg: explore::legs_of(&base),
            base,
            enumeration,
            all: Vec::new(),
            named,
            shown: Vec::new(),
            points: Vec::new(),
            point_of: Vec::new(),
        })
    }

    /// Number of candidates of the enumeration.
    pub fn count(&self) -> u64 {
        self.enumeration.count()
    }

    /// The explorer of this run (what a worker evaluates with).
    pub fn explorer(&self) -> Result<explore::Explorer> {
        explore::Explorer::new(&self.source, &self.options)
    }

    /// Candidates received so far.
    pub fn received(&self) -> usize {
        self.all.len()
    }

    /// Adds evaluated candidates; returns the number received so far.
    pub fn push(&mut self, list: Vec<Candidate>) -> usize {
        self.all.extend(list);
        self.all.len()
    }

    /// Adds a chunk as a worker sends it ([`evaluate_json`]); returns the number received.
    pub fn push_json(&mut self, chunk: &str) -> Result<usize> {
        let list: Vec<Candidate> = serde_json::from_str(chunk).map_err(|e| {
            Error::internal(format!("explore: a chunk from the worker is damaged: {e}"))
        })?;
        Ok(self.push(list))
    }

    /// The named candidates.
    pub fn named(&self) -> &[Named] {
        &self.named
    }

    /// [`ExploreRun::select`] by a [`Selection`].
    pub fn select_by(&mut self, s: &Selection) -> Result<Vec<Row<'_>>> {
        let rank = Rank::parse(&s.rank)?;
        let min = s.min_wcw.unwrap_or(f64::NAN);
        Ok(self.select(&rank, min, s.top, (s.x, s.y), s.distinct))
    }

    /// Candidates that passed the last filter.
    pub fn shown_count(&self) -> usize {
        self.shown.len()
    }

    /// Keeps the candidates with WCW at least `min_wcw` (NaN: all; with `distinct` the lowest
    /// index of each physically distinct design, as [`explore::distinct`]), ranks them by
    /// `rank` and returns the best `top` rows, `pareto` marking the front of `x` and `y`.
    pub fn select(
        &mut self,
        rank: &Rank,
        min_wcw: f64,
        top: usize,
        (x, y): (Index, Index),
        distinct: bool,
    ) -> Vec<Row<'_>> {
        let mut filter = Filter::default();
        if min_wcw.is_finite() {
            filter.min[Index::Wcw as usize] = Some(min_wcw);
        }
        let all = &self.all;
        let mut shown: Vec<usize> = (0..all.len())
            .filter(|&i| filter.accepts(&all[i].global))
            .collect();
        if distinct {
            let key = |i: usize| explore::physical_key(&all[i].transmission, &self.cable_leg);
            let mut best: HashMap<Vec<Vec<usize>>, u64> = HashMap::new();
            for &i in &shown {
                let e = best.entry(key(i)).or_insert(all[i].index);
                *e = (*e).min(all[i].index);
            }
            shown.retain(|&i| best.get(&key(i)) == Some(&all[i].index));
        }
        shown.sort_by(|&a, &b| rank.compare(&all[a], &all[b]));
        let subset: Vec<Candidate> = shown.iter().map(|&i| all[i].clone()).collect();
        let front: HashSet<u64> = (explore::pareto(&subset, x, y).into_iter())
            .map(|i| subset[i].index)
            .collect();
        self.shown = shown;
        let label = |index: u64| {
            let n = self.named.iter().find(|n| n.index == index);
            n.map(|n| n.label.as_str())
        };
        (self.shown.iter().take(top).enumerate())
            .map(|(r, &i)| Row {
                rank: r + 1,
                candidate: &self.all[i],
                label: label(self.all[i].index),
                pareto: front.contains(&self.all[i].index),
            })
            .collect()
    }

    /// The points of the last selection in the plane of `x` and `y` (candidates where either is
    /// undefined are left out), the Pareto front among them and the named ones with their
    /// labels, for [`crate::render::scatter::draw_scatter_in`].
    pub fn plot(&mut self, (x, y): (Index, Index)) -> Plot<'_> {
        self.points.clear();
        self.point_of.clear();
        for &i in &self.shown {
            let g = &self.all[i].global;
            if let (Some(a), Some(b)) = (x.of(g), y.of(g)) {
                self.points.push((a, b));
                self.point_of.push(i);
            }
        }
        let labels = (self.named.iter())
            .filter_map(|n| {
                let of = &self.point_of;
                let p = of.iter().position(|&i| self.all[i].index == n.index)?;
                Some((p, n.label.as_str()))
            })
            .collect();
        Plot {
            front: explore::pareto_front(&self.points),
            points: &self.points,
            labels,
        }
    }

    /// The candidate index nearest pixel (px, py) of the last plot laid out by `layout`,
    /// within `radius` CSS pixels.
    pub fn pick(&self, layout: &ScatterLayout, px: f64, py: f64, radius: f64) -> Option<u64> {
        let p = layout.nearest(&self.points, px, py, radius)?;
        Some(self.all[self.point_of[p]].index)
    }

    /// The design of candidate `index`, on the workspace grid of the design the run started
    /// from (not the run's grid).
    pub fn design(&self, index: u64) -> Result<Design> {
        let a = self
            .enumeration
            .unrank(index)
            .ok_or_else(|| Error::Usage(format!("explore: there is no candidate {index}")))?;
        let m = self.enumeration.actuators();
        let mut d = candidate_design(&self.base, &a, m, index);
        d.workspace = self.workspace.clone();
        Ok(d)
    }

    /// The design file of candidate `index` as a front end sends it, see [`ExploreRun::design`].
    pub fn design_json(&self, index: f64) -> Result<String> {
        Ok(self.design(candidate_index(index, "candidate")?)?.to_json())
    }
}

/// Candidates `start..end` (clipped) of `ex`, numbers as a front end sends them, as the JSON
/// `[{index, transmission, global}]` a worker sends back.
pub fn evaluate_json(ex: &explore::Explorer, start: f64, end: f64) -> Result<String> {
    let (s, e) = (
        candidate_index(start, "start")?,
        candidate_index(end, "end")?,
    );
    let list = ex.evaluate_range(s..e);
    serde_json::to_string(&list).map_err(|e| Error::internal(format!("explore: {e}")))
}

/// What [`ExploreRun::plot`] gives to draw.
#[derive(Debug)]
pub struct Plot<'a> {
    /// The points (x, y).
    pub points: &'a [(f64, f64)],
    /// Positions in `points` of the Pareto front.
    pub front: Vec<usize>,
    /// Positions in `points` of the named candidates, with their labels.
    pub labels: Vec<(usize, &'a str)>,
}

/// The axis label of an index on the scatter plot.
pub fn axis_label(i: Index) -> &'static str {
    match i {
        Index::Gdi => "GDI (mean 1/κ(J))",
        Index::Gsi => "GSI (mean 1/κ(K))",
        Index::Gsm => "GSM (mean M, N/m)",
        Index::Wcw => "WCW ratio",
        Index::Wfw => "WFW ratio",
        Index::Capacity => "capacity margin (mean, N)",
    }
}

/// A timed sample of an explorer's candidates: how many were evaluated, in how many ms.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sample {
    /// Candidates evaluated.
    pub candidates: u64,
    /// Milliseconds they took.
    pub ms: f64,
}

impl Sample {
    /// Times the first candidates of `ex`: one untimed (the first call warms the caches and,
    /// in a browser, the compiled code), then 1, 2, 4, ... at a time until `budget_ms` has
    /// passed on `clock` or the enumeration ends. Only the timed candidates count (the
    /// untimed one alone when it is the whole enumeration).
    pub fn measure(ex: &explore::Explorer, clock: super::slot::Clock, budget_ms: f64) -> Sample {
        let total = ex.count();
        let t0 = clock();
        std::hint::black_box(ex.evaluate_range(0..total.min(1)));
        let t1 = clock();
        let (mut done, mut step) = (total.min(1), 1u64);
        while done < total {
            let end = (done + step).min(total);
            std::hint::black_box(ex.evaluate_range(done..end));
            done = end;
            step *= 2;
            if clock() - t1 >= budget_ms {
                break;
            }
        }
        match done {
            0 | 1 => Sample {
                candidates: done,
                ms: t1 - t0,
            },
            _ => Sample {
                candidates: done - 1,
                ms: clock() - t1,
            },
        }
    }

    /// Estimated seconds for `count` candidates on `workers` workers at this sample's rate
    /// (0 for an empty sample).
    pub fn estimate_seconds(&self, count: u64, workers: usize) -> f64 {
        if self.candidates == 0 {
            return 0.0;
        }
        let per = self.ms / self.candidates as f64;
        per * count as f64 / workers.max(1) as f64 / 1e3
    }
}

/// A candidate number sent by a front end (a whole number of the enumeration's range).
pub fn candidate_index(v: f64, what: &str) -> Result<u64> {
    let ok = v.is_finite() && v >= 0.0 && v <= explore::MAX_CANDIDATES as f64 && v.fract() == 0.0;
    ok.then_some(v as u64)
        .ok_or_else(|| Error::Usage(format!("explore: {what} {v} is not a candidate number")))
}

/// A run's size before it starts: the candidates, a timed sample, the estimated seconds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Estimate {
    /// Candidates of the enumeration.
    pub count: u64,
    /// The timed sample.
    #[serde(flatten)]
    pub sample: Sample,
    /// Estimated seconds of the whole run.
    pub seconds: f64,
}

/// The scatter plot's axes and size: `{x, y, width, height, scale}` (CSS px, device pixels
/// per CSS px).
#[derive(Debug, Clone, Deserialize)]
pub struct PlotSpec {
    /// The index on x (gdi, gsi, ...).
    pub x: String,
    /// The index on y.
    pub y: String,
    /// CSS px.
    pub width: f64,
    /// CSS px.
    pub height: f64,
    /// Device pixels per CSS px.
    pub scale: f64,
}

impl PlotSpec {
    /// The device pixels (each side 100 to 4000 CSS px) and the scale (1 to 3; 1 when bad).
    pub fn device(&self) -> (u32, u32, f64) {
        let scale = if self.scale.is_finite() && self.scale > 0.0 {
            self.scale.min(3.0)
        } else {
            1.0
        };
        let px = |v: f64| (v.clamp(100.0, 4000.0) * scale).round() as u32;
        (px(self.width), px(self.height), scale)
    }
}

impl ExploreRun {
    /// Times a sample of the run for about `budget_ms` on `clock` and estimates the whole
    /// run on `workers` workers.
    pub fn estimate(
        &self,
        clock: super::slot::Clock,
        budget_ms: f64,
        workers: usize,
    ) -> Result<Estimate> {
        let sample = Sample::measure(&self.explorer()?, clock, budget_ms);
        let count = self.count();
        Ok(Estimate {
            count,
            sample,
            seconds: sample.estimate_seconds(count, workers),
        })
    }

    /// Draws the last selection on `root` (of [`PlotSpec::device`]'s size) with the axes of
    /// `spec`: the Pareto front joined, the named candidates ringed. Returns the layout (for
    /// [`ExploreRun::pick`]) and the size of the front.
    pub fn draw_scatter<DB: plotters::prelude::DrawingBackend>(
        &mut self,
        root: &plotters::prelude::DrawingArea<DB, crate::render::Shift>,
        spec: &PlotSpec,
    ) -> Result<(ScatterLayout, usize)> {
        let (xi, yi) = (parse_index(&spec.x)?, parse_index(&spec.y)?);
        let (w, h, scale) = spec.device();
        let plot = self.plot((xi, yi));
        let layout = ScatterLayout::new(w, h, scale, plot.points);
        let (p, f, l) = (plot.points, &plot.front, &plot.labels);
        crate::render::scatter::draw_scatter_in(
            root,
            &layout,
            p,
            f,
            l,
            axis_label(xi),
            axis_label(yi),
        )
        .and_then(|_| root.present())
        .map_err(|e| Error::internal(format!("drawing failed: {e:?}")))?;
        Ok((layout, plot.front.len()))
    }
}
