//! Evaluating one candidate design (anchors, platform points and a C) on a sample of the
//! region: [`Problem`] (the requirement compiled), [`Cand`] (one C compiled), [`Sample`] (the
//! poses), [`Problem::value`] (the objective, larger is better) and [`Problem::pose`] (the
//! certified quantity at one pose).
//!
//! The capacity objective of a point platform runs the lane kernel of
//! [`crate::forces`] ([`margin_2d`] over [`Real`], [`LANES`] poses at once, in the widest
//! build this CPU runs); everything else runs pose by pose.

use super::spec::{Box2, Objective, Synthesis};
use super::wcw::{wcw_2d, wcw_3d};
use crate::design::limits::{MAX_ACTUATORS, MAX_CABLES};
use crate::design::{Design, Platform};
use crate::forces::{
    Bounds2, ForceSpec, Scratch2, capacity_margin_2d, capacity_margin_3d, margin_2d,
};
use crate::lanes::{Float, Kernel, LANES, Mask, Real};

/// One transmission matrix, compiled.
#[derive(Debug, Clone)]
pub struct Cand {
    /// C as written, m x k.
    pub transmission: Vec<Vec<u8>>,
    /// The cables each actuator drives, in cable order.
    pub drive: Vec<Vec<usize>>,
    /// The force analysis for this m (`None` without `forces`).
    pub spec: Option<ForceSpec>,
    /// The pose-independent part of the 2-D margin.
    pub(crate) bounds: Option<Bounds2>,
}

impl Cand {
    /// Compiles `c` for the problem's design.
    pub fn new(p: &Problem, c: Vec<Vec<u8>>) -> Cand {
        let drive = c
            .iter()
            .map(|row| (0..row.len()).filter(|&j| row[j] == 1).collect())
            .collect();
        let mut d = p.design.clone();
        d.transmission = c.clone();
        let spec = ForceSpec::compile(&d);
        let bounds = spec.as_ref().and_then(|s| {
            let r = s.required(0.0);
            Bounds2::new(&s.tmin, &s.tmax, r.centre2(), r.half2())
        });
        Cand {
            transmission: c,
            drive,
            spec,
            bounds,
        }
    }

    /// Actuators m.
    pub fn m(&self) -> usize {
        self.drive.len()
    }
}

/// Poses of the region: a grid of nx x ny positions (ends included) times nphi orientations.
#[derive(Debug, Clone)]
pub struct Sample {
    /// x, y, phi of each pose.
    pub poses: Vec<[f64; 3]>,
    /// The positions in lanes (padded by repeating the last), for the point kernel.
    xs: Vec<Real>,
    ys: Vec<Real>,
}

/// `n` values from lo to hi, ends included (the midpoint when n = 1).
pub fn steps(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    if n <= 1 || hi <= lo {
        return vec![0.5 * (lo + hi)];
    }
    (0..n)
        .map(|i| {
            if i + 1 == n {
                hi
            } else {
                lo + (hi - lo) * i as f64 / (n - 1) as f64
            }
        })
        .collect()
}

impl Sample {
    /// The grid sample of `region` with `n` positions a side and `nphi` orientations.
    pub fn grid(x: [f64; 2], y: [f64; 2], phi: [f64; 2], n: usize, nphi: usize) -> Sample {
        let mut poses = Vec::new();
        for &f in &steps(phi[0], phi[1], nphi) {
            for &yy in &steps(y[0], y[1], n) {
                for &xx in &steps(x[0], x[1], n) {
                    poses.push([xx, yy, f]);
                }
            }
        }
        Sample::of(poses)
    }

    /// A sample of these poses.
    pub fn of(poses: Vec<[f64; 3]>) -> Sample {
        let chunks = poses.len().div_ceil(LANES);
        let at = |q: usize| poses[q.min(poses.len() - 1)];
        let xs = (0..chunks)
            .map(|c| Real::from_fn(|l| at(c * LANES + l)[0]))
            .collect();
        let ys = (0..chunks)
            .map(|c| Real::from_fn(|l| at(c * LANES + l)[1]))
            .collect();
        Sample { poses, xs, ys }
    }
}

/// The geometry of one candidate: anchors and platform points, one per cable.
#[derive(Debug, Clone, PartialEq)]
pub struct Geometry {
    /// a_j.
    pub anchors: Vec<[f64; 2]>,
    /// b_j (zero for a point platform).
    pub platform: Vec<[f64; 2]>,
}

/// The requirement compiled: boxes, the free coordinates, the objective.
#[derive(Debug, Clone)]
pub struct Problem {
    /// The input design (the section's starting point).
    pub design: Design,
    /// n.
    pub dof: usize,
    /// k.
    pub k: usize,
    /// One box per cable for a_j.
    pub anchors: Vec<Box2>,
    /// One box per cable for b_j.
    pub platform: Vec<Box2>,
    /// The free coordinates: (cable, 0 anchor x, 1 anchor y, 2 platform x, 3 platform y).
    pub free: Vec<(usize, usize)>,
    /// Lower and upper bounds of each free coordinate.
    pub lo: Vec<f64>,
    /// Upper bounds.
    pub hi: Vec<f64>,
    /// What is maximised.
    pub objective: Objective,
    /// [x, y, phi] ranges of the region.
    pub region: [[f64; 2]; 3],
    /// Squared length below which a cable counts as zero.
    pub zero2: f64,
    /// 1 / L.
    pub inv_l: f64,
    /// Least anchor spacing, m.
    pub spacing: f64,
    /// |at| |force| of the load (rigid platforms): how fast the load's moment turns with phi.
    pub arm_force: f64,
}

/// A value below every design that meets the constraints: a violation of the anchor spacing
/// by `v` metres scores `PENALTY * (1 + v)`.
pub const PENALTY: f64 = -1e15;

impl Problem {
    /// The problem of a design with a validated `synthesis` section.
    #[allow(clippy::needless_range_loop)]
    pub fn new(design: &Design, s: &Synthesis) -> Problem {
        let k = design.cable_count();
        let platform = match &s.platform {
            Some(p) => p.clone(),
            None => design
                .cables
                .iter()
                .map(|c| Box2::point(c.platform_point()))
                .collect(),
        };
        let mut free = Vec::new();
        let (mut lo, mut hi) = (Vec::new(), Vec::new());
        for j in 0..k {
            let b = [&s.anchors[j], &platform[j]];
            for q in 0..4 {
                let r = if q % 2 == 0 { b[q / 2].x } else { b[q / 2].y };
                if r[1] > r[0] {
                    free.push((j, q));
                    lo.push(r[0]);
                    hi.push(r[1]);
                }
            }
        }
        let extent = s
            .anchors
            .iter()
            .chain(&platform)
            .flat_map(|b| b.x.into_iter().chain(b.y))
            .chain(design.workspace.x)
            .chain(design.workspace.y)
            .fold(0.0f64, |a, v| a.max(v.abs()))
            .max(1e-300);
        let z = crate::robot::ZERO_LENGTH * extent;
        Problem {
            design: design.clone(),
            dof: design.platform.dof(),
            k,
            anchors: s.anchors.clone(),
            platform,
            free,
            lo,
            hi,
            objective: s.objective_for(design),
            region: [s.region.x, s.region.y, s.phi_range(design)],
            zero2: z * z,
            inv_l: match design.platform {
                Platform::Point => 0.0,
                Platform::Rigid => 1.0 / design.characteristic_length(),
            },
            spacing: s.require.min_anchor_spacing,
            arm_force: design.forces.as_ref().map_or(0.0, |f| {
                let at = f.load.at.unwrap_or([0.0, 0.0]);
                at[0].hypot(at[1]) * f.load.force[0].hypot(f.load.force[1])
            }),
        }
    }

    /// The geometry of a point of the search space (free coordinates in order).
    pub fn geometry(&self, x: &[f64]) -> Geometry {
        let mut g = Geometry {
            anchors: self.anchors.iter().map(|b| [b.x[0], b.y[0]]).collect(),
            platform: self.platform.iter().map(|b| [b.x[0], b.y[0]]).collect(),
        };
        for (&(j, q), &v) in self.free.iter().zip(x) {
            match q {
                0 => g.anchors[j][0] = v,
                1 => g.anchors[j][1] = v,
                2 => g.platform[j][0] = v,
                _ => g.platform[j][1] = v,
            }
        }
        g
    }

    /// The point of the search space nearest the input design's own anchors.
    pub fn start(&self) -> Vec<f64> {
        self.free
            .iter()
            .zip(self.lo.iter().zip(&self.hi))
            .map(|(&(j, q), (&lo, &hi))| {
                let c = &self.design.cables[j];
                let v = match q {
                    0 => c.base[0],
                    1 => c.base[1],
                    2 => c.platform_point()[0],
                    _ => c.platform_point()[1],
                };
                v.clamp(lo, hi)
            })
            .collect()
    }

    /// The design of a geometry and a C: the input with its anchors, platform points and C
    /// replaced (and L written out when the platform points are free, so that the design
    /// evaluates as it was searched).
    pub fn design_of(&self, g: &Geometry, c: &[Vec<u8>]) -> Design {
        let mut d = self.design.clone();
        for (j, cab) in d.cables.iter_mut().enumerate() {
            cab.base = g.anchors[j];
            if self.dof == 3 {
                cab.platform = Some(g.platform[j]);
            }
        }
        if self.dof == 3 && self.free.iter().any(|&(_, q)| q >= 2) {
            d.characteristic_length = Some(1.0 / self.inv_l);
        }
        d.transmission = c.to_vec();
        d
    }

    /// How far the anchors fall short of the spacing (0 when they meet it).
    pub fn spacing_violation(&self, g: &Geometry) -> f64 {
        let mut v = 0.0f64;
        if self.spacing > 0.0 {
            let s2 = self.spacing * self.spacing;
            for i in 0..self.k {
                for j in i + 1..self.k {
                    let (a, b) = (g.anchors[i], g.anchors[j]);
                    let (dx, dy) = (a[0] - b[0], a[1] - b[1]);
                    let d2 = dx * dx + dy * dy;
                    if d2 < s2 {
                        v = v.max(self.spacing - d2.sqrt());
                    }
                }
            }
        }
        v
    }

    /// The objective of a geometry and C over `sample` (larger is better).
    pub fn value(&self, g: &Geometry, c: &Cand, sample: &Sample) -> f64 {
        let v = self.spacing_violation(g);
        if v > 0.0 {
            return PENALTY * (1.0 + v);
        }
        match self.objective {
            Objective::Capacity if self.dof == 2 => match &c.bounds {
                Some(b) => self.min_margin_point(g, c, b, sample),
                None => f64::NEG_INFINITY,
            },
            Objective::Capacity | Objective::Wcw => sample
                .poses
                .iter()
                .map(|p| self.pose(g, c, *p).certified)
                .fold(f64::INFINITY, f64::min),
            Objective::Gdi => {
                let (mut worst, mut sum) = (f64::INFINITY, 0.0);
                for p in &sample.poses {
                    let e = self.pose(g, c, *p);
                    worst = worst.min(e.certified);
                    sum += e.dexterity;
                }
                if worst >= 0.0 {
                    sum / sample.poses.len() as f64
                } else {
                    -1.0 + worst / (1.0 + worst.abs())
                }
            }
        }
    }

    /// The smallest capacity margin of a point platform over the sample, in lanes (NaN, an
    /// undefined margin, counts as minus infinity).
    fn min_margin_point(&self, g: &Geometry, c: &Cand, b: &Bounds2, sample: &Sample) -> f64 {
        Kernel::best().run(
            #[inline(always)]
            || point_kernel(&g.anchors, &c.drive, b, sample, self.zero2),
        )
    }

    /// The certified quantity (the capacity margin with forces and objective capacity or
    /// gdi, else the wrench-closure margin) and the dexterity at one pose. NaN-free: an
    /// undefined margin is minus infinity, an undefined dexterity 0.
    pub fn pose(&self, g: &Geometry, c: &Cand, [x, y, phi]: [f64; 3]) -> PoseValue {
        let mut cols = [[0.0f64; 3]; MAX_ACTUATORS];
        if !self.columns(g, c, x, y, phi, &mut cols) {
            return PoseValue::UNDEFINED;
        }
        let m = c.m();
        let capacity = self.objective != Objective::Wcw && c.spec.is_some();
        let dex;
        let certified = if self.dof == 2 {
            let c2: Vec<[f64; 2]> = cols[..m].iter().map(|a| [a[0], a[1]]).collect();
            dex = dexterity2(&c2);
            if capacity {
                c.spec.as_ref().and_then(|s| s.margin_2d(&c2))
            } else {
                Some(wcw_2d(&c2))
            }
        } else {
            dex = dexterity3(&cols[..m]);
            match (&c.spec, capacity) {
                (Some(s), true) => {
                    let r = s.required(phi);
                    capacity_margin_3d(&cols[..m], &s.tmin, &s.tmax, r.centre, r.half)
                }
                _ => Some(wcw_3d(&cols[..m])),
            }
        };
        PoseValue {
            certified: certified
                .filter(|v| !v.is_nan())
                .unwrap_or(f64::NEG_INFINITY),
            dexterity: dex,
        }
    }

    /// The columns of A at a pose (moment row over L); `false` when a cable has zero length.
    #[allow(clippy::needless_range_loop)]
    pub fn columns(
        &self,
        g: &Geometry,
        c: &Cand,
        x: f64,
        y: f64,
        phi: f64,
        out: &mut [[f64; 3]; MAX_ACTUATORS],
    ) -> bool {
        let mut u = [[0.0f64; 3]; MAX_CABLES];
        let (s, co) = phi.sin_cos();
        for j in 0..self.k {
            let b = g.platform[j];
            let (rbx, rby) = if self.dof == 3 {
                (co * b[0] - s * b[1], s * b[0] + co * b[1])
            } else {
                (0.0, 0.0)
            };
            let dx = g.anchors[j][0] - x - rbx;
            let dy = g.anchors[j][1] - y - rby;
            let l2 = dx * dx + dy * dy;
            if l2 <= self.zero2 {
                return false;
            }
            let inv = 1.0 / l2.sqrt();
            let (ux, uy) = (dx * inv, dy * inv);
            u[j] = [ux, uy, (rbx * uy - rby * ux) * self.inv_l];
        }
        for (i, cables) in c.drive.iter().enumerate() {
            let mut a = [0.0; 3];
            for &j in cables {
                for r in 0..3 {
                    a[r] += u[j][r];
                }
            }
            out[i] = a;
        }
        true
    }
}

/// What [`Problem::pose`] gives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseValue {
    /// The capacity margin (N) or the wrench-closure margin (rad); -inf where undefined.
    pub certified: f64,
    /// 1 / kappa(J); 0 where undefined.
    pub dexterity: f64,
}

impl PoseValue {
    const UNDEFINED: PoseValue = PoseValue {
        certified: f64::NEG_INFINITY,
        dexterity: 0.0,
    };
}

fn dexterity2(cols: &[[f64; 2]]) -> f64 {
    let (mut a, mut b, mut c) = (0.0, 0.0, 0.0);
    for v in cols {
        a += v[0] * v[0];
        b += v[0] * v[1];
        c += v[1] * v[1];
    }
    let (lo, hi) = crate::robot::eig2(a, b, c);
    if hi > 0.0 && lo > hi * crate::robot::RANK_TOL {
        (lo / hi).sqrt()
    } else {
        0.0
    }
}

fn dexterity3(cols: &[[f64; 3]]) -> f64 {
    let mut g = [0.0f64; 6];
    for v in cols {
        let o = [
            v[0] * v[0],
            v[1] * v[1],
            v[2] * v[2],
            v[0] * v[1],
            v[0] * v[2],
            v[1] * v[2],
        ];
        for q in 0..6 {
            g[q] += o[q];
        }
    }
    let (lo, hi) = crate::robot::eig3(g[0], g[1], g[2], g[3], g[4], g[5]);
    if hi > 0.0 && lo > hi * crate::robot::RANK_TOL {
        (lo / hi).sqrt()
    } else {
        0.0
    }
}

/// The point-platform capacity kernel: for each chunk of [`LANES`] poses the unit vectors of
/// the k cables, the columns of A and [`margin_2d`]; the minimum over the sample.
#[inline(always)]
#[allow(clippy::needless_range_loop)]
fn point_kernel(
    anchors: &[[f64; 2]],
    drive: &[Vec<usize>],
    b: &Bounds2,
    sample: &Sample,
    zero2: f64,
) -> f64 {
    let k = anchors.len();
    let mut ux = [Real::ZERO; MAX_CABLES];
    let mut uy = [Real::ZERO; MAX_CABLES];
    let mut cx = [Real::ZERO; MAX_ACTUATORS];
    let mut cy = [Real::ZERO; MAX_ACTUATORS];
    let mut s = Scratch2::<Real>::new();
    let mut worst = Real::splat(f64::INFINITY);
    let ninf = Real::splat(f64::NEG_INFINITY);
    for (px, py) in sample.xs.iter().zip(&sample.ys) {
        let mut bad = Mask::splat(false);
        for j in 0..k {
            let dx = Real::splat(anchors[j][0]) - *px;
            let dy = Real::splat(anchors[j][1]) - *py;
            let l2 = dx * dx + dy * dy;
            bad |= l2.le(Real::splat(zero2));
            let inv = Real::splat(1.0) / l2.sqrt();
            ux[j] = dx * inv;
            uy[j] = dy * inv;
        }
        for (i, cables) in drive.iter().enumerate() {
            let (mut ax, mut ay) = (Real::ZERO, Real::ZERO);
            for &j in cables {
                ax += ux[j];
                ay += uy[j];
            }
            cx[i] = ax;
            cy[i] = ay;
        }
        let mg = margin_2d(&cx, &cy, b, &mut s);
        let mg = Real::select(bad | mg.is_nan(), ninf, mg);
        worst = Float::min(worst, mg);
    }
    worst.to_array().into_iter().fold(f64::INFINITY, f64::min)
}

/// The capacity margin of a point platform's columns (the per-pose function of
/// [`crate::forces`]), for tests of the kernel.
pub fn margin_of_columns(c: &Cand, cols: &[[f64; 2]]) -> Option<f64> {
    let s = c.spec.as_ref()?;
    let r = s.required(0.0);
    capacity_margin_2d(cols, &s.tmin, &s.tmax, r.centre2(), r.half2())
}
