//! Evaluating candidates: the options of a run ([`Options`]), the design every candidate
//! is made from ([`base_design`], [`candidate_design`]), the [`Explorer`], which precomputes
//! the cables on the grid once and evaluates candidates fast, and the whole run [`explore`].

use super::enumerate::{Enumeration, UNUSED, transmission_of};
use super::select::{Candidate, Filter, Global, Rank, legs_of, select};
use crate::design::{AxialStiffness, Design, PerActuator, Platform, limits};
use crate::error::{Error, Result};
use crate::forces::{
    Bounds2, ForceSpec, ForceSums, Required, Scratch2, capacity_margin_3d, margin_2d,
    wrench_feasible,
};
use crate::grid::{Accumulator, AverageOver, Grid, Sums};
use crate::lanes::{Kernel, LANES, Mask, Real};
use crate::robot::{Robot, Scratch};
use std::ops::Range;

/// Most (pose, leg) pairs the explorer precomputes (a 512 x 512 grid with 8 distinct legs).
pub const MAX_TABLE: usize = 1 << 21;

/// What to enumerate and on which grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// m.
    pub actuators: usize,
    /// Let cables be left out.
    pub allow_unused: bool,
    /// Grid cells along x, default the design's.
    pub nx: Option<usize>,
    /// Grid cells along y, default the design's.
    pub ny: Option<usize>,
    /// Over which poses GDI, GSI, GSM average.
    pub over: AverageOver,
}

impl Options {
    /// m actuators, no cable left out, the design's grid, averages over the WCW.
    pub fn new(actuators: usize) -> Options {
        Options {
            actuators,
            allow_unused: false,
            nx: None,
            ny: None,
            over: AverageOver::Wcw,
        }
    }
}

/// The design the candidates of `design` are made from under `opts`: E S as one number (an
/// error if it differs between actuators, since candidates relabel them), the grid of the
/// options, and for a rigid platform the characteristic length written out (so that a
/// candidate that leaves cables out keeps the whole design's L). Validated.
pub fn base_design(design: &Design, opts: &Options) -> Result<Design> {
    design.validate()?;
    let es = match &design.axial_stiffness {
        AxialStiffness::Uniform(v) => *v,
        AxialStiffness::PerActuator(vs) => {
            if vs.iter().any(|v| v.to_bits() != vs[0].to_bits()) {
                return Err(Error::field(
                    "axial_stiffness",
                    "differs between actuators, but the explorer relabels actuators: give \
                         one number for all",
                ));
            }
            vs[0]
        }
    };
    let mut base = design.clone();
    base.axial_stiffness = AxialStiffness::Uniform(es);
    if let Some(nx) = opts.nx {
        base.workspace.nx = nx;
    }
    if let Some(ny) = opts.ny {
        base.workspace.ny = ny;
    }
    if base.platform == Platform::Rigid {
        base.characteristic_length = Some(design.characteristic_length());
    }
    base.validate()?;
    Ok(base)
}

/// Candidate `a` (an actuator per cable, [`UNUSED`] for a left-out cable) of `base` with `m`
/// actuators, as a design file: left-out cables removed, C in canonical row order, and a name
/// that says which candidate it is.
pub fn candidate_design(base: &Design, a: &[u8], m: usize, index: u64) -> Design {
    let keep: Vec<usize> = (0..a.len().min(base.cables.len()))
        .filter(|&j| a[j] != UNUSED)
        .collect();
    let mut d = base.clone();
    d.cables = keep.iter().map(|&j| base.cables[j].clone()).collect();
    let kept: Vec<u8> = keep.iter().map(|&j| a[j]).collect();
    d.transmission = transmission_of(&kept, m);
    let from = base.name.trim();
    let mut name = format!("Candidate {index}, {m} actuators");
    if !from.is_empty() {
        name.push_str(", cables of ");
        name.push_str(from);
    }
    d.name = name.chars().take(limits::MAX_NAME).collect();
    d
}

/// The cables of a design and a grid, precomputed for evaluating every candidate.
#[derive(Debug, Clone)]
pub struct Explorer {
    base: Design,
    enumeration: Enumeration,
    grid: Grid,
    over: AverageOver,
    legs: usize,
    cable_leg: Vec<usize>,
    /// Entries per leg in `lanes`: 3 (point) or 4 (rigid).
    per: usize,
    /// Per chunk of [`LANES`] poses and leg, the lanes of ux, uy, len and, for a rigid
    /// platform, the moment term (R b) x u / L (eq. 4).
    lanes: Vec<Real>,
    /// E S of every actuator.
    stiffness: f64,
    /// Per pose, the legs of zero length (bit g).
    zero: Vec<u64>,
    /// The force analysis of every candidate, for a design with a `forces` section.
    forces: Option<Forces>,
}

/// What every candidate's force analysis shares: the tension bounds of its m actuators and
/// the required wrench box at the grid's orientation (the base design's load and tolerance),
/// and for a point platform the same compiled as the lane margin's [`Bounds2`] (`None`, every
/// margin undefined, exactly when [`crate::forces::capacity_margin_2d`] refuses them).
#[derive(Debug, Clone)]
struct Forces {
    tmin: Vec<f64>,
    tmax: Vec<f64>,
    req: Required,
    bounds: Option<Bounds2>,
}

impl Forces {
    /// `None` for a design without forces. The base design's tension bounds are per actuator of
    /// the base design: a single number holds for every candidate, a list only when its length
    /// is the candidates' m (then actuator i of a candidate, in canonical row order, gets
    /// entry i); otherwise an error on `forces.tension`.
    fn new(base: &Design, m: usize, phi: f64) -> Result<Option<Forces>> {
        let Some(f) = &base.forces else {
            return Ok(None);
        };
        for (name, b) in [("min", &f.tension.min), ("max", &f.tension.max)] {
            if let PerActuator::List(v) = b
                && v.len() != m
            {
                return Err(Error::field(
                    "forces.tension",
                    format!(
                        "tension.{name} lists {} per-actuator bounds, but the explorer's \
                         candidates have {m} actuators: give one number for every actuator \
                         (or a list of {m})",
                        v.len()
                    ),
                ));
            }
        }
        let Some(spec) = ForceSpec::new(base)? else {
            return Ok(None);
        };
        let (tmin, tmax, req) = (
            f.tension.min.values(m),
            f.tension.max.values(m),
            spec.required(phi),
        );
        let bounds = Bounds2::new(&tmin, &tmax, req.centre2(), req.half2()).filter(|b| b.m == m);
        Ok(Some(Forces {
            tmin,
            tmax,
            req,
            bounds,
        }))
    }

    /// Adds the capacity margins of the first `valid` lanes of a point platform's columns to
    /// `sums`, pose by pose in grid order: [`margin_2d`] over [`Real`] on the lanes at once
    /// (per lane the IEEE operations of [`crate::forces::capacity_margin_2d`], so the bits of
    /// [`ForceSpec::margin_2d`] at that pose), undefined where a cable has zero length.
    #[inline(always)]
    fn add_point(
        &self,
        [cx, cy]: [&[Real]; 2],
        bad: Mask,
        valid: usize,
        scratch: &mut Scratch2<Real>,
        sums: &mut ForceSums,
    ) {
        let nan = Real::splat(f64::NAN);
        let margin = match &self.bounds {
            Some(b) => bad.select(nan, margin_2d(cx, cy, b, scratch)),
            None => nan,
        };
        let margin = margin.to_array();
        for &v in &margin[..valid] {
            add_margin(sums, (!v.is_nan()).then_some(v));
        }
    }

    /// As [`Forces::add_point`] for a rigid platform's columns (moment row over L):
    /// [`capacity_margin_3d`], the bits of [`ForceSpec::margin_3d`] at the grid's phi.
    #[inline(always)]
    fn add_rigid(&self, c3: &[[Real; 3]], bad: Mask, valid: usize, sums: &mut ForceSums) {
        let m = c3.len();
        let mut cols = [[0.0; 3]; limits::MAX_ACTUATORS];
        for p in 0..valid {
            let margin = if bad.lane(p) {
                None
            } else {
                for i in 0..m {
                    cols[i] = c3[i].map(|v| v.lane(p));
                }
                let (centre, half) = (self.req.centre, self.req.half);
                capacity_margin_3d(&cols[..m], &self.tmin, &self.tmax, centre, half)
            };
            add_margin(sums, margin);
        }
    }
}

/// One pose's capacity margin into the sums, as the grid's per-pose path adds it.
#[inline(always)]
fn add_margin(s: &mut ForceSums, margin: Option<f64>) {
    s.poses += 1;
    if let Some(v) = margin.filter(|_| wrench_feasible(margin)) {
        s.feasible += 1;
        s.margin_sum += v;
    }
}

impl Explorer {
    /// Validates the design, checks that its E S is the same for every actuator (candidates
    /// relabel actuators) and that its tension bounds, if any, fit candidates of m actuators
    /// (one number, or a list of m), and precomputes every leg at every pose.
    pub fn new(design: &Design, opts: &Options) -> Result<Explorer> {
        design.validate()?;
        let base = base_design(design, opts)?;
        let es = match base.axial_stiffness {
            AxialStiffness::Uniform(v) => v,
            AxialStiffness::PerActuator(ref vs) => vs.first().copied().unwrap_or(1.0),
        };
        let enumeration = Enumeration::new(base.cable_count(), opts.actuators, opts.allow_unused)?;
        // The whole design (every cable driven by actuator 1): its legs, zero-length threshold
        // and L are those of every candidate that uses every cable.
        // (Its forces section, if any, is the candidates': per-actuator bounds would not fit.)
        let mut whole = base.clone();
        whole.transmission = vec![vec![1; base.cable_count()]];
        whole.forces = None;
        let robot = Robot::new(&whole)?;
        let grid = Grid::of(&robot);
        let forces = Forces::new(&base, opts.actuators, grid.phi)?;
        let legs = robot.legs();
        let poses = grid.poses();
        if poses.saturating_mul(legs) > MAX_TABLE {
            return Err(Error::Usage(format!(
                "explore: {} x {} poses with {legs} distinct cables is more than the explorer's \
                 cap of {MAX_TABLE} pose-cables: lower --nx/--ny",
                grid.nx, grid.ny
            )));
        }
        let cable_leg = legs_of(&base);
        let mut firsts: Vec<usize> = Vec::new();
        for (j, &g) in cable_leg.iter().enumerate() {
            if g == firsts.len() {
                firsts.push(j);
            }
        }
        debug_assert_eq!(firsts.len(), legs);
        let point = base.platform == Platform::Point;
        let per = if point { 3 } else { 4 };
        let chunks = poses.div_ceil(LANES);
        let mut lanes = vec![Real::ZERO; chunks * legs * per];
        let mut zero = vec![0u64; poses];
        let mut s = Scratch::new();
        let (cos, sin) = (grid.phi.cos(), grid.phi.sin());
        let zero2 = crate::robot::zero_length2(&base);
        // Single-cable probes: the robot with leg g alone gives its unit vector and length at
        // each pose with the same arithmetic as every candidate's robot.
        let probes: Vec<Robot> = firsts
            .iter()
            .map(|&j| {
                let mut d = whole.clone();
                d.cables = vec![base.cables[j].clone()];
                d.transmission = vec![vec![1]];
                Robot::new(&d)
            })
            .collect::<Result<_>>()?;
        for r in 0..grid.ny {
            let y = grid.y_at(r);
            for i in 0..grid.nx {
                let x = grid.x_at(i);
                let p = r * grid.nx + i;
                for (g, probe) in probes.iter().enumerate() {
                    let ok = if point {
                        probe.columns2(x, y, &mut s)
                    } else {
                        probe.columns3(x, y, cos, sin, &mut s)
                    };
                    // the probe's own threshold is at most the whole design's (its extent is
                    // smaller), so the whole design's test decides
                    let c = &base.cables[firsts[g]];
                    let b = c.platform_point();
                    let dx = c.base[0] - x - (cos * b[0] - sin * b[1]);
                    let dy = c.base[1] - y - (sin * b[0] + cos * b[1]);
                    if !ok || dx * dx + dy * dy <= zero2 {
                        zero[p] |= 1 << g;
                    }
                    let (c, l) = (p / LANES, p % LANES);
                    let t = &mut lanes[(c * legs + g) * per..][..per];
                    let values = [s.ux[0], s.uy[0], s.len[0], s.um[0]];
                    for (t, v) in t.iter_mut().zip(values) {
                        t.set_lane(l, v);
                    }
                }
            }
        }
        Ok(Explorer {
            base,
            enumeration,
            grid,
            over: opts.over,
            legs,
            cable_leg,
            per,
            lanes,
            stiffness: es,
            zero,
            forces,
        })
    }

    /// Cable j -> its leg ([`legs_of`] of the design).
    pub fn cable_legs(&self) -> &[usize] {
        &self.cable_leg
    }

    /// The enumeration.
    pub fn enumeration(&self) -> &Enumeration {
        &self.enumeration
    }

    /// Number of candidates.
    pub fn count(&self) -> u64 {
        self.enumeration.count()
    }

    /// The grid every candidate is evaluated on.
    pub fn grid(&self) -> Grid {
        self.grid
    }

    /// Candidate `index` as a design file (left-out cables removed); `None` past the end.
    pub fn design_of(&self, index: u64) -> Option<Design> {
        let a = self.enumeration.unrank(index)?;
        Some(self.design_from(&a, index))
    }

    fn design_from(&self, a: &[u8], index: u64) -> Design {
        candidate_design(&self.base, a, self.enumeration.actuators(), index)
    }

    /// The design every candidate is made from (E S one number, the grid of the options, and
    /// for a rigid platform L written out).
    pub fn base(&self) -> &Design {
        &self.base
    }

    /// Evaluates candidate `index`; `None` past the end.
    pub fn evaluate(&self, index: u64) -> Option<Candidate> {
        self.evaluate_with_kernel(index, Kernel::best())
    }

    /// As [`Explorer::evaluate`] in a chosen build of the lane kernel (the portable one if
    /// this machine lacks it): the same bits from every build.
    pub fn evaluate_with_kernel(&self, index: u64, kernel: Kernel) -> Option<Candidate> {
        let a = self.enumeration.unrank(index)?;
        let m = self.enumeration.actuators();
        let design = self.design_from(&a, index);
        // The candidate's own robot (the answers agree with it): a check that it is valid.
        Robot::new(&design).ok()?;
        // Actuator i drives legs drive[i] with multiplicities, in ascending leg order (the
        // order in which the candidate's robot numbers them).
        let mut drive: Vec<Vec<(usize, f64)>> = vec![Vec::new(); m];
        let mut used = 0u64;
        for (j, &v) in a.iter().enumerate() {
            if v == UNUSED {
                continue;
            }
            let g = self.cable_leg[j];
            used |= 1 << g;
            let list = &mut drive[v as usize];
            match list.iter_mut().find(|(h, _)| *h == g) {
                Some((_, w)) => *w += 1.0,
                None => list.push((g, 1.0)),
            }
        }
        for list in &mut drive {
            list.sort_by_key(|&(g, _)| g);
        }
        let mut acc = Accumulator::default();
        let (d, acc_ref) = (&drive, &mut acc);
        match (self.per == 4, self.forces.is_some()) {
            (false, false) => kernel.run(
                #[inline(always)]
                || self.candidate_lanes::<false, false>(d, used, acc_ref),
            ),
            (false, true) => kernel.run(
                #[inline(always)]
                || self.candidate_lanes::<false, true>(d, used, acc_ref),
            ),
            (true, false) => kernel.run(
                #[inline(always)]
                || self.candidate_lanes::<true, false>(d, used, acc_ref),
            ),
            (true, true) => kernel.run(
                #[inline(always)]
                || self.candidate_lanes::<true, true>(d, used, acc_ref),
            ),
        }
        let g = acc.global(self.over);
        Some(Candidate {
            index,
            transmission: transmission_of(&a, m),
            global: Global::from(&g),
        })
    }

    /// A candidate, [`LANES`] poses at a time: the columns from the table, then the lane
    /// kernel of the platform ([`crate::robot::point_indices_lanes`],
    /// [`crate::robot::rigid_indices_lanes`]: the arithmetic of [`Robot::indices2`] and
    /// [`Robot::indices3`] in the same order, so the same bits); the poses are then summed one
    /// by one in grid order, as the grid's per-pose path does, and with `FORCES` so are the
    /// capacity margins of [`Forces`] into `acc.forces`.
    #[inline(always)]
    fn candidate_lanes<const RIGID: bool, const FORCES: bool>(
        &self,
        drive: &[Vec<(usize, f64)>],
        used: u64,
        acc: &mut Accumulator,
    ) {
        let (m, legs, per) = (drive.len(), self.legs, self.per);
        let poses = self.grid.poses();
        let stiffness = [self.stiffness; limits::MAX_ACTUATORS];
        let mut cx = [Real::ZERO; limits::MAX_ACTUATORS];
        let mut cy = [Real::ZERO; limits::MAX_ACTUATORS];
        let mut lt = [Real::ZERO; limits::MAX_ACTUATORS];
        let mut c3 = [[Real::ZERO; 3]; limits::MAX_ACTUATORS];
        let mut scratch = crate::closure::ClosureLanes::new();
        let mut margin_scratch = Scratch2::<Real>::new();
        for c in 0..poses.div_ceil(LANES) {
            let t = &self.lanes[c * legs * per..(c + 1) * legs * per];
            // columns of A = U C^T (eq. 8) and l_T = C l (eq. 10)
            for (i, list) in drive.iter().enumerate() {
                let (mut x, mut y, mut l, mut z) = (Real::ZERO, Real::ZERO, Real::ZERO, Real::ZERO);
                for &(g, w) in list {
                    crate::lanes::per_lane_loop();
                    let e = &t[g * per..(g + 1) * per];
                    x += w * e[0];
                    y += w * e[1];
                    l += w * e[2];
                    if RIGID {
                        z += w * e[3];
                    }
                }
                if RIGID {
                    (c3[i], lt[i]) = ([x, y, z], l);
                } else {
                    (cx[i], cy[i], lt[i]) = (x, y, l);
                }
            }
            let bad = Mask::from_fn(|p| self.zero[(c * LANES + p).min(poses - 1)] & used != 0);
            let v = if !RIGID {
                let cols = [&cx[..m], &cy[..m], &lt[..m]];
                crate::robot::point_indices_lanes(cols, &stiffness, bad, &mut scratch)
            } else {
                crate::robot::rigid_indices_lanes(&c3[..m], &lt[..m], &stiffness, bad, &mut scratch)
            };
            let valid = LANES.min(poses - c * LANES);
            if let Some(f) = self.forces.as_ref().filter(|_| FORCES) {
                if RIGID {
                    f.add_rigid(&c3[..m], bad, valid, &mut acc.forces);
                } else {
                    let cols = [&cx[..m], &cy[..m]];
                    f.add_point(cols, bad, valid, &mut margin_scratch, &mut acc.forces);
                }
            }
            // summed pose by pose in grid order, as the grid's per-pose path does
            for p in 0..valid {
                let li = [
                    v.dexterity.lane(p),
                    v.stiffness_index.lane(p),
                    v.stiffness_magnitude.lane(p),
                ];
                add_lane(&mut acc.grid, li);
                if v.wrench_closure.lane(p) {
                    add_lane(&mut acc.wcw, li);
                }
            }
        }
    }

    /// Evaluates the candidates of `range` (clipped to the enumeration), in order, on this
    /// thread.
    pub fn evaluate_range(&self, range: Range<u64>) -> Vec<Candidate> {
        let end = range.end.min(self.count());
        (range.start..end)
            .filter_map(|i| self.evaluate(i))
            .collect()
    }

    /// As [`Explorer::evaluate_range`], spread over the threads of the current rayon pool.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn evaluate_range_parallel(&self, range: Range<u64>) -> Vec<Candidate> {
        use rayon::prelude::*;
        let end = range.end.min(self.count());
        (range.start..end)
            .into_par_iter()
            .filter_map(|i| self.evaluate(i))
            .collect()
    }
}

/// Adds one pose's three indices (NaN = undefined), as the grid's per-pose path does.
#[inline(always)]
fn add_lane(s: &mut Sums, v: [f64; 3]) {
    s.poses += 1;
    for (q, x) in v.into_iter().enumerate() {
        if !x.is_nan() {
            s.sum[q] += x;
            s.defined[q] += 1;
        }
    }
}

/// Evaluates the candidates of `range` (all when `None`) and selects as [`select`]. Natively
/// on every thread of the rayon pool, on wasm on this thread.
pub fn explore(
    explorer: &Explorer,
    range: Option<Range<u64>>,
    rank: &Rank,
    filter: &Filter,
    top: Option<usize>,
) -> Vec<Candidate> {
    let range = range.unwrap_or(0..explorer.count());
    #[cfg(not(target_arch = "wasm32"))]
    let all = explorer.evaluate_range_parallel(range);
    #[cfg(target_arch = "wasm32")]
    let all = explorer.evaluate_range(range);
    select(all, rank, filter, top)
}
