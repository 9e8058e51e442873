//! The grid's rows spread over several threads (the page's Web Workers): the bands to hand
//! out, what one worker computes ([`Band`], by [`grid::evaluate_rows`], the one function every
//! path uses), and the maps and sums put back together ([`assemble`]).
//!
//! The maps and the sums are the same bits as one pass, however the rows are split: each
//! pose's values do not depend on the band it is computed in, and a band hands back the sums
//! of each of its rows ([`grid::row_sums`]), merged here in row order as one pass merges them
//! ([`grid::merged`]), so GDI, GSI, GSM and the force sums are the one thread's to the bit.

#[cfg(doc)]
use super::Session;
use super::{Clock, Redraw, Slot};
use crate::error::{Error, Result};
use crate::forces::ForceSums;
use crate::grid::{self, Accumulator, Grid, Maps, Sums};
use crate::robot::Robot;
use std::ops::Range;

/// The most threads the page spreads a grid over.
pub const MAX_WORKERS: usize = 16;

/// Before either path has been timed for a design's size, a design goes to the workers when
/// this thread's speed (from its last computations) says it would take it this many
/// milliseconds or more: spreading has a fixed cost (a worker's band reaches this thread only
/// after the browser has drawn the frame of the edit, and its arrays are copied in: 5 to 10 ms
/// on the README's 2-core machine). Once both paths have real frame times for that size
/// ([`Workers::frame_time`]), the faster one is chosen ([`Pool::wants`]).
pub const WORKERS_FROM_MS: f64 = 20.0;

/// A 60 Hz frame, ms: a path measured slower than this for a size, with the other not yet
/// measured, has the other tried.
pub const FRAME_MS: f64 = 1000.0 / 60.0;

/// Every this many choices for one size, the path measured slower is tried again, so that a
/// measurement taken while the machine was busy does not decide for ever.
pub const RETRY_EVERY: u32 = 8;

/// The measured frame times (ms from the edit to its maps drawn, a running mean) of the two
/// paths for the designs of one size, and how often a path was chosen for it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcomes {
    /// Computed on this thread alone.
    pub here: f64,
    /// Spread over this thread and the workers.
    pub workers: f64,
    /// Choices made for this size.
    pub choices: u32,
}

impl Default for Outcomes {
    fn default() -> Outcomes {
        Outcomes {
            here: f64::NAN,
            workers: f64::NAN,
            choices: 0,
        }
    }
}

impl Outcomes {
    /// Whether the workers are chosen, given `prior` (the choice before any frame was
    /// timed): the faster path once both are timed, but the slower one every
    /// [`RETRY_EVERY`]-th choice while the faster misses a frame; with one path timed and slower than a frame, the other;
    /// else `prior`. Counts the choice.
    pub fn choose(&mut self, prior: bool) -> bool {
        self.choices += 1;
        let (h, w) = (self.here, self.workers);
        match (h.is_nan(), w.is_nan()) {
            // a retry only while the faster path misses a frame: below one, nothing to gain
            (false, false) => {
                let retry = h.min(w) > FRAME_MS && self.choices.is_multiple_of(RETRY_EVERY);
                (w < h) != retry
            }
            (false, true) => prior || h > FRAME_MS,
            (true, false) => prior && w <= FRAME_MS,
            (true, true) => prior,
        }
    }
}

/// The size class of a design of `poses` poses: ⌈log2 poses⌉ (designs within a factor of two
/// share their measured frame times).
pub fn size_class(poses: usize) -> u32 {
    poses.max(1).next_power_of_two().trailing_zeros()
}

/// Numbers a row takes in [`Band::sums`]: poses, three sums, three counts, for the grid then
/// the WCW; then the force maps' poses, wrench-feasible poses and sum of margins.
pub const SUMS_LEN: usize = 17;

/// Each thread's share of `poses` poses (weights for [`split_weighted`]) when thread k
/// computes `rates[k]` poses per ms and this thread (k = 0) can take the others' bands only
/// `lag` ms after its own: all finish together at T, this thread's band taking T - lag, so
/// share k is rates[k] T, less rates[0] lag for this thread (at least a sliver). The
/// rates themselves when a rate or the lag is not known.
pub fn lagged_shares(rates: &[f64], lag: f64, poses: f64) -> Vec<f64> {
    let known = |v: f64| v.is_finite() && v > 0.0;
    if !(known(lag) && rates.len() > 1 && rates.iter().all(|&r| known(r))) {
        return rates.to_vec();
    }
    let t = (poses + rates[0] * lag) / rates.iter().sum::<f64>();
    let mut shares: Vec<f64> = rates.iter().map(|&r| r * t).collect();
    shares[0] = (rates[0] * (t - lag)).max(1e-6 * poses);
    shares
}

/// `n` contiguous bands of rows covering `0..ny`, in order, their sizes differing by at most
/// one (fewer when there are fewer rows than bands; none for `ny` = 0): [`split_weighted`]
/// with equal weights.
pub fn split(ny: usize, n: usize) -> Vec<Range<usize>> {
    split_weighted(ny, &vec![1.0; n.clamp(1, MAX_WORKERS)])
}

/// Contiguous bands of rows covering `0..ny` in order, one per weight (a thread's speed),
/// each as near its share of `ny` as whole rows allow and at least one row when
/// there are enough; weights that are not positive and finite count as the mean of the
/// others (all equal when none is). Empty bands are left out.
pub fn split_weighted(ny: usize, weights: &[f64]) -> Vec<Range<usize>> {
    let n = weights.len().clamp(1, MAX_WORKERS).min(ny.max(1));
    let ok = |w: f64| w.is_finite() && w > 0.0;
    let good: Vec<f64> = weights[..n.min(weights.len())]
        .iter()
        .copied()
        .filter(|&w| ok(w))
        .collect();
    let mean = if good.is_empty() {
        1.0
    } else {
        good.iter().sum::<f64>() / good.len() as f64
    };
    let w: Vec<f64> = (0..n)
        .map(|k| weights.get(k).copied().filter(|&w| ok(w)).unwrap_or(mean))
        .collect();
    let total: f64 = w.iter().sum();
    // cumulative shares rounded: contiguous, ordered, covering 0..ny exactly
    let mut acc = 0.0;
    let mut ends: Vec<usize> = w
        .iter()
        .map(|&x| {
            acc += x;
            ((acc / total) * ny as f64).round() as usize
        })
        .collect();
    if let Some(last) = ends.last_mut() {
        *last = ny;
    }
    // at least one row each, when there are enough rows
    for k in 0..n {
        let lo = if k == 0 { 0 } else { ends[k - 1] };
        ends[k] = ends[k].max(lo + 1).min(ny - (n - 1 - k));
    }
    let mut start = 0;
    ends.into_iter()
        .map(|end| {
            let band = start..end.max(start);
            start = band.end;
            band
        })
        .filter(|b| !b.is_empty())
        .collect()
}

/// The maps and sums of one band of rows.
#[derive(Debug, Clone, PartialEq)]
pub struct Band {
    /// The rows, from y_min.
    pub rows: Range<usize>,
    /// The band's maps, on the grid of its rows ([`Grid::rows`]).
    pub maps: Maps,
    /// The sums of each of the band's rows, in order.
    pub acc: Vec<Accumulator>,
}

/// Evaluates rows `rows` of `robot`'s grid (what one worker does).
pub fn evaluate_band(robot: &Robot, rows: Range<usize>) -> Band {
    let g = Grid::of(robot);
    let rows = rows.start.min(g.ny)..rows.end.min(g.ny).max(rows.start.min(g.ny));
    let mut maps = Maps::band(robot, &g, rows.clone());
    let acc = grid::row_sums(robot, &g, rows.clone(), Some(maps.rows_mut()));
    Band { rows, maps, acc }
}

impl Band {
    /// The rows' sums as plain numbers, [`SUMS_LEN`] a row (counts are exact in an f64 up to
    /// 2^53), for a message.
    pub fn sums(&self) -> Vec<f64> {
        self.acc.iter().flat_map(row_numbers).collect()
    }

    /// The band as three arrays for a message: its f32 maps one after the other (dexterity,
    /// stiffness index, stiffness magnitude, then the capacity margin with forces), its u8
    /// maps (wrench closure, then wrench feasible) and [`Band::sums`].
    pub fn pack(&self) -> (Vec<f32>, Vec<u8>, Vec<f64>) {
        let (f, u) = self.maps();
        (f.concat(), u.concat(), self.sums())
    }

    /// The f32 maps and the u8 maps in [`Band::pack`]'s order (the maps of forces empty
    /// without them), for a front end to copy into a message's arrays.
    pub fn maps(&self) -> ([&[f32]; 4], [&[u8]; 2]) {
        let m = &self.maps;
        (
            [
                &m.dexterity,
                &m.stiffness_index,
                &m.stiffness_magnitude,
                &m.capacity_margin,
            ],
            [&m.wrench_closure, &m.wrench_feasible],
        )
    }

    /// Band `rows` of `grid` back from [`Band::pack`]'s arrays (with forces when there are
    /// two u8 maps: 4 n f32 and 2 n u8, else 3 n and n); an error if their lengths disagree.
    pub fn unpack(
        grid: &Grid,
        rows: Range<usize>,
        f: &[f32],
        u: &[u8],
        sums: &[f64],
    ) -> Result<Band> {
        let (nf, nu) = Band::map_counts(f.len(), u.len())?;
        let n = u.len() / nu;
        let fs = (0..nf).map(|k| f[k * n..(k + 1) * n].to_vec()).collect();
        let us = (0..nu).map(|k| u[k * n..(k + 1) * n].to_vec()).collect();
        Band::from_maps(grid, rows, fs, us, sums)
    }

    /// How many f32 and u8 maps arrays of `f` f32 and `u` u8 values hold (3 and 1, or 4 and
    /// 2 with forces); an error when no count fits.
    pub fn map_counts(f: usize, u: usize) -> Result<(usize, usize)> {
        match (f, u) {
            _ if f == 3 * u => Ok((3, 1)),
            _ if u.is_multiple_of(2) && f == 2 * u => Ok((4, 2)),
            _ => Err(internal("a band's maps have the wrong length")),
        }
    }

    /// Band `rows` of `grid` from its maps in [`Band::pack`]'s order, one vector each (so a
    /// front end copies each map once, straight from the message), and [`Band::sums`]; an
    /// error when the rows are not `grid`'s or a map is not the rows' size.
    pub fn from_maps(
        grid: &Grid,
        rows: Range<usize>,
        f: Vec<Vec<f32>>,
        u: Vec<Vec<u8>>,
        sums: &[f64],
    ) -> Result<Band> {
        if rows.start > rows.end || rows.end > grid.ny {
            return Err(internal("a band's rows are not the grid's"));
        }
        let n = rows.len() * grid.nx;
        let forces = match (f.len(), u.len()) {
            (3, 1) => false,
            (4, 2) => true,
            _ => return Err(internal("a band has the wrong number of maps")),
        };
        if f.iter().any(|m| m.len() != n) || u.iter().any(|m| m.len() != n) {
            return Err(internal("a band's maps have the wrong length"));
        }
        let mut f = f.into_iter();
        let mut u = u.into_iter();
        let mut next = || f.next().unwrap_or_default();
        let (dexterity, stiffness_index, stiffness_magnitude) = (next(), next(), next());
        let capacity_margin = if forces { next() } else { Vec::new() };
        let wrench_closure = u.next().unwrap_or_default();
        let maps = Maps {
            grid: grid.rows(rows.clone()),
            dexterity,
            stiffness_index,
            stiffness_magnitude,
            wrench_closure,
            wrench_feasible: u.next().unwrap_or_default(),
            capacity_margin,
        };
        let acc = Band::sums_from(sums)?;
        Ok(Band { rows, maps, acc })
    }

    /// The rows' sums back from [`Band::sums`].
    pub fn sums_from(v: &[f64]) -> Result<Vec<Accumulator>> {
        if !v.len().is_multiple_of(SUMS_LEN) {
            return Err(internal("a band's sums have the wrong length"));
        }
        v.chunks(SUMS_LEN).map(row_from).collect()
    }
}

fn row_numbers(a: &Accumulator) -> [f64; SUMS_LEN] {
    let mut out = [0.0; SUMS_LEN];
    for (k, s) in [&a.grid, &a.wcw].into_iter().enumerate() {
        let o = &mut out[7 * k..7 * k + 7];
        o[0] = s.poses as f64;
        o[1..4].copy_from_slice(&s.sum);
        for q in 0..3 {
            o[4 + q] = s.defined[q] as f64;
        }
    }
    let f = &a.forces;
    out[14..].copy_from_slice(&[f.poses as f64, f.feasible as f64, f.margin_sum]);
    out
}

fn row_from(v: &[f64]) -> Result<Accumulator> {
    let count = |x: f64| {
        (x >= 0.0 && x.fract() == 0.0 && x < 9.0e15)
            .then_some(x as usize)
            .ok_or_else(|| internal("a band's count is not a whole number"))
    };
    let one = |o: &[f64]| -> Result<Sums> {
        Ok(Sums {
            poses: count(o[0])?,
            sum: [o[1], o[2], o[3]],
            defined: [count(o[4])?, count(o[5])?, count(o[6])?],
        })
    };
    Ok(Accumulator {
        grid: one(&v[..7])?,
        wcw: one(&v[7..14])?,
        forces: ForceSums {
            poses: count(v[14])?,
            feasible: count(v[15])?,
            margin_sum: v[16],
        },
    })
}

fn internal(what: &str) -> Error {
    Error::internal(format!("{what} (reloading the page may help)"))
}

/// The maps of `grid` from bands covering its rows in order, and their rows' sums merged in
/// row order (one pass's bits); an error if the bands leave a gap, overlap or have the wrong
/// size.
pub fn assemble(grid: Grid, mut bands: Vec<Band>) -> Result<(Maps, Accumulator)> {
    bands.sort_by_key(|b| b.rows.start);
    let forces = bands.first().is_some_and(|b| b.maps.has_forces());
    let mut next = 0;
    for b in &bands {
        let m = &b.maps;
        let n = b.rows.len() * grid.nx;
        let nf = if forces { n } else { 0 };
        let sizes = [
            m.dexterity.len(),
            m.stiffness_index.len(),
            m.stiffness_magnitude.len(),
            m.wrench_closure.len(),
            m.wrench_feasible.len() + n - nf,
            m.capacity_margin.len() + n - nf,
        ];
        let tiles = b.rows.start == next && b.rows.end <= grid.ny && b.acc.len() == b.rows.len();
        if !tiles || sizes.iter().any(|&s| s != n) {
            return Err(internal("the workers' bands do not tile the grid"));
        }
        next = b.rows.end;
    }
    if next != grid.ny {
        return Err(internal("the workers' bands do not cover the grid"));
    }
    // the bands tile the rows in order: each map is their maps one after another
    let mut maps = Maps::empty(grid, forces);
    let mut at = 0;
    for b in &bands {
        let (m, r) = (&b.maps, at..at + b.maps.dexterity.len());
        maps.dexterity[r.clone()].copy_from_slice(&m.dexterity);
        maps.stiffness_index[r.clone()].copy_from_slice(&m.stiffness_index);
        maps.stiffness_magnitude[r.clone()].copy_from_slice(&m.stiffness_magnitude);
        maps.wrench_closure[r.clone()].copy_from_slice(&m.wrench_closure);
        if forces {
            maps.wrench_feasible[r.clone()].copy_from_slice(&m.wrench_feasible);
            maps.capacity_margin[r.clone()].copy_from_slice(&m.capacity_margin);
        }
        at = r.end;
    }
    let rows: Vec<Accumulator> = bands.iter().flat_map(|b| b.acc.iter().copied()).collect();
    Ok((maps, grid::merged(&rows)))
}

/// The page's workers as a [`Session`] sees them: how many, and the job they are on.
#[derive(Debug, Clone, Default)]
pub struct Pool {
    /// Workers computing the maps besides this thread (0: this thread alone, at once).
    workers: usize,
    /// The generation and grid of the design the workers are computing.
    in_flight: Option<(u64, Grid)>,
    /// The bands of that job back so far.
    back: Vec<Band>,
    /// Each thread's speed, poses per ms, this thread first (NaN until timed): by it a
    /// design is kept here or sent out ([`Pool::wants`]) and the rows are shared out.
    rates: Vec<f64>,
    /// This thread's time from the end of its band until it is free to take the workers'
    /// bands (ms, a running mean; 0 until timed): the frame it renders meanwhile, during
    /// which a band that came back would wait. The split gives this thread that much less.
    lag: f64,
    /// Spread every design over the workers, however quick it is to compute here.
    always: bool,
    /// Workers that computed the maps shown (0: this thread alone).
    by: usize,
    /// The measured frame times of both paths, by [`size_class`].
    outcomes: std::collections::BTreeMap<u32, Outcomes>,
    /// The generation whose frame time was recorded last (each is recorded once).
    timed_generation: u64,
}

impl Pool {
    /// Whether a design of `poses` poses goes to the workers: there are some, and either
    /// always, or by the frame times measured for its size ([`Outcomes::choose`]); before
    /// those, when this thread's speed says it would take [`WORKERS_FROM_MS`] or more (or its
    /// speed is not known yet).
    fn wants(&mut self, poses: usize) -> bool {
        if self.workers == 0 {
            return false;
        }
        if self.always {
            return true;
        }
        let ms = poses as f64 / self.rates.first().copied().unwrap_or(f64::NAN);
        let prior = ms.is_nan() || ms >= WORKERS_FROM_MS;
        self.outcomes
            .entry(size_class(poses))
            .or_default()
            .choose(prior)
    }

    /// The frame times measured for designs of `poses` poses' size.
    pub fn outcomes(&self, poses: usize) -> Outcomes {
        (self.outcomes.get(&size_class(poses)).copied()).unwrap_or_default()
    }

    /// Records that thread `k` (0: this one) computed `poses` poses in `ms` ms: its speed
    /// is a running mean (half the last timing, half the past); nonsense is ignored.
    fn timed(&mut self, k: usize, poses: usize, ms: f64) {
        if k > self.workers || poses == 0 || !(ms.is_finite() && ms > 0.0) {
            return;
        }
        if self.rates.len() <= k {
            self.rates.resize(k + 1, f64::NAN);
        }
        self.rates[k] = running_mean(self.rates[k], poses as f64 / ms);
    }
}

/// The running mean of the pool's timings: half the last value `new`, half the past `old`
/// (`new` alone while `old` is not yet a timing: NaN, or 0 for the lag).
fn running_mean(old: f64, new: f64) -> f64 {
    if old > 0.0 { 0.5 * (old + new) } else { new }
}

impl Pool {
    /// Decides, for a design of `poses` poses about to be set, whether the workers compute
    /// its maps (the slot then defers them); called before each new design.
    pub(super) fn route(&mut self, primary: &mut Slot, poses: usize) {
        primary.deferred = self.wants(poses);
    }

    /// After a design was set: a computation on this thread is timed and shown as such.
    pub(super) fn routed(&mut self, primary: &Slot) {
        if !primary.deferred {
            let (poses, ms) = (primary.maps.grid.poses(), primary.compute_ms);
            self.timed(0, poses, ms);
            self.by = 0;
        }
    }

    /// The status line's words for who computed the maps.
    pub fn label(&self) -> String {
        match self.by {
            0 => "maps on one thread".into(),
            1 => "maps by this thread and 1 worker".into(),
            n => format!("maps by this thread and {n} workers"),
        }
    }
}

/// A design whose maps are to be computed: the design file, and a band of rows for this
/// thread ([`Workers::run_band`]) then one for each worker.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Job {
    /// Identifies the job (the slot's generation).
    pub generation: u64,
    /// The design file.
    pub design: String,
    /// `[start, end)` of rows: this thread's band, then one band per worker.
    pub bands: Vec<[usize; 2]>,
}

/// The page's workers and the edited design's slot they compute for, as
/// [`Session::workers`] lends them: the routing, the jobs and their bands.
pub struct Workers<'a> {
    pool: &'a mut Pool,
    primary: &'a mut Slot,
    redraw: &'a mut Redraw,
    generations: &'a mut u64,
    clock: Clock,
}

impl<'a> Workers<'a> {
    pub(super) fn new(
        pool: &'a mut Pool,
        primary: &'a mut Slot,
        redraw: &'a mut Redraw,
        generations: &'a mut u64,
        clock: Clock,
    ) -> Workers<'a> {
        Workers {
            pool,
            primary,
            redraw,
            generations,
            clock,
        }
    }

    fn mark(&mut self, r: Redraw) {
        *self.redraw = (*self.redraw).max(r);
    }

    /// Spreads the edited design's maps over this thread and `n` workers from now on (a front
    /// end hands out the bands: [`Workers::take_job`], [`Workers::run_band`],
    /// [`Workers::finish_job`]); 0 computes them here, at once.
    pub fn set_count(&mut self, n: usize) -> Result<()> {
        let n = n.min(MAX_WORKERS - 1);
        self.pool.workers = n;
        self.pool.rates.clear();
        self.pool.lag = 0.0;
        // this thread's speed so far: the last design it computed
        let (poses, ms) = (self.primary.maps.grid.poses(), self.primary.compute_ms);
        self.pool.timed(0, poses, ms);
        self.primary.deferred = n > 0;
        self.pool.in_flight = None;
        self.pool.back.clear();
        if n == 0 {
            self.pool.by = 0;
        }
        if n == 0 && self.primary.pending.is_some() {
            *self.generations += 1;
            let (d, g) = (self.primary.design.clone(), *self.generations);
            self.primary.deferred = false;
            self.primary.set_design(d, g, self.clock)?;
            self.mark(Redraw::All);
        }
        Ok(())
    }

    /// Workers computing the maps besides this thread (0: this thread alone).
    pub fn count(&self) -> usize {
        self.pool.workers
    }

    /// The design to compute next, if its maps are pending and the workers are free: while a
    /// job is out, newer edits only replace the pending design (no queue builds up).
    pub fn take_job(&mut self) -> Option<Job> {
        let generation = self.primary.pending?;
        if self.pool.in_flight.is_some() {
            return None;
        }
        let g = Grid::of(&self.primary.robot);
        self.pool.in_flight = Some((generation, g));
        let mut rates = self.pool.rates.clone();
        rates.resize(self.pool.workers + 1, f64::NAN);
        let shares = lagged_shares(&rates, self.pool.lag, g.poses() as f64);
        let bands = split_weighted(g.ny, &shares).into_iter();
        Some(Job {
            generation,
            design: self.primary.design.to_json(),
            bands: bands.map(|b| [b.start, b.end]).collect(),
        })
    }

    /// Whether maps are pending: a job out with the workers, or an edit waiting for one.
    pub fn job_pending(&self) -> bool {
        self.pool.in_flight.is_some() || self.primary.pending.is_some()
    }

    /// Keeps one band of job `generation` until [`Workers::finish_bands`] (a band of another
    /// job is dropped).
    pub fn put_band(&mut self, generation: u64, band: Band) {
        if self.pool.in_flight.map(|j| j.0) == Some(generation) {
            self.pool.back.push(band);
        }
    }

    /// Keeps rows `rows` of job `generation` from their maps in [`Band::pack`]'s order and
    /// their sums ([`Band::from_maps`] on the job's grid); an error when they do not fit it,
    /// nothing for a job that is not out.
    pub fn put_maps(
        &mut self,
        generation: u64,
        rows: Range<usize>,
        f: Vec<Vec<f32>>,
        u: Vec<Vec<u8>>,
        sums: &[f64],
    ) -> Result<()> {
        match self.pool.in_flight {
            Some((g, grid)) if g == generation => {
                let band = Band::from_maps(&grid, rows, f, u, sums)?;
                self.pool.back.push(band);
                Ok(())
            }
            _ => Ok(()),
        }
    }

    /// Computes rows `start..end` of job `generation` on this thread (its first band, while
    /// the workers compute theirs) and keeps them as [`Workers::put_band`] does; nothing for
    /// a job that is not out, or whose design has changed since.
    pub fn run_band(&mut self, generation: u64, start: usize, end: usize) {
        if self.pool.in_flight.map(|j| j.0) == Some(generation)
            && self.primary.pending == Some(generation)
        {
            let band = evaluate_band(&self.primary.robot, start..end);
            self.pool.back.push(band);
        }
    }

    /// Records that thread `k` (0: this one, then the workers in job order) computed `rows`
    /// rows in `ms` ms, so that the next jobs give each thread rows in proportion to its
    /// speed (a worker may run slower than this thread, and the job waits for the last band).
    /// The speed is a running mean (half the last band, half the past); nonsense is ignored.
    pub fn band_time(&mut self, k: usize, rows: usize, ms: f64) {
        let nx = self.primary.design.workspace.nx;
        self.pool.timed(k, rows * nx, ms);
    }

    /// Records that the maps now shown took `ms` from the edit to their frame drawn (the
    /// front end's measure: computing, or sending out and assembling, plus drawing), for the
    /// path that computed them and their design's size; once per generation of maps, never
    /// for a preview. By these [`Pool::wants`] routes the next designs of that size.
    pub fn frame_time(&mut self, ms: f64) {
        let p = &self.primary;
        let fresh = p.generation != self.pool.timed_generation;
        if !(fresh && !p.preview && p.pending.is_none() && ms.is_finite() && ms > 0.0) {
            return;
        }
        self.pool.timed_generation = p.generation;
        let o = self.pool.outcomes.entry(size_class(p.maps.grid.poses()));
        let o = o.or_default();
        let slot = if self.pool.by == 0 {
            &mut o.here
        } else {
            &mut o.workers
        };
        *slot = if slot.is_nan() {
            ms
        } else {
            0.5 * (*slot + ms)
        };
    }

    /// The frame times measured for designs of `poses` poses' size (see
    /// [`Workers::frame_time`]).
    pub fn outcomes(&self, poses: usize) -> Outcomes {
        self.pool.outcomes(poses)
    }

    /// Records that this thread was free to take the workers' bands `ms` after the end of
    /// its own band (see `Pool::lag`); a running mean like [`Workers::band_time`]'s.
    pub fn band_lag(&mut self, ms: f64) {
        if ms.is_finite() && ms >= 0.0 {
            self.pool.lag = running_mean(self.pool.lag, ms);
        }
    }

    /// Spreads every design over the workers from now on (`always`), or routes each by the
    /// measured frame times of both paths (the default, see [`Pool::wants`]).
    pub fn set_always_workers(&mut self, always: bool) {
        self.pool.always = always;
    }

    /// [`Workers::finish_job`] with the bands put so far.
    pub fn finish_bands(&mut self, generation: u64, ms: f64) -> Result<()> {
        let bands = std::mem::take(&mut self.pool.back);
        self.finish_job(generation, bands, ms)
    }

    /// Shows the maps of job `generation` from its bands, `ms` after it was sent out; an error
    /// (and the job dropped) when the bands are not the job's.
    pub fn finish_job(&mut self, generation: u64, bands: Vec<Band>, ms: f64) -> Result<()> {
        self.pool.back.clear();
        let Some((g, grid)) = self.pool.in_flight.take() else {
            return Err(internal("bands came back for no job"));
        };
        if g != generation {
            return Err(internal("bands came back for another job"));
        }
        if self.primary.generation > generation {
            // a newer design was computed on this thread meanwhile: these maps are older
            return Ok(());
        }
        let t0 = (self.clock)();
        let (maps, acc) = assemble(grid, bands)?;
        let ms = ms + ((self.clock)() - t0);
        self.primary.install(generation, maps, acc, ms);
        self.pool.by = self.pool.workers;
        self.mark(Redraw::All);
        Ok(())
    }
}
