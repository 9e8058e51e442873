//! The grid's rows spread over several threads (the page's Web Workers): the bands to hand
//! out, what one worker computes ([`Band`], by [`grid::evaluate_rows`], the one function every
//! path uses), and the maps and sums put back together ([`assemble`]).
//!
//! The maps and the sums are the same bits as one pass, however the rows are split: each
//! pose's values do not depend on the band it is computed in, and a band hands back the sums
//! of each of its rows ([`grid::row_sums`]), merged here in row order as one pass merges them
//! ([`grid::merged`]), so GDI, GSI, GSM and the force sums are the one thread's to the bit.

use crate::error::{Error, Result};
use crate::forces::ForceSums;
use crate::grid::{self, Accumulator, Grid, MapRows, Maps, Sums};
use crate::robot::Robot;
use crate::session::{Redraw, Session};
use std::ops::Range;

/// The most threads the page spreads a grid over.
pub const MAX_WORKERS: usize = 16;

/// Numbers a row takes in [`Band::sums`]: poses, three sums, three counts, for the grid then
/// the WCW; then the force maps' poses, wrench-feasible poses and sum of margins.
pub const SUMS_LEN: usize = 17;

/// `n` contiguous bands of rows covering `0..ny`, in order, their sizes differing by at most
/// one (fewer when there are fewer rows than bands; none for `ny` = 0).
pub fn split(ny: usize, n: usize) -> Vec<Range<usize>> {
    let n = n.clamp(1, MAX_WORKERS).min(ny.max(1));
    let (q, r) = (ny / n, ny % n);
    let mut start = 0;
    (0..n)
        .map(|k| {
            let len = q + usize::from(k < r);
            let band = start..start + len;
            start += len;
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
    /// 1/kappa(J) of the band's cells, row-major.
    pub dexterity: Vec<f32>,
    /// 1/kappa(K).
    pub stiffness_index: Vec<f32>,
    /// M.
    pub stiffness_magnitude: Vec<f32>,
    /// 1 where wrench closure.
    pub wrench_closure: Vec<u8>,
    /// 1 where wrench-feasible (empty for a design without forces).
    pub wrench_feasible: Vec<u8>,
    /// The capacity margin, N (empty for a design without forces).
    pub capacity_margin: Vec<f32>,
    /// The sums of each of the band's rows, in order.
    pub acc: Vec<Accumulator>,
}

/// Evaluates rows `rows` of `robot`'s grid (what one worker does).
pub fn evaluate_band(robot: &Robot, rows: Range<usize>) -> Band {
    let g = Grid::of(robot);
    let rows = rows.start.min(g.ny)..rows.end.min(g.ny).max(rows.start.min(g.ny));
    let n = rows.len() * g.nx;
    let (mut d, mut si, mut sm, mut wc) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0; n]);
    let nf = if robot.forces().is_some() { n } else { 0 };
    let (mut wf, mut cm) = (vec![0; nf], vec![f32::NAN; nf]);
    let out = MapRows {
        dexterity: &mut d,
        stiffness_index: &mut si,
        stiffness_magnitude: &mut sm,
        wrench_closure: &mut wc,
        forces: crate::forces::rows(&mut wf, &mut cm),
    };
    let acc = grid::row_sums(robot, &g, rows.clone(), Some(out));
    Band {
        rows,
        dexterity: d,
        stiffness_index: si,
        stiffness_magnitude: sm,
        wrench_closure: wc,
        wrench_feasible: wf,
        capacity_margin: cm,
        acc,
    }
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
        let f = [
            &self.dexterity,
            &self.stiffness_index,
            &self.stiffness_magnitude,
            &self.capacity_margin,
        ];
        let u = [&self.wrench_closure, &self.wrench_feasible];
        let f = f.into_iter().flatten().copied().collect();
        (f, u.into_iter().flatten().copied().collect(), self.sums())
    }

    /// Band `rows` back from [`Band::pack`]'s arrays (with forces when there are two u8 maps:
    /// 4 n f32 and 2 n u8, else 3 n and n); an error if their lengths disagree.
    pub fn unpack(rows: Range<usize>, f: &[f32], u: &[u8], sums: &[f64]) -> Result<Band> {
        let forces = f.len() != 3 * u.len();
        let n = if forces { u.len() / 2 } else { u.len() };
        let nf = if forces { n } else { 0 };
        if f.len() != 3 * n + nf || u.len() != n + nf {
            return Err(internal("a band's maps have the wrong length"));
        }
        let part = |k: usize| f[k * n..(k + 1) * n].to_vec();
        Ok(Band {
            rows,
            dexterity: part(0),
            stiffness_index: part(1),
            stiffness_magnitude: part(2),
            capacity_margin: f[3 * n..].to_vec(),
            wrench_closure: u[..n].to_vec(),
            wrench_feasible: u[n..].to_vec(),
            acc: Band::sums_from(sums)?,
        })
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
    Error::Usage(format!("internal: {what} (reload the page)"))
}

/// The maps of `grid` from bands covering its rows in order, and their rows' sums merged in
/// row order (one pass's bits); an error if the bands leave a gap, overlap or have the wrong
/// size.
pub fn assemble(grid: Grid, mut bands: Vec<Band>) -> Result<(Maps, Accumulator)> {
    bands.sort_by_key(|b| b.rows.start);
    let n = grid.poses();
    let mut maps = Maps {
        grid,
        dexterity: vec![f32::NAN; n],
        stiffness_index: vec![f32::NAN; n],
        stiffness_magnitude: vec![f32::NAN; n],
        wrench_closure: vec![0; n],
        wrench_feasible: Vec::new(),
        capacity_margin: Vec::new(),
    };
    let forces = bands.first().is_some_and(|b| !b.wrench_feasible.is_empty());
    if forces {
        (maps.wrench_feasible, maps.capacity_margin) = (vec![0; n], vec![f32::NAN; n]);
    }
    let mut rows = Vec::with_capacity(grid.ny);
    let mut next = 0;
    for b in &bands {
        let n = b.rows.len() * grid.nx;
        let nf = if forces { n } else { 0 };
        let sizes = [
            b.dexterity.len(),
            b.stiffness_index.len(),
            b.stiffness_magnitude.len(),
            b.wrench_closure.len(),
            b.wrench_feasible.len() + n - nf,
            b.capacity_margin.len() + n - nf,
        ];
        let tiles = b.rows.start == next && b.rows.end <= grid.ny && b.acc.len() == b.rows.len();
        if !tiles || sizes.iter().any(|&s| s != n) {
            return Err(internal("the workers' bands do not tile the grid"));
        }
        let at = b.rows.start * grid.nx..b.rows.end * grid.nx;
        maps.dexterity[at.clone()].copy_from_slice(&b.dexterity);
        maps.stiffness_index[at.clone()].copy_from_slice(&b.stiffness_index);
        maps.stiffness_magnitude[at.clone()].copy_from_slice(&b.stiffness_magnitude);
        maps.wrench_closure[at.clone()].copy_from_slice(&b.wrench_closure);
        if forces {
            maps.wrench_feasible[at.clone()].copy_from_slice(&b.wrench_feasible);
            maps.capacity_margin[at].copy_from_slice(&b.capacity_margin);
        }
        rows.extend_from_slice(&b.acc);
        next = b.rows.end;
    }
    if next != grid.ny {
        return Err(internal("the workers' bands do not cover the grid"));
    }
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
}

impl Pool {
    /// The status line's words for who computed the maps.
    pub fn label(&self) -> String {
        match self.workers {
            0 => "maps on one thread".into(),
            1 => "maps by this thread and 1 worker".into(),
            n => format!("maps by this thread and {n} workers"),
        }
    }
}

/// A design whose maps are to be computed: the design file, and a band of rows for this
/// thread ([`Session::run_band`]) then one for each worker.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Job {
    /// Identifies the job (the slot's generation).
    pub generation: u64,
    /// The design file.
    pub design: String,
    /// `[start, end)` of rows: this thread's band, then one band per worker.
    pub bands: Vec<[usize; 2]>,
}

impl Session {
    /// Spreads the edited design's maps over this thread and `n` workers from now on (a front
    /// end hands out the bands: [`Session::take_job`], [`Session::run_band`],
    /// [`Session::finish_job`]); 0 computes them here, at once.
    pub fn set_workers(&mut self, n: usize) -> Result<()> {
        let n = n.min(MAX_WORKERS - 1);
        self.pool.workers = n;
        self.primary.deferred = n > 0;
        self.pool.in_flight = None;
        self.pool.back.clear();
        if n == 0 && self.primary.pending.is_some() {
            let (d, g) = (self.primary.design.clone(), self.generation());
            self.primary.deferred = false;
            self.primary.set_design(d, g, self.clock)?;
            self.mark(Redraw::All);
        }
        Ok(())
    }

    /// Workers computing the maps besides this thread (0: this thread alone).
    pub fn workers(&self) -> usize {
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
        let bands = split(g.ny, self.pool.workers + 1).into_iter();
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

    /// Keeps one band of job `generation` until [`Session::finish_bands`] (a band of another
    /// job is dropped).
    pub fn put_band(&mut self, generation: u64, band: Band) {
        if self.pool.in_flight.map(|j| j.0) == Some(generation) {
            self.pool.back.push(band);
        }
    }

    /// Computes rows `start..end` of job `generation` on this thread (its first band, while
    /// the workers compute theirs) and keeps them as [`Session::put_band`] does; nothing for
    /// a job that is not out, or whose design has changed since.
    pub fn run_band(&mut self, generation: u64, start: usize, end: usize) {
        if self.pool.in_flight.map(|j| j.0) == Some(generation)
            && self.primary.pending == Some(generation)
        {
            let band = evaluate_band(&self.primary.robot, start..end);
            self.pool.back.push(band);
        }
    }

    /// [`Session::finish_job`] with the bands put so far.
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
        let t0 = (self.clock)();
        let (maps, acc) = assemble(grid, bands)?;
        let ms = ms + ((self.clock)() - t0);
        self.primary.install(generation, maps, acc, ms);
        self.mark(Redraw::All);
        Ok(())
    }
}
