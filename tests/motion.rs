#![cfg(not(target_arch = "wasm32"))]
//! Motion (issue 16): `forces.mass` and `forces.gravity` in the required wrench, the
//! `trajectory` section's interpolation and sampling, the per-sample kinematics and statics,
//! the infeasible intervals and `cdpr motion`. Each check is against an independent method
//! (closed forms, finite differences, the per-pose functions, the static maps, a finer
//! sampling) with its tolerance stated.

mod common;

use cdpr::design::{Mass, Platform};
use cdpr::forces::ForceSpec;
use cdpr::grid::pose_margin;
use cdpr::interference::{Interference, Report};
use cdpr::motion::{Interpolated, Interpolation, Motion, Scratchpad, Trajectory, Waypoint};
use cdpr::statics::pose_forces;
use cdpr::{Design, Error, Grid, Robot, grid, presets};
use common::{Rng, cdpr};

const G: f64 = 9.81;

fn point(t: f64, pose: &[f64]) -> Waypoint {
    Waypoint {
        t,
        pose: pose.to_vec(),
        velocity: None,
        acceleration: None,
    }
}

fn trajectory(kind: Interpolation, dt: f64, points: Vec<Waypoint>) -> Trajectory {
    Trajectory {
        interpolation: kind,
        time_step: dt,
        points,
    }
}

/// `d` with its load moved into a mass of `kg` at `com` under gravity [0, -G].
fn with_mass(mut d: Design, kg: f64, inertia: Option<f64>, com: Option<[f64; 2]>) -> Design {
    let f = d.forces.as_mut().unwrap();
    f.load = Default::default();
    f.mass = Some(Mass {
        mass: kg,
        inertia,
        com,
    });
    f.gravity = Some([0.0, -G]);
    d
}

fn field_of(e: Error) -> (String, String) {
    let msg = e.to_string();
    (e.field_name().unwrap_or("").to_string(), msg)
}

// ---------------------------------------------------------------------------------------
// forces.mass and forces.gravity

/// Without a mass, the required wrench is today's closed form -load, with the moment
/// -((R at) x force + moment) / L, bit for bit (the same operations in the same order) on
/// every preset with forces and without a mass, at several orientations; and the design file
/// writes neither `mass` nor `gravity` nor `trajectory`.
#[test]
fn without_mass_the_required_wrench_is_todays_bit_for_bit() {
    let mut checked = 0;
    for p in presets::all() {
        let Some(f) = p.design.forces.clone() else {
            continue;
        };
        if f.mass.is_some() {
            continue;
        }
        let text = p.design.to_json();
        for word in ["\"mass\"", "gravity", "trajectory"] {
            assert!(!text.contains(word), "{}: {word}", p.id);
        }
        let spec = ForceSpec::new(&p.design).unwrap().unwrap();
        assert!(spec.body().is_none());
        let [fx, fy] = f.load.force;
        let at = f.load.at.unwrap_or([0.0, 0.0]);
        let inv_l = match p.design.platform {
            Platform::Point => 0.0,
            Platform::Rigid => 1.0 / p.design.characteristic_length(),
        };
        for phi in [0.0, 0.3, -1.2, 2.5] {
            let r = spec.required(phi);
            let want = if p.design.platform == Platform::Point {
                [-fx, -fy, 0.0]
            } else {
                let (s, c) = f64::sin_cos(phi);
                let (rx, ry) = (c * at[0] - s * at[1], s * at[0] + c * at[1]);
                let m = rx * fy - ry * fx + f.load.moment.unwrap_or(0.0);
                [-fx, -fy, -m * inv_l]
            };
            assert_eq!(
                r.centre.map(f64::to_bits),
                want.map(f64::to_bits),
                "{}",
                p.id
            );
            // the motion's required wrench of a massless platform is the static one
            assert_eq!(spec.required_moving(phi, 3.0, [1.0, -2.0], 4.0), r);
        }
        checked += 1;
    }
    assert!(checked >= 2, "payload3b and rigid8p-load");
}

/// A mass in a horizontal plane (no gravity) at rest asks nothing of the cables: the force
/// maps and their globals are those of the design without it, bit for bit.
#[test]
fn a_mass_without_gravity_at_rest_changes_no_map() {
    for id in ["payload3b", "rigid8p-load"] {
        let mut d = presets::get(id).unwrap();
        (d.workspace.nx, d.workspace.ny) = (24, 20);
        let mut heavy = d.clone();
        let f = heavy.forces.as_mut().unwrap();
        let rigid = d.platform == Platform::Rigid;
        f.mass = Some(Mass {
            mass: 7.0,
            inertia: rigid.then_some(0.2),
            com: rigid.then_some([0.03, -0.02]),
        });
        let (a, ga) = grid::evaluate(
            &Robot::new(&d).unwrap(),
            &Grid::of(&Robot::new(&d).unwrap()),
        );
        let rh = Robot::new(&heavy).unwrap();
        let (b, gb) = grid::evaluate(&rh, &Grid::of(&rh));
        let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&a.capacity_margin), bits(&b.capacity_margin), "{id}");
        assert_eq!(a.wrench_feasible, b.wrench_feasible, "{id}");
        assert_eq!(ga.forces, gb.forces, "{id}");
    }
}

/// A point mass m under gravity g holds like today's design with `load.force = m g`: the
/// margin and the tensions at 300 random poses of payload3b agree. The two paths compute
/// m (0 - g) - 0 and -(m g): the same product, so they agree to the bit in practice; the
/// tolerance 1e-12 of the 80 N scale leaves room for a rounding of the sum.
#[test]
fn a_point_mass_weighs_as_the_load_m_g() {
    let load = presets::payload_3b();
    let mass = with_mass(load.clone(), 5.0, None, None);
    let (rl, rm) = (Robot::new(&load).unwrap(), Robot::new(&mass).unwrap());
    let (sl, sm) = (
        ForceSpec::new(&load).unwrap().unwrap(),
        ForceSpec::new(&mass).unwrap().unwrap(),
    );
    let mut rng = Rng(7);
    let mut feasible = 0;
    for _ in 0..300 {
        let [x, y] = rng.vector::<2>(0.02, 0.98);
        let (ml, mm) = (pose_margin(&rl, x, y, 0.0), pose_margin(&rm, x, y, 0.0));
        match (ml, mm) {
            (Some(a), Some(b)) => assert!((a - b).abs() <= 80e-12, "{x} {y}: {a} {b}"),
            (a, b) => assert_eq!(a, b),
        }
        let pl = pose_forces(&rl, &sl, &rl.analyse(x, y, 0.0).unwrap(), 0.0);
        let pm = pose_forces(&rm, &sm, &rm.analyse(x, y, 0.0).unwrap(), 0.0);
        assert_eq!(pl.wrench_feasible, pm.wrench_feasible);
        feasible += pl.wrench_feasible as usize;
        match (pl.tensions, pm.tensions) {
            (Some(a), Some(b)) => {
                for (u, v) in a.iter().zip(&b) {
                    assert!((u - v).abs() <= 80e-9, "{x} {y}: {a:?} {b:?}");
                }
            }
            (a, b) => assert_eq!(a.is_some(), b.is_some()),
        }
    }
    assert!(feasible > 100 && feasible < 300, "{feasible}");
}

/// A rigid platform's weight acting at an offset centre of mass: by hand, at phi with
/// com = (0.04, 0.01), r = R(phi) com and the weight (0, -m g) has the moment
/// r_x (-m g); the cables supply its opposite, over L. And the margins equal those of the
/// same design with `load = {force: [0, -m g], at: com}` (rigid8p-load's own form) to 1e-12
/// of the 50 N scale (the two compute the same product in a different order).
#[test]
fn an_offset_centre_of_mass_gives_the_moment_by_hand() {
    let com = [0.04, 0.01];
    let mut load = presets::rigid_parallelogram_load();
    load.forces.as_mut().unwrap().load.at = Some(com);
    let mass = with_mass(load.clone(), 5.0, Some(0.3), Some(com));
    let spec = ForceSpec::new(&mass).unwrap().unwrap();
    let l = mass.characteristic_length();
    for phi in [0.0, 0.4, -0.7] {
        let r = spec.required(phi);
        let rx = phi.cos() * com[0] - phi.sin() * com[1];
        let moment = rx * (-5.0 * G);
        assert!((r.centre[0]).abs() == 0.0, "{r:?}");
        assert!((r.centre[1] - 5.0 * G).abs() < 1e-12, "{r:?}");
        assert!(
            (r.centre[2] + moment / l).abs() < 1e-12,
            "{r:?} {}",
            -moment / l
        );
        assert_eq!(
            r.half,
            ForceSpec::new(&load).unwrap().unwrap().required(phi).half
        );
    }
    let (rl, rm) = (Robot::new(&load).unwrap(), Robot::new(&mass).unwrap());
    let mut rng = Rng(11);
    for _ in 0..200 {
        let [x, y] = rng.vector::<2>(0.12, 0.88);
        let phi = rng.range(-0.4, 0.4);
        match (pose_margin(&rl, x, y, phi), pose_margin(&rm, x, y, phi)) {
            (Some(a), Some(b)) => assert!((a - b).abs() <= 50e-12, "{a} {b}"),
            (a, b) => assert_eq!(a, b),
        }
    }
}

#[test]
fn mass_and_gravity_are_refused_by_field() {
    let base = with_mass(presets::payload_3b(), 5.0, None, None);
    type Edit = Box<dyn Fn(&mut Design)>;
    let cases: Vec<(Edit, &str, &str)> = vec![
        (
            Box::new(|d| d.forces.as_mut().unwrap().mass.as_mut().unwrap().mass = -1.0),
            "forces.mass.mass",
            "above 0",
        ),
        (
            Box::new(|d| d.forces.as_mut().unwrap().mass.as_mut().unwrap().mass = 0.0),
            "forces.mass.mass",
            "above 0",
        ),
        (
            Box::new(|d| d.forces.as_mut().unwrap().mass.as_mut().unwrap().mass = f64::NAN),
            "forces.mass.mass",
            "kg",
        ),
        (
            Box::new(|d| d.forces.as_mut().unwrap().mass.as_mut().unwrap().inertia = Some(0.1)),
            "forces.mass.inertia",
            "point platform",
        ),
        (
            Box::new(|d| d.forces.as_mut().unwrap().mass.as_mut().unwrap().com = Some([0.1, 0.0])),
            "forces.mass.com",
            "point platform",
        ),
        (
            Box::new(|d| d.forces.as_mut().unwrap().gravity = Some([0.0, f64::NAN])),
            "forces.gravity[1]",
            "m/s^2",
        ),
        (
            Box::new(|d| d.forces.as_mut().unwrap().mass = None),
            "forces.gravity",
            "forces.mass",
        ),
    ];
    for (edit, field, word) in cases {
        let mut d = base.clone();
        edit(&mut d);
        let (f, m) = field_of(d.validate().unwrap_err());
        assert_eq!(f, field, "{m}");
        assert!(m.contains(word), "{m}");
    }
    let mut rigid = with_mass(presets::rigid_parallelogram_load(), 5.0, Some(-0.1), None);
    let (f, m) = field_of(rigid.validate().unwrap_err());
    assert_eq!(f, "forces.mass.inertia", "{m}");
    rigid
        .forces
        .as_mut()
        .unwrap()
        .mass
        .as_mut()
        .unwrap()
        .inertia = Some(0.1);
    rigid.validate().unwrap();
}

// ---------------------------------------------------------------------------------------
// interpolation and sampling

/// A quintic from rest to rest over distance d in time T peaks at its middle with
/// 15/8 d / T (s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5, s' (1/2) = 30/16); its acceleration
/// there is 0. To 1e-12 relative: a handful of roundings of the coefficients.
#[test]
fn a_quintic_rest_to_rest_peaks_at_15_8_d_over_t() {
    for (d, t1) in [(0.7, 2.0), (-0.3, 0.5), (1.3, 7.0)] {
        let tr = trajectory(
            Interpolation::Quintic,
            0.01,
            vec![
                point(1.0, &[0.2, 0.5]),
                point(1.0 + t1, &[0.2 + d, 0.5 - d]),
            ],
        );
        let p = Interpolated::new(&tr);
        let mid = p.state(1.0 + 0.5 * t1);
        let peak = 15.0 / 8.0 * d / t1;
        assert!(
            (mid.velocity[0] - peak).abs() <= 1e-12 * peak.abs(),
            "{mid:?}"
        );
        assert!(
            (mid.velocity[1] + peak).abs() <= 1e-12 * peak.abs(),
            "{mid:?}"
        );
        assert!(mid.acceleration[0].abs() <= 1e-12 * peak.abs() / t1);
        // no sample of a fine sweep is faster (a maximum, not just a stationary point)
        for i in 0..=1000 {
            let v = p.state(1.0 + t1 * i as f64 / 1000.0).velocity[0];
            assert!(v.abs() <= peak.abs() * (1.0 + 1e-12));
        }
    }
}

/// Cubic and quintic segments meet their end conditions: on a two-point path (so that both
/// ends are on the one segment; t_end belongs to the last segment) with random positions,
/// velocities, accelerations and durations, the state at both ends is the waypoints', to
/// 1e-9 of the scale (positions ~1 m, rates ~1 per s, T from 0.2 s to 5 s: the polynomial's
/// terms are of size up to ~100 before they cancel, each with a relative rounding of 1e-16).
/// A linear segment has the slope as its velocity and no acceleration.
#[test]
fn cubic_and_quintic_meet_their_end_conditions() {
    let mut rng = Rng(3);
    for case in 0..300 {
        let kind = [Interpolation::Cubic, Interpolation::Quintic][case % 2];
        let t0 = rng.range(-2.0, 2.0);
        let t1 = t0 + rng.range(0.2, 5.0);
        let mut w0 = point(t0, &rng.vector::<3>(-1.0, 1.0));
        let mut w1 = point(t1, &rng.vector::<3>(-1.0, 1.0));
        w0.velocity = Some(rng.vector::<3>(-1.0, 1.0).to_vec());
        w1.velocity = Some(rng.vector::<3>(-1.0, 1.0).to_vec());
        if kind == Interpolation::Quintic {
            w0.acceleration = Some(rng.vector::<3>(-1.0, 1.0).to_vec());
            w1.acceleration = Some(rng.vector::<3>(-1.0, 1.0).to_vec());
        }
        let want = |w: &Waypoint| {
            let z = vec![0.0; 3];
            (
                w.pose.clone(),
                w.velocity.clone().unwrap(),
                w.acceleration.clone().unwrap_or(z),
            )
        };
        let tr = trajectory(kind, 0.1, vec![w0.clone(), w1.clone()]);
        cdpr::motion::validate(&tr, Platform::Rigid).unwrap();
        let p = Interpolated::new(&tr);
        for (t, w) in [(t0, &w0), (t1, &w1)] {
            let s = p.state(t);
            let (pose, vel, acc) = want(w);
            for a in 0..3 {
                assert!((s.pose[a] - pose[a]).abs() < 1e-9, "{kind:?} {s:?} {w:?}");
                assert!(
                    (s.velocity[a] - vel[a]).abs() < 1e-9,
                    "{kind:?} {s:?} {w:?}"
                );
                if kind == Interpolation::Quintic {
                    assert!((s.acceleration[a] - acc[a]).abs() < 1e-9, "{s:?} {w:?}");
                }
            }
        }
    }
    let tr = trajectory(
        Interpolation::Linear,
        0.5,
        vec![
            point(0.0, &[0.0, 1.0]),
            point(1.0, &[1.0, 1.0]),
            point(2.0, &[1.0, 3.0]),
        ],
    );
    let p = Interpolated::new(&tr);
    // a sample on the interior waypoint uses the segment that starts there
    let s = p.state(1.0);
    assert_eq!(
        (s.pose, s.velocity, s.acceleration),
        ([1.0, 1.0, 0.0], [0.0, 2.0, 0.0], [0.0; 3])
    );
    assert_eq!(p.state(0.5).velocity, [1.0, 0.0, 0.0]);
}

#[test]
fn samples_are_t0_plus_i_dt_below_t_end_then_t_end() {
    use cdpr::motion::sample_times;
    assert_eq!(
        sample_times(0.0, 1.0, 0.25),
        vec![0.0, 0.25, 0.5, 0.75, 1.0]
    );
    assert_eq!(
        sample_times(1.0, 2.0, 0.3),
        vec![1.0, 1.0 + 0.3, 1.0 + 2.0 * 0.3, 1.0 + 3.0 * 0.3, 2.0]
    );
    assert_eq!(sample_times(0.0, 0.1, 1.0), vec![0.0, 0.1]);
    let d = presets::payload_3b_move();
    let m = Motion::new(&d, None).unwrap();
    assert_eq!(m.times().len(), 201);
    assert_eq!(Motion::new(&d, Some(0.3)).unwrap().times().len(), 8);
}

// ---------------------------------------------------------------------------------------
// kinematics and dynamics along a path

/// rigid8p-load with a 5 kg mass off centre moving and turning on a quintic path with
/// velocities at an interior waypoint.
fn moving_rigid() -> Design {
    let mut d = with_mass(
        presets::rigid_parallelogram_load(),
        5.0,
        Some(0.02),
        Some([0.04, 0.0]),
    );
    let mut mid = point(1.0, &[0.5, 0.55, 0.15]);
    mid.velocity = Some(vec![0.2, 0.05, -0.3]);
    d.trajectory = Some(trajectory(
        Interpolation::Quintic,
        0.05,
        vec![
            point(0.0, &[0.3, 0.35, -0.1]),
            mid,
            point(2.0, &[0.65, 0.6, 0.1]),
        ],
    ));
    d
}

/// q̇ = C l̇ against central differences of q = C l: (q(t + h) - q(t - h)) / 2h differs from
/// q̇(t) by h^2 q'''/6 plus rounding 2^-52 |q| / h. With h = 1e-5 s, |q| ~ 2 m and |q'''| well
/// below 100 m/s^3 on this path, both are below 1e-9 m/s; the tolerance is 1e-7 m/s. Samples
/// within h of a waypoint are skipped (the third derivative jumps there).
#[test]
fn actuator_speeds_are_the_derivative_of_actuator_lengths() {
    for d in [moving_rigid(), presets::payload_3b_move()] {
        let m = Motion::new(&d, None).unwrap();
        let mut w = Scratchpad::new();
        let (mut q_plus, mut q_minus) = (vec![], vec![]);
        let h = 1e-5;
        let knots: Vec<f64> = d
            .trajectory
            .as_ref()
            .unwrap()
            .points
            .iter()
            .map(|p| p.t)
            .collect();
        let mut checked = 0;
        for &t in m.times() {
            if knots.iter().any(|k| (k - t).abs() <= 2.0 * h) {
                continue;
            }
            for (dt, q) in [(h, &mut q_plus), (-h, &mut q_minus)] {
                m.sample(t + dt, &mut w);
                *q = w.sample.actuator_lengths[..m.actuators()].to_vec();
            }
            m.sample(t, &mut w);
            assert!(w.sample.defined);
            for i in 0..m.actuators() {
                let fd = (q_plus[i] - q_minus[i]) / (2.0 * h);
                let qd = w.sample.actuator_speeds[i];
                assert!((fd - qd).abs() < 1e-7, "t {t}, actuator {i}: {qd} vs {fd}");
            }
            checked += 1;
        }
        assert!(checked > 20);
    }
}

/// The tensions at each sample are `cdpr pose`'s (statics::pose_forces) for the same pose
/// and required wrench. At rest (the waypoints of a quintic path, where v = a = 0 exactly)
/// the required wrench is the static one and the tensions are equal to the bit. While moving,
/// a massless copy of the design whose load is minus the sample's required wrench (force, and
/// the moment as `load.moment`) gives them to 1e-9 N: the moment row goes through
/// (w L) / L, a rounding or two of 50 N numbers, which the QP carries on.
#[test]
fn tensions_at_each_sample_are_the_pose_commands() {
    let mut d = moving_rigid();
    // at rest at t = 0 and t = 2 (the starts of segments from rest waypoints)
    let tr = d.trajectory.as_mut().unwrap();
    tr.points.push(point(3.0, &[0.4, 0.6, -0.2]));
    let m = Motion::new(&d, Some(0.1)).unwrap();
    let robot = Robot::new(&d).unwrap();
    let spec = ForceSpec::new(&d).unwrap().unwrap();
    let l = d.characteristic_length();
    let mut w = Scratchpad::new();
    let (mut exact, mut moving) = (0, 0);
    for &t in m.times() {
        m.sample(t, &mut w);
        let s = &w.sample;
        let [x, y, phi] = s.state.pose;
        let at_rest = s.state.velocity == [0.0; 3] && s.state.acceleration == [0.0; 3];
        let (got, want) = if at_rest {
            let p = pose_forces(&robot, &spec, &robot.analyse(x, y, phi).unwrap(), phi);
            assert_eq!(s.capacity_margin, pose_margin(&robot, x, y, phi));
            exact += 1;
            (s.tensions.map(|t| t[..4].to_vec()), p.tensions)
        } else {
            let [ax, ay, alpha] = s.state.acceleration;
            let r = spec.required_moving(phi, s.state.velocity[2], [ax, ay], alpha);
            let mut fixed = d.clone();
            let f = fixed.forces.as_mut().unwrap();
            (f.mass, f.gravity) = (None, None);
            f.load.force = [-r.centre[0], -r.centre[1]];
            f.load.at = None;
            f.load.moment = Some(-r.centre[2] * l);
            let rf = Robot::new(&fixed).unwrap();
            let sf = ForceSpec::new(&fixed).unwrap().unwrap();
            let p = pose_forces(&rf, &sf, &rf.analyse(x, y, phi).unwrap(), phi);
            moving += 1;
            (s.tensions.map(|t| t[..4].to_vec()), p.tensions)
        };
        match (got, want) {
            (Some(a), Some(b)) if at_rest => assert_eq!(a, b, "t {t}"),
            (Some(a), Some(b)) => {
                for (u, v) in a.iter().zip(&b) {
                    assert!((u - v).abs() < 1e-9, "t {t}: {a:?} {b:?}");
                }
            }
            (a, b) => assert_eq!(a.is_some(), b.is_some(), "t {t}"),
        }
    }
    assert!(exact >= 2 && moving > 10, "{exact} {moving}");
}

/// The dynamics wrench of a rotating offset mass, by hand: a platform turning in place about
/// its reference point (p fixed) with com = (d, 0) at phi = 0 has r = (d, 0),
/// a_com = (-omega^2 d, alpha d), so the cables must supply f = m a_com - m g and the moment
/// I alpha + d m (alpha d - g_y) = (I + m d^2) alpha - d m g_y (the parallel-axis theorem).
/// And on the moving path, the force against m (a_com - g) with a_com the second central
/// difference of the centre of mass p + R(phi) com (h = 1e-4 s: error h^2/12 |p''''| + 4 eps
/// |p| / h^2 < 1e-6 m/s^2; tolerance 1e-5 N for 5 kg).
#[test]
fn the_dynamics_wrench_of_a_rotating_offset_mass_by_hand() {
    let (m, i, dd) = (5.0, 0.02, 0.04);
    let d = moving_rigid();
    let spec = ForceSpec::new(&d).unwrap().unwrap();
    let l = d.characteristic_length();
    let tol = spec.required(0.0).half;
    for (omega, alpha) in [(2.0, 0.0), (0.0, 3.0), (-1.5, 4.0)] {
        let r = spec.required_moving(0.0, omega, [0.0, 0.0], alpha);
        let want = [
            -m * omega * omega * dd,
            m * alpha * dd + m * G,
            ((i + m * dd * dd) * alpha + dd * m * G) / l,
        ];
        for a in 0..3 {
            assert!((r.centre[a] - want[a]).abs() < 1e-12, "{r:?} {want:?}");
        }
        assert_eq!(r.half, tol);
    }
    let motion = Motion::new(&d, Some(0.1)).unwrap();
    let path = motion.interpolation();
    let com = |t: f64| {
        let s = path.state(t);
        let [x, y, phi] = s.pose;
        [x + phi.cos() * dd, y + phi.sin() * dd]
    };
    let h = 1e-4;
    for &t in motion.times() {
        if [0.0, 1.0, 2.0]
            .iter()
            .any(|k: &f64| (k - t).abs() <= 2.0 * h)
        {
            continue;
        }
        let (a, b, c) = (com(t - h), com(t), com(t + h));
        let acc = [0, 1].map(|k| (a[k] - 2.0 * b[k] + c[k]) / (h * h));
        let s = path.state(t);
        let r = spec.required_moving(
            s.pose[2],
            s.velocity[2],
            [s.acceleration[0], s.acceleration[1]],
            s.acceleration[2],
        );
        assert!(
            (r.centre[0] - m * acc[0]).abs() < 1e-5,
            "t {t}: {r:?} {acc:?}"
        );
        assert!(
            (r.centre[1] - m * (acc[1] + G)).abs() < 1e-5,
            "t {t}: {r:?} {acc:?}"
        );
    }
}

/// A path at rest at grid poses gives the static maps' values there: payload3b-move's robot
/// on a linear path through cell centres sampled at its waypoints (a linear path has no
/// acceleration, so a point mass's required wrench is the static one), and rigid8p-load with
/// a mass holding still at cell centres. Margins are the maps' f32 bits, feasibility and
/// closure equal.
#[test]
fn a_static_path_equals_the_static_maps_at_its_poses() {
    for mut d in [
        presets::payload_3b_move(),
        with_mass(
            presets::rigid_parallelogram_load(),
            5.0,
            Some(0.1),
            Some([0.04, 0.0]),
        ),
    ] {
        (d.workspace.nx, d.workspace.ny) = (16, 12);
        let robot = Robot::new(&d).unwrap();
        let g = Grid::of(&robot);
        let (maps, _) = grid::evaluate(&robot, &g);
        let cells: Vec<(usize, usize)> = (0..12).map(|c| (c % 16 * 3 % 16, c * 5 % 12)).collect();
        let rigid = d.platform == Platform::Rigid;
        let mut points = vec![];
        for (c, &(ix, iy)) in cells.iter().enumerate() {
            let (x, y) = (g.x_at(ix), g.y_at(iy));
            let pose = if rigid { vec![x, y, g.phi] } else { vec![x, y] };
            points.push(point(2.0 * c as f64, &pose));
            if rigid {
                // hold still: the same pose again (a quintic at rest between equal poses)
                points.push(point(2.0 * c as f64 + 1.0, &pose));
            }
        }
        let kind = if rigid {
            Interpolation::Quintic
        } else {
            Interpolation::Linear
        };
        d.trajectory = Some(trajectory(kind, 1.0, points));
        let m = Motion::new(&d, None).unwrap();
        let path = m.run();
        let mut seen = 0;
        for i in 0..path.len() {
            let t = path.t[i];
            let c = (t / 2.0).floor() as usize;
            if t != (2 * c) as f64 || c >= cells.len() {
                continue;
            }
            let q = cells[c].1 * 16 + cells[c].0;
            let margin = path.capacity_margin[i].map_or(f32::NAN, |v| v as f32);
            assert_eq!(margin.to_bits(), maps.capacity_margin[q].to_bits(), "t {t}");
            assert_eq!(path.wrench_feasible[i], Some(maps.wrench_feasible[q] == 1));
            assert_eq!(path.wrench_closure[i], maps.wrench_closure[q] == 1);
            seen += 1;
        }
        assert_eq!(seen, cells.len());
    }
}

// ---------------------------------------------------------------------------------------
// infeasible intervals

/// The infeasible runs of a dense sampling: [first, last] infeasible time of each run.
fn runs(m: &Motion, dt: f64) -> Vec<[f64; 2]> {
    let (t0, t1) = (m.interpolation().start(), m.interpolation().end());
    let n = ((t1 - t0) / dt).round() as usize;
    let mut w = Scratchpad::new();
    let (mut out, mut open): (Vec<[f64; 2]>, bool) = (vec![], false);
    for i in 0..=n {
        let t = t0 + (t1 - t0) * i as f64 / n as f64;
        let bad = m.infeasible_at(t, &mut w);
        match (bad, open) {
            (true, false) => out.push([t, t]),
            (true, true) => out.last_mut().unwrap()[1] = t,
            _ => {}
        }
        open = bad;
    }
    out
}

/// What the README states, checked against a sampling 100 times finer: every excursion longer
/// than the time step (so containing a sample) is found, each reported boundary is within one
/// fine step plus 1e-9 of the duration of the fine sampling's, and each reported end is an
/// infeasible time with a feasible one within 1e-9 of the duration (outside the path's ends).
#[test]
fn interval_boundaries_against_a_sampling_100_times_finer() {
    let mut designs = vec![presets::payload_3b_move()];
    // the same robot on a path with several excursions: up and down the right side, fast
    let mut d = presets::payload_3b_move();
    d.trajectory = Some(trajectory(
        Interpolation::Cubic,
        0.02,
        vec![
            point(0.0, &[0.5, 0.5]),
            point(0.4, &[0.85, 0.8]),
            point(0.7, &[0.15, 0.8]),
            point(1.0, &[0.5, 0.1]),
            point(1.5, &[0.5, 0.5]),
        ],
    ));
    designs.push(d);
    for d in designs {
        let dt = d.trajectory.as_ref().unwrap().time_step;
        let m = Motion::new(&d, None).unwrap();
        let path = m.run();
        let fine = runs(&m, dt / 100.0);
        let duration = path.duration();
        let tol = 1e-9 * duration;
        assert!(!path.infeasible.is_empty());
        let mut w = Scratchpad::new();
        for iv in &path.infeasible {
            assert!(m.infeasible_at(iv[0], &mut w) && m.infeasible_at(iv[1], &mut w));
            if iv[0] > path.t[0] {
                assert!(!m.infeasible_at(iv[0] - 1.01 * tol, &mut w), "{iv:?}");
            }
            if iv[1] < duration + path.t[0] {
                assert!(!m.infeasible_at(iv[1] + 1.01 * tol, &mut w), "{iv:?}");
            }
        }
        let mut checked = 0;
        for f in fine.iter().filter(|f| f[1] - f[0] > dt) {
            checked += 1;
            let found = path
                .infeasible
                .iter()
                .find(|iv| iv[0] <= f[1] && f[0] <= iv[1]);
            let iv = found.unwrap_or_else(|| panic!("{f:?} missed: {:?}", path.infeasible));
            for e in 0..2 {
                assert!((iv[e] - f[e]).abs() <= dt / 100.0 + tol, "{iv:?} vs {f:?}");
            }
        }
        assert!(checked >= 1, "{fine:?}");
        println!("{} intervals, fine runs {fine:?}", path.infeasible.len());
    }
}

// ---------------------------------------------------------------------------------------
// the command

fn json(s: &str) -> serde_json::Value {
    serde_json::from_str(s).unwrap()
}

#[test]
fn the_command_writes_json_and_csv_of_the_fixed_shape() {
    let d = presets::payload_3b_move().to_json();
    let (code, out, err) = cdpr(&["motion", "-"], &d);
    assert_eq!((code, err.as_str()), (0, ""));
    let v = json(&out);
    let samples = v["samples"].as_array().unwrap();
    assert_eq!(samples.len(), 201);
    let keys = [
        "t",
        "pose",
        "velocity",
        "acceleration",
        "lengths",
        "actuator_lengths",
        "actuator_speeds",
        "tensions",
        "tension_margin",
        "capacity_margin",
        "wrench_feasible",
        "wrench_closure",
        "interference",
        "platform_crossing",
    ];
    let s = samples[50].as_object().unwrap();
    for k in keys {
        assert!(s.contains_key(k), "{k}");
    }
    assert_eq!(s.len(), keys.len());
    assert_eq!(s["pose"].as_array().unwrap().len(), 2);
    assert_eq!(s["lengths"].as_array().unwrap().len(), 8);
    assert_eq!(s["actuator_speeds"].as_array().unwrap().len(), 4);
    let iv = v["infeasible"].as_array().unwrap();
    assert_eq!(iv.len(), 1);
    let [a, b] = [0, 1].map(|e| iv[0][e].as_f64().unwrap());
    assert!(
        (a - 1.664).abs() < 1e-3 && (b - 1.770).abs() < 1e-3,
        "{a} {b}"
    );
    assert_eq!(v["summary"]["samples"], 201);
    assert_eq!(v["summary"]["actuators"].as_array().unwrap().len(), 4);
    // at t = 1.7 s the path is infeasible: no tensions
    assert!(samples[170]["tensions"].is_null());
    assert_eq!(samples[170]["wrench_feasible"], false);

    let (code, csv, _) = cdpr(&["motion", "-", "--csv", "--dt", "0.5"], &d);
    assert_eq!(code, 0);
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines[0],
        "t,x,y,phi,vx,vy,omega,ax,ay,alpha,l1,l2,l3,l4,l5,l6,l7,l8,q1,q2,q3,q4,qdot1,qdot2,\
         qdot3,qdot4,tau1,tau2,tau3,tau4,tension_margin,capacity_margin,wrench_feasible,\
         interference_free"
    );
    assert_eq!(lines.len(), 1 + 5);
    for l in &lines[1..] {
        assert_eq!(l.split(',').count(), 34, "{l}");
    }
    assert!(
        lines[1].starts_with("0,0.15,0.1,0,0,0,0,0,0,0,"),
        "{}",
        lines[1]
    );
    assert!(lines[5].starts_with("2,0.85,"), "{}", lines[5]);
    // the CSV's numbers are the JSON's
    let (_, out, _) = cdpr(&["motion", "-", "--dt", "0.5"], &d);
    let v = json(&out);
    let cells: Vec<f64> = lines[3].split(',').map(|c| c.parse().unwrap()).collect();
    assert_eq!(
        cells[18],
        v["samples"][2]["actuator_lengths"][0].as_f64().unwrap()
    );
    assert_eq!(cells[26], v["samples"][2]["tensions"][0].as_f64().unwrap());
}

/// Without forces: tensions and margins null, wrench_feasible null (empty in CSV), the
/// intervals from wrench closure and interference.
#[test]
fn the_command_without_forces_uses_wrench_closure() {
    let mut d = presets::rigid_parallelogram();
    d.trajectory = Some(trajectory(
        Interpolation::Cubic,
        0.1,
        vec![point(0.0, &[0.3, 0.3, 0.0]), point(1.0, &[0.7, 0.6, 0.3])],
    ));
    let (code, out, err) = cdpr(&["motion", "-"], d.to_json());
    assert_eq!((code, err.as_str()), (0, ""));
    let v = json(&out);
    let s = &v["samples"][3];
    assert!(s["tensions"].is_null() && s["capacity_margin"].is_null());
    assert!(s["wrench_feasible"].is_null());
    assert_eq!(s["pose"].as_array().unwrap().len(), 3);
    // rigid8p's crossed pairs share a layer: they touch at every pose (README)
    assert!(!s["interference"].as_array().unwrap().is_empty());
    assert_eq!(v["infeasible"], serde_json::json!([[0.0, 1.0]]));
    let (_, csv, _) = cdpr(&["motion", "-", "--csv"], d.to_json());
    let row: Vec<&str> = csv.lines().nth(2).unwrap().split(',').collect();
    // t, pose, velocity, acceleration; l (k = 8); q, qdot, tau (m = 4); four more
    assert_eq!(row.len(), 10 + 8 + 3 * 4 + 4);
    assert_eq!(&row[row.len() - 6..], ["", "", "", "", "", "0"]);
}

/// Bad paths: (design file, extra arguments, the field that starts the message, a word of it).
fn bad_paths() -> Vec<(String, Vec<&'static str>, &'static str, &'static str)> {
    let base = presets::payload_3b_move();
    let edit = |f: &dyn Fn(&mut serde_json::Value)| {
        let mut v: serde_json::Value = serde_json::from_str(&base.to_json()).unwrap();
        f(&mut v);
        v.to_string()
    };
    let cases: Vec<(String, Vec<&'static str>, &'static str, &'static str)> = vec![
        (
            edit(&|v| {
                v["trajectory"]["points"]
                    .as_array_mut()
                    .unwrap()
                    .truncate(1)
            }),
            vec![],
            "trajectory.points:",
            "at least two",
        ),
        (
            edit(&|v| v["trajectory"]["points"][1]["t"] = 0.0.into()),
            vec![],
            "trajectory.points[1].t:",
            "strictly increasing",
        ),
        (
            edit(&|v| v["trajectory"]["points"][2]["pose"] = serde_json::json!([0.5, 0.5, 0.1])),
            vec![],
            "trajectory.points[2].pose:",
            "give 2",
        ),
        (
            edit(&|v| v["trajectory"]["time_step"] = 0.0.into()),
            vec![],
            "trajectory.time_step:",
            "positive",
        ),
        (
            edit(&|v| v["trajectory"]["time_step"] = 1e-7.into()),
            vec![],
            "trajectory.time_step:",
            "20000001 samples",
        ),
        (base.to_json(), vec!["--dt", "0"], "--dt:", "positive"),
        (base.to_json(), vec!["--dt", "-1"], "--dt:", "positive"),
        (
            base.to_json(),
            vec!["--dt", "1e-9"],
            "--dt:",
            "samples, more than the cap of 1000000",
        ),
        (
            edit(&|v| {
                v["trajectory"]["interpolation"] = "linear".into();
                v["trajectory"]["points"][1]["velocity"] = serde_json::json!([0.1, 0.0]);
            }),
            vec![],
            "trajectory.points[1].velocity:",
            "linear",
        ),
        (
            edit(&|v| v["trajectory"]["points"][1]["acceleration"] = serde_json::json!([0.1, 0.0]))
                .replace("quintic", "cubic"),
            vec![],
            "trajectory.points[1].acceleration:",
            "quintic",
        ),
        (
            edit(&|v| v["forces"]["mass"]["mass"] = (-5.0).into()),
            vec![],
            "forces.mass.mass:",
            "above 0",
        ),
        (
            base.to_json().replacen("0.85", "NaN", 1),
            vec![],
            "trajectory.points[1].pose",
            "NaN",
        ),
        (
            edit(&|v| {
                v.as_object_mut().unwrap().remove("trajectory");
            }),
            vec![],
            "trajectory:",
            "missing",
        ),
    ];
    cases
}

#[test]
fn the_command_refuses_bad_paths_naming_the_field() {
    let base = presets::payload_3b_move();
    let cases = bad_paths();
    for (text, extra, field, word) in cases {
        let mut args = vec!["motion", "-"];
        args.extend(extra);
        let (code, out, err) = cdpr(&args, &text);
        assert_eq!(code, 2, "{field}: {out}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.starts_with(&format!("cdpr: {field}")), "{err}");
        assert!(err.contains(word), "{err} (wanted {word})");
    }
    // the interference report's type is the pose command's
    let _ = (Interference::new(&base).unwrap(), Report::new());
}
