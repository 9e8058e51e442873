#![cfg(not(target_arch = "wasm32"))]
//! Synthesis (issue 17): the certificate's soundness against the per-pose margin at 10^5
//! random poses, a symmetric case solved by a one-parameter brute force, determinism across
//! thread counts, the fixed design returned as it is, `any` against a fixed C, the section's
//! refusals.

use cdpr::design::{Forces, Load, PerActuator, TensionBounds, Tolerance};
use cdpr::grid::pose_margin;
use cdpr::synthesis::rng::Rng;
use cdpr::synthesis::spec::{
    Actuators, Box2, Budget, Objective, Region, Require, Synthesis, TransmissionChoice,
    TransmissionKind,
};
use cdpr::synthesis::{Options, Synthesized, assess, synthesize};
use cdpr::{Cable, Design, Platform, Robot, presets};

/// A section with zero-width boxes at the design's anchors, its C fixed.
fn fixed_section(d: &Design, region: Region, objective: Objective) -> Synthesis {
    Synthesis {
        region,
        anchors: d.cables.iter().map(|c| Box2::point(c.base)).collect(),
        platform: None,
        actuators: None,
        transmission: TransmissionChoice::Kind(TransmissionKind::Fixed),
        objective: Some(objective),
        require: Require::default(),
        budget: Some(Budget { evaluations: 100 }),
        seed: 0,
    }
}

fn forces(tmin: f64, tmax: f64, load: [f64; 2], tol: [f64; 2], moment: Option<f64>) -> Forces {
    Forces {
        mass: None,
        gravity: None,
        tension: TensionBounds {
            min: PerActuator::Uniform(tmin),
            max: PerActuator::Uniform(tmax),
        },
        load: Load {
            force: load,
            at: None,
            moment: None,
        },
        tolerance: Tolerance { force: tol, moment },
    }
}

/// A random design in the unit frame: k cables on the frame's edges, each on a random
/// actuator (every actuator used), random tensions and load, and a random region inside.
fn random_design(r: &mut Rng, rigid: bool) -> Design {
    let k = 4 + r.below(5);
    let m = 3 + r.below(2);
    let mut d = if rigid {
        presets::rigid_parallelogram()
    } else {
        presets::fig3b()
    };
    d.cables = (0..k)
        .map(|j| {
            let t = r.unit();
            // cable j on edge j mod 4: every edge has a cable
            let base = match j % 4 {
                0 => [t, 1.0],
                1 => [1.0, t],
                2 => [t, 0.0],
                _ => [0.0, t],
            };
            Cable {
                base,
                platform: rigid.then(|| [r.uniform(-0.06, 0.06), r.uniform(-0.06, 0.06)]),
                layer: 0,
            }
        })
        .collect();
    let mut a: Vec<usize> = (0..k).map(|j| if j < m { j } else { r.below(m) }).collect();
    for j in (1..k).rev() {
        a.swap(j, r.below(j + 1));
    }
    d.transmission = (0..m)
        .map(|i| (0..k).map(|j| (a[j] == i) as u8).collect())
        .collect();
    let tmax = r.uniform(50.0, 150.0);
    let tmin = if r.below(2) == 0 {
        0.0
    } else {
        r.uniform(0.0, 0.5)
    };
    d.forces = Some(forces(
        tmin,
        tmax,
        [r.uniform(-1.0, 1.0), -r.uniform(0.0, 2.0)],
        [r.uniform(0.0, 0.3), r.uniform(0.0, 0.3)],
        rigid.then(|| r.uniform(0.0, 0.05)),
    ));
    d.characteristic_length = rigid.then_some(0.1);
    let (w, h) = (r.uniform(0.05, 0.3), r.uniform(0.05, 0.3));
    let (x0, y0) = (r.uniform(0.25, 0.75 - w), r.uniform(0.25, 0.75 - h));
    let phi = rigid.then(|| {
        let p0 = r.uniform(-0.2, 0.1);
        [p0, p0 + r.uniform(0.0, 0.2)]
    });
    let region = Region {
        x: [x0, x0 + w],
        y: [y0, y0 + h],
        phi_range: phi,
    };
    d.synthesis = Some(fixed_section(&d, region, Objective::Capacity));
    d
}

/// Soundness: wherever the certificate claims a lower bound, the per-pose capacity margin of
/// `cdpr::forces` (an independent code path: the robot's own columns) is at least that bound
/// at 10^5 random poses of the region. No tolerance: the bound subtracts a slack of 1e-10 of
/// the force scale, far above the last-bit differences between the two code paths.
#[test]
fn the_certified_bound_is_never_above_the_margin_at_random_poses() {
    let mut r = Rng::new(17);
    let opts = Options {
        max_boxes: 4000,
        ..Options::default()
    };
    let (mut bounded, mut positive) = (0, 0);
    for case in 0..24 {
        let d = random_design(&mut r, case % 3 == 2);
        let (_, cert) = assess(&d, &opts).unwrap();
        println!(
            "case {case}: k {}, m {}, certified {}, bound {:?}, sampled {}",
            d.cable_count(),
            d.actuator_count(),
            cert.certified,
            cert.lower_bound,
            cert.sampled_min
        );
        let Some(bound) = cert.lower_bound else {
            assert!(!cert.certified && cert.boxes_failed > 0, "{cert:?}");
            continue;
        };
        bounded += 1;
        positive += (bound > 0.0) as usize;
        assert!(bound <= cert.sampled_min, "{bound} > {}", cert.sampled_min);
        let robot = Robot::new(&d).unwrap();
        let s = d.synthesis.as_ref().unwrap();
        let phi = s.phi_range(&d);
        let mut worst = f64::INFINITY;
        for _ in 0..100_000 {
            let (x, y) = (
                r.uniform(s.region.x[0], s.region.x[1]),
                r.uniform(s.region.y[0], s.region.y[1]),
            );
            let f = r.uniform(phi[0], phi[1]);
            match pose_margin(&robot, x, y, f) {
                Some(v) => worst = worst.min(v),
                None => assert!(
                    bound <= 0.0,
                    "undefined margin at ({x}, {y}, {f}) under bound {bound}"
                ),
            }
        }
        assert!(
            bound <= worst,
            "case {case}: bound {bound} above the margin {worst}"
        );
    }
    // the cases exercise the claim: many are bounded, some positively
    assert!(
        bounded >= 6 && positive >= 3,
        "{bounded} bounded, {positive} positive"
    );
}

/// The wrench-closure certificate, the same check against the scale-free margin computed
/// from the robot's own per-pose analysis (wrench closure where the bound is positive).
#[test]
fn a_positive_wcw_bound_means_wrench_closure_at_random_poses() {
    let mut d = presets::fig4b();
    let region = Region {
        x: [0.3, 0.7],
        y: [0.25, 0.6],
        phi_range: None,
    };
    d.synthesis = Some(fixed_section(&d, region, Objective::Wcw));
    let (value, cert) = assess(&d, &Options::default()).unwrap();
    assert!(cert.certified && value > 0.0, "{cert:?}");
    let bound = cert.lower_bound.unwrap();
    // by hand: at the centre (0.5, 0.5) of the square the four directions are 90 degrees
    // apart (margin pi/2); anywhere else less, so the bound sits below pi/2
    assert!(bound > 0.0 && bound < std::f64::consts::FRAC_PI_2);
    let robot = Robot::new(&d).unwrap();
    let mut r = Rng::new(5);
    for _ in 0..100_000 {
        let (x, y) = (r.uniform(0.3, 0.7), r.uniform(0.25, 0.6));
        assert!(robot.indices_at(x, y, 0.0).wrench_closure, "({x}, {y})");
        // the margin itself from the unit vectors: pi - widest gap
        let mut a: Vec<f64> = d
            .cables
            .iter()
            .map(|c| (c.base[1] - y).atan2(c.base[0] - x))
            .collect();
        a.sort_by(f64::total_cmp);
        let mut gap = a[0] + 2.0 * std::f64::consts::PI - a[3];
        for w in a.windows(2) {
            gap = gap.max(w[1] - w[0]);
        }
        assert!(std::f64::consts::PI - gap >= bound);
    }
}

fn small_budget(mut d: Design, evaluations: u64, seed: u64) -> Design {
    let s = d.synthesis.as_mut().unwrap();
    s.budget = Some(Budget { evaluations });
    s.seed = seed;
    d
}

/// The same seed gives the same design, bit for bit, on one thread and on two.
#[test]
fn the_search_is_deterministic_across_thread_counts() {
    let d = small_budget(presets::synth_3b(), 4000, 9);
    let run = |threads: usize| -> Synthesized {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let opts = Options {
            max_boxes: 2000,
            ..Options::default()
        };
        pool.install(|| synthesize(&d, &opts, None).unwrap())
    };
    let (a, b) = (run(1), run(2));
    assert_eq!(a.design, b.design);
    assert_eq!(a.objective.to_bits(), b.objective.to_bits());
    assert_eq!(a.top, b.top);
    assert_eq!(a.certificate, b.certificate);
    assert!(a.evaluations <= 4000, "{}", a.evaluations);
}

/// A fixed C with boxes of zero width: the input design comes back, with its margin (the
/// smallest per-pose margin of the robot over the 16 x 16 sample, ends included; 1e-12
/// relative for the order of the column sums).
#[test]
fn a_fixed_design_comes_back_with_its_margin() {
    let mut d = presets::payload_3b();
    let region = Region {
        x: [0.35, 0.65],
        y: [0.3, 0.6],
        phi_range: None,
    };
    d.synthesis = Some(fixed_section(&d, region, Objective::Capacity));
    let out = synthesize(&d, &Options::default(), None).unwrap();
    assert_eq!(out.design, d);
    let robot = Robot::new(&d).unwrap();
    let mut want = f64::INFINITY;
    for i in 0..16 {
        for j in 0..16 {
            let x = if i == 15 {
                0.65
            } else {
                0.35 + 0.3 * i as f64 / 15.0
            };
            let y = if j == 15 {
                0.6
            } else {
                0.3 + 0.3 * j as f64 / 15.0
            };
            want = want.min(pose_margin(&robot, x, y, 0.0).unwrap());
        }
    }
    assert!(
        (out.objective - want).abs() <= 1e-12 * want.abs(),
        "{} vs {want}",
        out.objective
    );
    assert!(out.evaluations <= 100);
    assert!(out.certificate.certified);
    // proved, and tight: the search for the bound stops within 1 % of the smallest value
    // met at a box centre, which is within 1 % of the grid's smallest here (2 % in all)
    let bound = out.certificate.lower_bound.unwrap();
    assert!(
        bound <= want && bound >= want - 0.02 * want.abs(),
        "{bound} vs {want}"
    );
}

/// The symmetric case: four cables, C = I, a point platform in the unit square with no load
/// and a symmetric tolerance box, a square region centred in the frame, each anchor free
/// along half of an edge next to its corner, the boxes a quarter turn apart. The requirement
/// is invariant under the quarter turn, so the best anchors found are (to the search's
/// precision) a quarter turn apart too: one parameter t. Brute force over t (2001 values)
/// gives the best symmetric design; the search must match it.
#[test]
fn the_symmetric_case_finds_the_symmetric_optimum() {
    let mut d = presets::fig4b();
    d.forces = Some(forces(1.0, 10.0, [0.0, 0.0], [1.0, 1.0], None));
    // cable 1 (0, 1): along the top edge x in [0, 0.5]; the others its quarter turns about
    // the centre: cable 2 (1, 1) down the right edge, 3 (1, 0) left along the bottom, 4 (0, 0)
    // up the left edge
    let boxes = vec![
        Box2 {
            x: [0.0, 0.5],
            y: [1.0, 1.0],
        },
        Box2 {
            x: [1.0, 1.0],
            y: [0.5, 1.0],
        },
        Box2 {
            x: [0.5, 1.0],
            y: [0.0, 0.0],
        },
        Box2 {
            x: [0.0, 0.0],
            y: [0.0, 0.5],
        },
    ];
    let at = |t: f64| [[t, 1.0], [1.0, 1.0 - t], [1.0 - t, 0.0], [0.0, t]];
    let region = Region {
        x: [0.35, 0.65],
        y: [0.35, 0.65],
        phi_range: None,
    };
    let mut s = fixed_section(&d, region, Objective::Capacity);
    s.anchors = boxes;
    s.budget = Some(Budget {
        evaluations: 20_000,
    });
    d.synthesis = Some(s);
    let value_at = |t: f64| {
        let mut e = d.clone();
        for (c, a) in e.cables.iter_mut().zip(at(t)) {
            c.base = a;
        }
        let quick = Options {
            max_boxes: 1,
            ..Options::default()
        };
        assess(&e, &quick).unwrap().0
    };
    let (mut bt, mut bv) = (0.0, f64::NEG_INFINITY);
    for i in 0..=2000 {
        let t = 0.5 * i as f64 / 2000.0;
        let v = value_at(t);
        if v > bv {
            (bt, bv) = (t, v);
        }
    }
    let out = synthesize(&d, &Options::default(), None).unwrap();
    // the search's objective is within 0.5 % of the symmetric brute force's (its t lies
    // within 2.5e-4 of the best; the margin moves by about its tension range times the turn
    // of the unit vectors, 10 N x 2.5e-4 / 0.35 m per metre, far below 0.5 %)
    assert!(
        out.objective >= bv - 5e-3 * bv.abs(),
        "{} < {bv} (t {bt})",
        out.objective
    );
    let got: Vec<[f64; 2]> = out.design.cables.iter().map(|c| c.base).collect();
    let ts = [got[0][0], 1.0 - got[1][1], 1.0 - got[2][0], got[3][1]];
    // symmetric: each anchor's parameter within 0.02 of the brute force's (the margin is
    // flat near its optimum, so the parameter is less precise than the value)
    for t in ts {
        assert!((t - bt).abs() < 0.02, "{ts:?} vs {bt}");
    }
}

/// `any` is never worse than the identity-like C (pairs of cables on one actuator) for the
/// same budget: the design's own C is always among those `any` evolves. The values are on
/// the same sample.
#[test]
fn any_is_not_worse_than_the_identity_like_fixed_c() {
    let mut d = presets::synth_3b();
    d.transmission = (0..4)
        .map(|i| (0..8).map(|j| (j / 2 == i) as u8).collect())
        .collect();
    for seed in [1, 2] {
        let mut fixed = small_budget(d.clone(), 20_000, seed);
        fixed.synthesis.as_mut().unwrap().transmission =
            TransmissionChoice::Kind(TransmissionKind::Fixed);
        let any = small_budget(d.clone(), 20_000, seed);
        let opts = Options {
            max_boxes: 1000,
            ..Options::default()
        };
        let f = synthesize(&fixed, &opts, None).unwrap();
        let a = synthesize(&any, &opts, None).unwrap();
        // the own C gets a DE run of its own within `any`; 1e-3 relative: both runs end on
        // the same optimum of that C, to the precision of a collapsed population
        assert!(
            a.objective >= f.objective - 1e-3 * f.objective.abs(),
            "seed {seed}: any {} < fixed {}",
            a.objective,
            f.objective
        );
    }
}

/// A range of actuators gives a Pareto front, sorted by actuators, each point better than
/// the one before.
#[test]
fn a_range_of_actuators_gives_a_pareto_front() {
    let mut d = small_budget(presets::synth_3b(), 6000, 3);
    d.synthesis.as_mut().unwrap().actuators = Some(Actuators::Range([3, 4]));
    let out = synthesize(
        &d,
        &Options {
            max_boxes: 1000,
            ..Options::default()
        },
        None,
    )
    .unwrap();
    let front = out.pareto.unwrap();
    assert!(!front.is_empty() && out.evaluations <= 6000);
    for w in front.windows(2) {
        assert!(w[0].actuators < w[1].actuators && w[0].objective < w[1].objective);
    }
    assert_eq!(front.last().unwrap().objective, out.objective);
}

/// An edit of a design.
type Edit = Box<dyn Fn(&mut Design)>;

fn s(d: &mut Design) -> &mut Synthesis {
    d.synthesis.as_mut().unwrap()
}

/// The refusals, each naming its field.
#[test]
fn bad_sections_are_refused_naming_the_field() {
    let base = presets::synth_3b();
    let field_of = |f: &dyn Fn(&mut Design)| {
        let mut d = base.clone();
        f(&mut d);
        d.validate().unwrap_err().field_name().map(str::to_string)
    };
    let cases: Vec<(&str, Edit)> = vec![
        (
            "synthesis.region.x",
            Box::new(|d| s(d).region.x = [0.5, 1.5]),
        ),
        (
            "synthesis.region.y",
            Box::new(|d| s(d).region.y = [0.5, 0.5]),
        ),
        (
            "synthesis.anchors[2].x",
            Box::new(|d| s(d).anchors[2].x = [0.8, 0.2]),
        ),
        (
            "synthesis.anchors[1].y[0]",
            Box::new(|d| s(d).anchors[1].y[0] = f64::NAN),
        ),
        (
            "synthesis.anchors",
            Box::new(|d| {
                s(d).anchors.pop();
            }),
        ),
        (
            "synthesis.actuators",
            Box::new(|d| s(d).actuators = Some(Actuators::Count(9))),
        ),
        (
            "synthesis.actuators",
            Box::new(|d| s(d).actuators = Some(Actuators::Count(0))),
        ),
        (
            "synthesis.actuators",
            Box::new(|d| s(d).actuators = Some(Actuators::Range([5, 3]))),
        ),
        (
            "synthesis.budget.evaluations",
            Box::new(|d| s(d).budget = Some(Budget { evaluations: 0 })),
        ),
        (
            "synthesis.budget.evaluations",
            Box::new(|d| {
                s(d).budget = Some(Budget {
                    evaluations: u64::MAX,
                })
            }),
        ),
        ("synthesis.objective", Box::new(|d| d.forces = None)),
        (
            "synthesis.region.phi_range",
            Box::new(|d| s(d).region.phi_range = Some([0.0, 0.1])),
        ),
        (
            "synthesis.platform",
            Box::new(|d| s(d).platform = Some(vec![])),
        ),
    ];
    for (want, f) in cases {
        assert_eq!(field_of(&*f).as_deref(), Some(want));
    }
    // and the section round-trips through the design file
    let text = base.to_json();
    assert_eq!(Design::from_json(&text).unwrap(), base);
    assert!(text.contains("\"synthesis\"") && base.platform == Platform::Point);
}

fn cdpr(args: &[&str], stdin: &str) -> (i32, String, String) {
    let args: Vec<String> = args.iter().map(|s| s.to_string()).collect();
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let code = cdpr::cli::run(&args, &mut stdin.as_bytes(), &mut out, &mut err);
    (
        code,
        String::from_utf8(out).unwrap(),
        String::from_utf8(err).unwrap(),
    )
}

/// `cdpr synth`: the JSON the issue fixes, reproducible for a seed; refusals exit 2 with
/// one line naming the field or argument.
#[test]
fn the_command_prints_the_fixed_json_and_refuses_bad_input() {
    let text = presets::synth_3b().to_json();
    let args = [
        "synth",
        "-",
        "--evaluations",
        "3000",
        "--seed",
        "4",
        "--top",
        "3",
        "--quiet",
    ];
    let (code, out, err) = cdpr(&args, &text);
    assert_eq!((code, err.as_str()), (0, ""));
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for key in [
        "design",
        "objective",
        "certificate",
        "evaluations",
        "seconds",
        "top",
    ] {
        assert!(v.get(key).is_some(), "{key} missing: {out}");
    }
    let c = &v["certificate"];
    for key in [
        "certified",
        "lower_bound",
        "boxes_proved",
        "boxes_failed",
        "boxes_undecided",
        "failed",
    ] {
        assert!(c.get(key).is_some(), "certificate.{key} missing");
    }
    assert!(v["evaluations"].as_u64().unwrap() <= 3000);
    assert_eq!(v["top"].as_array().unwrap().len(), 3);
    // the design printed is a design file with its section, and the run repeats
    let d = Design::from_json(&v["design"].to_string()).unwrap();
    assert!(d.synthesis.is_some());
    let (_, again, _) = cdpr(&args, &text);
    let w: serde_json::Value = serde_json::from_str(&again).unwrap();
    assert_eq!(v["design"], w["design"]);
    assert_eq!(v["objective"], w["objective"]);
    // refusals
    let mut bad = presets::synth_3b();
    s(&mut bad).region.x = [0.5, 2.0];
    let (code, out, err) = cdpr(&["synth", "-"], &bad.to_json());
    assert_eq!(code, 2);
    assert!(
        out.is_empty() && err.starts_with("cdpr: synthesis.region.x:"),
        "{err}"
    );
    assert_eq!(err.lines().count(), 1);
    let (code, _, err) = cdpr(&["synth", "-"], &presets::payload_3b().to_json());
    assert!(code == 2 && err.contains("synthesis: is missing"), "{err}");
    let (code, _, err) = cdpr(&["synth", "-", "--evaluations", "0"], &text);
    assert!(code == 2 && err.contains("--evaluations"), "{err}");
}
