//! The design explorer: counts against Stirling numbers, no duplicates up to relabelling,
//! the paper's designs found with the presets' indices, ranking on a case worked by hand,
//! shards and merge.
// native only: proptest and the bitmap backend do not build for wasm32, and `wasm-pack test`
// builds every file in tests/ for the browser
#![cfg(not(target_arch = "wasm32"))]

use approx::assert_relative_eq;
use cdpr::explore::{
    self, Candidate, Enumeration, Explorer, Filter, Index, Options, Rank, UNUSED, canonical,
    pareto_front, transmission_of,
};
use cdpr::grid::{self, AverageOver, Grid};
use cdpr::{Cable, Design, Robot, presets};
use std::collections::BTreeSet;

/// S(n, k) by the recurrence S(n, k) = k S(n-1, k) + S(n-1, k-1), independent of the crate.
fn stirling2(n: usize, k: usize) -> u64 {
    let mut s = vec![vec![0u64; k + 1]; n + 1];
    s[0][0] = 1;
    for i in 1..=n {
        for j in 1..=k.min(i) {
            s[i][j] = j as u64 * s[i - 1][j] + s[i - 1][j - 1];
        }
    }
    s[n][k]
}

fn binomial(n: usize, k: usize) -> u64 {
    (0..k).fold(1u64, |acc, i| acc * (n - i) as u64 / (i + 1) as u64)
}

#[test]
fn counts_are_stirling_numbers() {
    assert_eq!(stirling2(8, 3), 966);
    assert_eq!(stirling2(8, 4), 1701);
    assert_eq!(stirling2(12, 5), 1_379_400);
    for k in 1..=12 {
        for m in 1..=k {
            let e = Enumeration::new(k, m, false).unwrap();
            assert_eq!(e.count(), stirling2(k, m), "k={k} m={m}");
            // with cables left out: a subset of s cables used, partitioned into m blocks
            let unused = Enumeration::new(k, m, true).unwrap();
            let expected: u64 = (m..=k).map(|s| binomial(k, s) * stirling2(s, m)).sum();
            assert_eq!(unused.count(), expected, "unused k={k} m={m}");
        }
    }
    assert_eq!(Enumeration::new(8, 4, false).unwrap().count(), 1701);
    assert_eq!(Enumeration::new(12, 5, false).unwrap().count(), 1_379_400);
}

#[test]
fn too_many_actuators_or_candidates_are_refused() {
    let e = Enumeration::new(3, 4, false).unwrap_err().to_string();
    assert!(
        e.contains("m = 4 for 3 cables") && e.contains("from 1 to 3"),
        "{e}"
    );
    assert!(Enumeration::new(4, 0, false).is_err());
    let e = Enumeration::new(64, 32, false).unwrap_err().to_string();
    assert!(e.contains("2^53"), "{e}");
}

/// Every surjection of k cables onto m actuators, as the set of its blocks: the partitions.
fn brute_force_partitions(k: usize, m: usize, allow_unused: bool) -> BTreeSet<Vec<Vec<usize>>> {
    let base = m + allow_unused as usize;
    let mut out = BTreeSet::new();
    let total = base.pow(k as u32);
    for code in 0..total {
        let mut blocks = vec![Vec::new(); m];
        let mut c = code;
        for j in 0..k {
            let v = c % base;
            c /= base;
            if v < m {
                blocks[v].push(j);
            }
        }
        if blocks.iter().all(|b| !b.is_empty()) {
            blocks.sort();
            out.insert(blocks);
        }
    }
    out
}

fn blocks_of(a: &[u8], m: usize) -> Vec<Vec<usize>> {
    let mut blocks: Vec<Vec<usize>> = (0..m)
        .map(|i| (0..a.len()).filter(|&j| a[j] as usize == i).collect())
        .collect();
    blocks.sort();
    blocks
}

#[test]
fn no_duplicates_up_to_relabelling_and_nothing_missing() {
    for (k, m, unused) in [
        (5, 2, false),
        (6, 3, false),
        (7, 4, false),
        (5, 2, true),
        (6, 3, true),
    ] {
        let e = Enumeration::new(k, m, unused).unwrap();
        let mut seen = BTreeSet::new();
        for (i, a) in e.iter().enumerate() {
            // canonical form: rows ordered by their first cable, so relabelling gives itself
            assert_eq!(canonical(&transmission_of(&a, m)).unwrap(), a);
            assert_eq!(e.rank(&a), Some(i as u64));
            assert!(seen.insert(blocks_of(&a, m)), "duplicate {a:?}");
            assert!(
                a.iter()
                    .all(|&v| (v as usize) < m || (unused && v == UNUSED))
            );
        }
        assert_eq!(seen, brute_force_partitions(k, m, unused), "k={k} m={m}");
        assert_eq!(seen.len() as u64, e.count());
    }
}

#[test]
fn unrank_is_lexicographic_and_rank_refuses_non_candidates() {
    let e = Enumeration::new(4, 3, false).unwrap();
    let all: Vec<Vec<u8>> = e.iter().collect();
    let expected: Vec<Vec<u8>> = vec![
        vec![0, 0, 1, 2],
        vec![0, 1, 0, 2],
        vec![0, 1, 1, 2],
        vec![0, 1, 2, 0],
        vec![0, 1, 2, 1],
        vec![0, 1, 2, 2],
    ];
    assert_eq!(all, expected);
    assert_eq!(e.unrank(6), None);
    assert_eq!(e.rank(&[1, 0, 1, 2]), None); // not canonical
    assert_eq!(e.rank(&[0, 0, 0, 1]), None); // only 2 actuators
    assert_eq!(e.rank(&[0, 1, 2]), None); // wrong length
}

#[test]
fn shards_partition_the_enumeration() {
    let e = Enumeration::new(8, 4, false).unwrap();
    for n in [1u64, 2, 3, 7, 16, 1701, 2000] {
        let mut next = 0;
        for i in 0..n {
            let r = e.shard(i, n);
            assert_eq!(r.start, next, "n={n} i={i}");
            assert!(r.end >= r.start);
            // balanced: no slice longer than another by more than one
            assert!(r.end - r.start <= 1701u64.div_ceil(n));
            next = r.end;
        }
        assert_eq!(next, 1701);
    }
}

fn with_grid(mut d: Design, n: usize) -> Design {
    d.workspace.nx = n;
    d.workspace.ny = n;
    d
}

fn global_of(d: &Design) -> cdpr::GlobalIndices {
    let robot = Robot::new(d).unwrap();
    grid::global_indices(&robot, &Grid::of(&robot), AverageOver::Wcw)
}

/// The global indices summed pose by pose from [`Robot::indices_at`], row by row from y_min,
/// x fastest: the reference the explorer must match to the bit. (The grid's own kernel sums
/// in lanes, so it agrees to rounding only.)
fn per_pose_global(d: &Design) -> explore::Global {
    let robot = Robot::new(d).unwrap();
    let g = Grid::of(&robot);
    let (mut sum, mut defined, mut wcw) = ([0.0f64; 3], [0usize; 3], 0usize);
    for r in 0..g.ny {
        for i in 0..g.nx {
            let li = robot.indices_at(g.x_at(i), g.y_at(r), g.phi);
            if li.wrench_closure {
                wcw += 1;
                for (q, v) in [li.dexterity, li.stiffness_index, li.stiffness_magnitude]
                    .into_iter()
                    .enumerate()
                {
                    if let Some(v) = v {
                        sum[q] += v;
                        defined[q] += 1;
                    }
                }
            }
        }
    }
    let mean = |q: usize| (defined[q] > 0).then(|| sum[q] / defined[q] as f64);
    explore::Global {
        gdi: mean(0),
        gsi: mean(1),
        gsm: mean(2),
        wcw: wcw as f64 / g.poses() as f64,
        wfw: None,
        capacity: None,
    }
}

/// Same to the bit as the per-pose reference, and as the grid's global indices to rounding.
fn assert_agrees(c: &Candidate, d: &Design) {
    assert_eq!(c.global, per_pose_global(d), "candidate {}", c.index);
    let g = global_of(d);
    assert_eq!(c.global.wcw, g.wcw);
    for (a, b) in [
        (c.global.gdi, g.gdi),
        (c.global.gsi, g.gsi),
        (c.global.gsm, g.gsm),
    ] {
        assert_eq!(a.is_some(), b.is_some(), "candidate {}", c.index);
        if let (Some(a), Some(b)) = (a, b) {
            assert_relative_eq!(a, b, max_relative = 1e-12);
        }
    }
}

#[test]
fn fig3a_and_fig3b_are_found_with_the_presets_indices() {
    for (preset, m) in [(presets::fig3a(), 3), (presets::fig3b(), 4)] {
        let d = with_grid(preset, 64);
        let ex = Explorer::new(&d, &Options::new(m)).unwrap();
        assert_eq!(ex.count(), stirling2(8, m));
        let a = canonical(&d.transmission).unwrap();
        let index = ex.enumeration().rank(&a).unwrap();
        let c = ex.evaluate(index).unwrap();
        let g = global_of(&d);
        assert_relative_eq!(c.global.gdi.unwrap(), g.gdi.unwrap(), max_relative = 1e-12);
        assert_relative_eq!(c.global.gsi.unwrap(), g.gsi.unwrap(), max_relative = 1e-12);
        assert_relative_eq!(c.global.gsm.unwrap(), g.gsm.unwrap(), max_relative = 1e-12);
        assert_eq!(c.global.wcw, g.wcw);
        // and the candidate's C is the preset's up to the order of its rows
        let mut rows = c.transmission.clone();
        let mut want = d.transmission.clone();
        rows.sort();
        want.sort();
        assert_eq!(rows, want);
    }
}

#[test]
fn fig3b_candidate_reproduces_table1_on_the_paper_grid() {
    let d = presets::fig3b();
    let ex = Explorer::new(&d, &Options::new(4)).unwrap();
    let index = ex
        .enumeration()
        .rank(&canonical(&d.transmission).unwrap())
        .unwrap();
    let g = ex.evaluate(index).unwrap().global;
    // the plan's reproduced Table 1 row for fig3b (101 x 101, E S = 1, over the WCW)
    assert!((g.gdi.unwrap() - 0.867).abs() < 5e-4, "{g:?}");
    assert!((g.gsi.unwrap() - 0.828).abs() < 5e-4, "{g:?}");
    assert!((g.gsm.unwrap() - 3.094).abs() < 5e-4, "{g:?}");
    assert_eq!(g.wcw, 1.0);
}

#[test]
fn every_candidate_agrees_with_robot_and_grid() {
    // point platform, paired anchors (legs shared by two cables), m = 3, a coarse grid
    let d = with_grid(presets::fig3a(), 12);
    let ex = Explorer::new(&d, &Options::new(3)).unwrap();
    for index in (0..ex.count()).step_by(37) {
        let c = ex.evaluate(index).unwrap();
        assert_agrees(&c, &ex.design_of(index).unwrap());
    }
    // m = 4 and m = 5: the facet test of wrench_closure_2d rather than the null-space sign
    for m in [4, 5] {
        let d = with_grid(presets::fig3b(), 12);
        let ex = Explorer::new(&d, &Options::new(m)).unwrap();
        for index in (0..ex.count()).step_by(53) {
            let c = ex.evaluate(index).unwrap();
            assert_agrees(&c, &ex.design_of(index).unwrap());
        }
    }
    // an anchor on a grid pose: the cable has zero length there, so the pose is undefined for
    // the candidates that use it and counts for those that leave it out
    let mut d = with_grid(presets::fig4b(), 3);
    d.cables.push(Cable {
        base: [0.5, 0.5],
        platform: None,
        layer: 0,
    });
    d.transmission = vec![vec![1; 5]];
    let mut o = Options::new(3);
    o.allow_unused = true;
    let ex = Explorer::new(&d, &o).unwrap();
    let mut undefined_somewhere = 0;
    for index in 0..ex.count() {
        let c = ex.evaluate(index).unwrap();
        let design = ex.design_of(index).unwrap();
        assert_agrees(&c, &design);
        let robot = Robot::new(&design).unwrap();
        if robot.indices_at(0.5, 0.5, 0.0) == cdpr::LocalIndices::UNDEFINED {
            undefined_somewhere += 1;
            assert!(design.cables.iter().any(|c| c.base == [0.5, 0.5]));
        }
    }
    assert!(undefined_somewhere > 0);
    // rigid platform, m = 3
    let d = with_grid(presets::rigid_parallelogram(), 10);
    let ex = Explorer::new(&d, &Options::new(3)).unwrap();
    for index in (0..ex.count()).step_by(101) {
        let c = ex.evaluate(index).unwrap();
        assert_agrees(&c, &ex.design_of(index).unwrap());
    }
    // cables left out: the candidate's design drops them
    let d = with_grid(presets::fig4b(), 16);
    let mut o = Options::new(3);
    o.allow_unused = true;
    let ex = Explorer::new(&d, &o).unwrap();
    assert_eq!(ex.count(), stirling2(4, 3) + 4 * stirling2(3, 3));
    for index in 0..ex.count() {
        let c = ex.evaluate(index).unwrap();
        let design = ex.design_of(index).unwrap();
        let unused = c.transmission[0]
            .iter()
            .enumerate()
            .filter(|&(j, _)| c.transmission.iter().all(|r| r[j] == 0))
            .count();
        assert_eq!(design.cable_count(), 4 - unused);
        assert_agrees(&c, &design);
    }
}

/// Four cables at the corners of a 2 m x 1 m rectangle, one pose at its centre (1, 0.5),
/// E S = 1. With L = |(1, 0.5)| = sqrt(1.25) every u_j is (+-1, +-0.5) / L and every cable is L
/// long. The six candidates for m = 3 pair two cables on one actuator:
///
/// - top or bottom pair (indices 0, 5): columns (0, 1/L), (1, -0.5)/L, (-1, -0.5)/L; tau = 1
///   balances them (wrench closure); A A^T = diag(2, 1.5)/L^2, so 1/kappa(J) = sqrt(0.75);
///   k = 1/(2L) for the pair and 1/L for the others, K = diag(2, 1)/L^3: 1/kappa(K) = 0.5,
///   M = (4 * 1)/(4 + 1)/L^6 = 0.8/1.953125.
/// - left or right pair (indices 3, 2): columns (-2/L, 0), (1, +-0.5)/L: wrench closure;
///   A A^T = diag(6, 0.5)/L^2, 1/kappa(J) = sqrt(1/12); K = diag(4, 0.5)/L^3: 1/kappa(K) =
///   0.125, M = (16 * 0.25)/16.25/L^6.
/// - diagonal pair (indices 1, 4): the pair's column is zero and the other two are opposite:
///   no wrench closure, so GDI, GSI, GSM (averaged over the WCW) are undefined.
fn rectangle() -> Design {
    let mut d = presets::fig4b();
    d.cables = [[0.0, 1.0], [2.0, 1.0], [2.0, 0.0], [0.0, 0.0]]
        .into_iter()
        .map(|base| Cable {
            base,
            platform: None,
            layer: 0,
        })
        .collect();
    d.workspace.x = [0.5, 1.5];
    d.workspace.y = [0.0, 1.0];
    d.workspace.nx = 1;
    d.workspace.ny = 1;
    d
}

#[test]
fn ranking_on_a_case_worked_by_hand() {
    let d = rectangle();
    let ex = Explorer::new(&d, &Options::new(3)).unwrap();
    let all = ex.evaluate_range(0..ex.count());
    assert_eq!(all.len(), 6);
    let l6 = 1.25f64.powi(3);
    let tb = (0.75f64.sqrt(), 0.5, 0.8 / l6);
    let lr = ((1.0f64 / 12.0).sqrt(), 0.125, 4.0 / 16.25 / l6);
    for (i, want) in [(0, Some(tb)), (5, Some(tb)), (2, Some(lr)), (3, Some(lr))] {
        let g = all[i].global;
        let (gdi, gsi, gsm) = want.unwrap();
        assert_relative_eq!(g.gdi.unwrap(), gdi, max_relative = 1e-12);
        assert_relative_eq!(g.gsi.unwrap(), gsi, max_relative = 1e-12);
        assert_relative_eq!(g.gsm.unwrap(), gsm, max_relative = 1e-12);
        assert_eq!(g.wcw, 1.0);
    }
    for i in [1, 4] {
        let g = all[i].global;
        assert_eq!((g.gdi, g.gsi, g.gsm, g.wcw), (None, None, None, 0.0));
    }
    let order = |rank: &Rank| -> Vec<u64> {
        explore::select(all.clone(), rank, &Filter::default(), None)
            .iter()
            .map(|c| c.index)
            .collect()
    };
    assert_eq!(order(&Rank::by(Index::Gdi)), vec![0, 5, 2, 3, 1, 4]);
    assert_eq!(order(&Rank::by(Index::Gsm)), vec![0, 5, 2, 3, 1, 4]);
    // WCW ties between the four closed designs are broken by index
    assert_eq!(order(&Rank::by(Index::Wcw)), vec![0, 2, 3, 5, 1, 4]);
    // wcw - gsi: 1 - 0.125 beats 1 - 0.5
    assert_eq!(
        order(&Rank::parse("wcw=1,gsi=-1").unwrap()),
        vec![2, 3, 0, 5, 1, 4]
    );
    // a filter and top N
    let f = Filter {
        min: [Some(0.5), None, None, None, None, None],
    };
    let best: Vec<u64> = explore::select(all.clone(), &Rank::by(Index::Gsi), &f, Some(1))
        .iter()
        .map(|c| c.index)
        .collect();
    assert_eq!(best, vec![0]);
    // GDI against GSI: top/bottom dominate left/right; the undefined ones are left out
    assert_eq!(explore::pareto(&all, Index::Gdi, Index::Gsi), vec![0, 5]);
}

#[test]
fn rank_parsing() {
    assert_eq!(Rank::parse("gsi").unwrap(), Rank::by(Index::Gsi));
    assert_eq!(
        Rank::parse("gdi+wcw").unwrap().weights,
        [1.0, 0.0, 0.0, 1.0, 0.0, 0.0]
    );
    assert_eq!(
        Rank::parse("GDI=2, gsm=0.5").unwrap().weights,
        [2.0, 0.0, 0.5, 0.0, 0.0, 0.0]
    );
    for bad in ["", "speed", "gdi=x", "gdi=0", "gdi=inf"] {
        let e = Rank::parse(bad).unwrap_err().to_string();
        // the core names no flag (the command line adds `--rank: `, see tests/cli.rs)
        assert!(
            !e.contains("--rank") && e.contains(": give gdi"),
            "{bad}: {e}"
        );
    }
}

#[test]
fn pareto_front_by_hand() {
    let pts = [
        (1.0, 0.0),
        (0.0, 1.0),
        (0.5, 0.5),
        (0.4, 0.4),
        (1.0, 0.0),
        (f64::NAN, 2.0),
        (0.5, 0.2),
    ];
    assert_eq!(pareto_front(&pts), vec![0, 1, 2, 4]);
    assert_eq!(pareto_front(&[]), Vec::<usize>::new());
}

fn small() -> (Explorer, Rank) {
    let d = with_grid(presets::fig3a(), 8);
    let d = Design {
        cables: d.cables[..6].to_vec(),
        transmission: vec![vec![1; 6]],
        ..d
    };
    (
        Explorer::new(&d, &Options::new(3)).unwrap(),
        Rank::parse("gdi=1,wcw=1").unwrap(),
    )
}

#[test]
fn merge_of_shards_is_the_whole_run() {
    let (ex, rank) = small();
    assert_eq!(ex.count(), stirling2(6, 3));
    let f = Filter::default();
    for top in [None, Some(10)] {
        let whole = explore::explore(&ex, None, &rank, &f, top);
        let parts: Vec<Vec<Candidate>> = (0..4)
            .map(|i| explore::explore(&ex, Some(ex.enumeration().shard(i, 4)), &rank, &f, top))
            .collect();
        let merged = explore::merge(parts.clone(), &rank, &f, top).unwrap();
        assert_eq!(merged, whole);
        // overlapping parts (a shard given twice) merge to the same
        let mut twice = parts.clone();
        twice.push(parts[1].clone());
        assert_eq!(explore::merge(twice, &rank, &f, top).unwrap(), whole);
    }
    // a whole run keeps every candidate, each once
    let whole = explore::explore(&ex, None, &rank, &f, None);
    let mut idx: Vec<u64> = whole.iter().map(|c| c.index).collect();
    idx.sort();
    assert_eq!(idx, (0..ex.count()).collect::<Vec<_>>());
}

#[test]
fn merge_refuses_parts_of_different_runs() {
    let (ex, rank) = small();
    let mut a = ex.evaluate_range(0..3);
    let b = ex.evaluate_range(0..3);
    a[1].transmission[0][0] ^= 1;
    let e = explore::merge(vec![a, b], &rank, &Filter::default(), None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("two different C"), "{e}");
}

#[test]
fn explorer_refuses_per_actuator_stiffness_that_differs() {
    let mut d = presets::fig4b();
    d.axial_stiffness = cdpr::AxialStiffness::PerActuator(vec![1.0, 2.0, 1.0, 1.0]);
    let e = Explorer::new(&d, &Options::new(3)).unwrap_err().to_string();
    assert!(e.contains("axial_stiffness"), "{e}");
}

/// Partitions of the multiset of legs {0, 0, 1, 1, 2, 2, 3, 3} (fig3a's cables: four anchors,
/// two cables each) into m non-empty blocks, by brute force over every assignment.
fn multiset_partitions(legs: &[usize], m: usize) -> usize {
    let mut seen = BTreeSet::new();
    for code in 0..m.pow(legs.len() as u32) {
        let mut blocks = vec![Vec::new(); m];
        let mut c = code;
        for &g in legs {
            blocks[c % m].push(g);
            c /= m;
        }
        if blocks.iter().all(|b| !b.is_empty()) {
            for b in &mut blocks {
                b.sort();
            }
            blocks.sort();
            seen.insert(blocks);
        }
    }
    seen.len()
}

#[test]
fn distinct_keeps_one_of_each_physical_design() {
    let d = with_grid(presets::fig3a(), 8);
    let legs = explore::legs_of(&d);
    assert_eq!(legs, vec![0, 0, 1, 1, 2, 2, 3, 3]);
    for m in [2, 3, 4] {
        let ex = Explorer::new(&d, &Options::new(m)).unwrap();
        let all = ex.evaluate_range(0..ex.count());
        let kept = explore::distinct(all.clone(), ex.cable_legs());
        assert_eq!(kept.len(), multiset_partitions(&legs, m), "m={m}");
        // every candidate has the indices of the one kept for its physical design
        for c in &all {
            let key = explore::physical_key(&c.transmission, &legs);
            let k = kept
                .iter()
                .find(|k| explore::physical_key(&k.transmission, &legs) == key)
                .unwrap();
            assert!(k.index <= c.index);
            assert_eq!(k.global.wcw, c.global.wcw);
            for q in [Index::Gdi, Index::Gsi, Index::Gsm] {
                match (q.of(&k.global), q.of(&c.global)) {
                    (Some(a), Some(b)) => assert_relative_eq!(a, b, max_relative = 1e-12),
                    (a, b) => assert_eq!(a, b),
                }
            }
        }
    }
    // all cables at distinct anchors: nothing is merged
    let ex = Explorer::new(&with_grid(presets::fig4b(), 4), &Options::new(2)).unwrap();
    let all = ex.evaluate_range(0..ex.count());
    assert_eq!(explore::distinct(all.clone(), ex.cable_legs()), all);
}

/// Runs `cdpr ARGS` in-process: (exit status, stdout, stderr).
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

#[test]
fn command_line_explore_shards_and_merge() {
    let fig3a = presets::fig3a().to_json();
    let base = [
        "explore",
        "-",
        "--actuators",
        "4",
        "--nx",
        "16",
        "--ny",
        "16",
    ];
    let (code, whole, err) = cdpr(&[&base[..], &["--top", "0"]].concat(), &fig3a);
    assert_explored(code, &err, 1701);
    let list: Vec<Candidate> = serde_json::from_str(&whole).unwrap();
    assert_eq!(list.len(), 1701);
    // best first by GDI (the default)
    assert!(list.windows(2).all(|w| w[0].global.gdi >= w[1].global.gdi));
    // three shards, merged, are the whole run; each shard holds only its slice
    let dir = std::env::temp_dir().join(format!("cdpr-explore-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut paths = Vec::new();
    for i in 1..=3 {
        let shard = format!("{i}/3");
        let (code, part, err) = cdpr(
            &[&base[..], &["--top", "0", "--shard", &shard]].concat(),
            &fig3a,
        );
        let want = Enumeration::new(8, 4, false).unwrap().shard(i - 1, 3);
        assert_explored(code, &err, want.end - want.start);
        let got: Vec<Candidate> = serde_json::from_str(&part).unwrap();
        assert!(got.iter().all(|c| want.contains(&c.index)));
        assert_eq!(got.len() as u64, want.end - want.start);
        let p = dir.join(format!("part{i}.json"));
        std::fs::write(&p, part).unwrap();
        paths.push(p.to_string_lossy().into_owned());
    }
    let mut args = vec!["merge", "--top", "0"];
    args.extend(paths.iter().map(String::as_str));
    let (code, merged, err) = cdpr(&args, "");
    assert_eq!((code, err.as_str()), (0, ""));
    assert_eq!(merged, whole);
    // top 5 of the merge is the top 5 of the whole run, in CSV too
    let mut args = vec!["merge", "--top", "5", "--csv"];
    args.extend(paths.iter().map(String::as_str));
    let (_, csv, _) = cdpr(&args, "");
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "index,gdi,gsi,gsm,wcw,transmission");
    assert_eq!(lines.len(), 6);
    assert!(lines[1].starts_with(&format!("{},", list[0].index)));
    // --count, --distinct
    let (_, count, _) = cdpr(&["explore", "-", "--actuators", "4", "--count"], &fig3a);
    assert!(count.contains("\"candidates\": 1701"), "{count}");
    let (_, d, _) = cdpr(&[&base[..], &["--top", "0", "--distinct"]].concat(), &fig3a);
    let d: Vec<Candidate> = serde_json::from_str(&d).unwrap();
    let legs = explore::legs_of(&presets::fig3a());
    assert_eq!(d.len(), multiset_partitions(&legs, 4));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn command_line_explore_errors_name_the_option() {
    let fig3a = presets::fig3a().to_json();
    for (args, want) in [
        (vec!["explore", "-"], "--actuators: missing"),
        (
            vec!["explore", "-", "--actuators", "9"],
            "m = 9 for 8 cables",
        ),
        (
            vec!["explore", "-", "--actuators", "3", "--shard", "0/4"],
            "--shard",
        ),
        (
            vec!["explore", "-", "--actuators", "3", "--shard", "5/4"],
            "--shard",
        ),
        (
            vec!["explore", "-", "--actuators", "3", "--rank", "speed"],
            "--rank",
        ),
        (
            vec!["explore", "-", "--actuators", "3", "--pareto", "gdi"],
            "--pareto",
        ),
        (
            vec!["explore", "-", "--actuators", "3", "--min-wcw", "x"],
            "--min-wcw",
        ),
        (vec!["merge"], "PART.json"),
        (vec!["merge", "/nonexistent/part.json"], "cannot open"),
    ] {
        let (code, out, err) = cdpr(&args, &fig3a);
        assert_eq!(code, 2, "{args:?}");
        assert!(out.is_empty());
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains(want), "{args:?}: {err}");
    }
    let (code, _, err) = cdpr(&["merge", "-"], "[{\"index\": 1}]");
    assert_eq!(code, 2);
    assert!(
        err.contains("not the JSON output of `cdpr explore`"),
        "{err}"
    );
}

#[test]
fn bench_explore_prints_its_figures() {
    let (code, out, err) = cdpr(
        &[
            "bench-explore",
            "--n",
            "4",
            "--actuators",
            "3",
            "--repeat",
            "1",
            "--json",
        ],
        "",
    );
    assert_eq!((code, err.as_str()), (0, ""));
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v[0]["candidates"], 966);
    assert_eq!(v[0]["threads"], 1);
    assert!(v[0]["total_seconds"].as_f64().unwrap() > 0.0);
}

/// Not a timed test (it asserts nothing about time): a benchmark that prints the explorer's
/// time on one thread for rigid8p's cables (4 actuators, 64 x 64, 1,701 candidates) and for
/// fig3a's, and with forces (payload3b, rigid8p-load: the capacity margin per pose), in the portable build and the widest this machine runs: wall time (precompute and
/// evaluation, best of 3) and CPU time of the thread (over the 3 runs), which a busy machine
/// disturbs less. Run it with
/// `cargo test --release --test explore -- --ignored --nocapture explorer_benchmark`.
#[test]
#[ignore]
fn explorer_benchmark() {
    use cdpr::lanes::Kernel;
    let cpu = || {
        let s = std::fs::read_to_string("/proc/thread-self/schedstat").unwrap_or_default();
        s.split_whitespace()
            .next()
            .and_then(|v| v.parse::<f64>().ok())
            .map_or(0.0, |ns| ns * 1e-9)
    };
    for (id, d) in [
        ("rigid8p", presets::rigid_parallelogram()),
        ("fig3a", presets::fig3a()),
        ("payload3b (forces)", presets::payload_3b()),
        ("rigid8p-load (forces)", presets::rigid_parallelogram_load()),
    ] {
        let d = with_grid(d, 64);
        for kernel in [Kernel::Portable, Kernel::best()] {
            let (mut best, mut n) = (f64::INFINITY, 0);
            let c0 = cpu();
            for _ in 0..3 {
                let t = std::time::Instant::now();
                let ex = Explorer::new(&d, &Options::new(4)).unwrap();
                n = (0..ex.count())
                    .filter_map(|i| ex.evaluate_with_kernel(i, kernel))
                    .count();
                best = best.min(t.elapsed().as_secs_f64());
            }
            let c = (cpu() - c0) / 3.0;
            assert_eq!(n, 1701);
            println!(
                "explorer {id} {kernel}: 1701 candidates on 64 x 64, one thread: {best:.3} s \
                 (CPU {c:.3} s)"
            );
        }
    }
}

/// Every build of the lane kernel this machine runs gives every candidate the same bits as
/// the default build (which `every_candidate_agrees_with_robot_and_grid` holds to the
/// per-pose path), for point platforms with m = 3 (the null-space sign test), m = 4 and 5
/// (the facet test), and a rigid platform.
#[test]
fn every_kernel_build_gives_the_same_candidates() {
    use cdpr::lanes::Kernel;
    let cases = [
        (with_grid(presets::fig3a(), 9), 3),
        (with_grid(presets::fig3b(), 9), 4),
        (with_grid(presets::fig3b(), 7), 5),
        (with_grid(presets::rigid_parallelogram(), 6), 4),
    ];
    let mut builds = 0;
    for (d, m) in cases {
        let ex = Explorer::new(&d, &Options::new(m)).unwrap();
        for index in (0..ex.count()).step_by(29) {
            let want = ex.evaluate(index).unwrap();
            for k in Kernel::ALL.into_iter().filter(|k| k.available()) {
                assert_eq!(
                    ex.evaluate_with_kernel(index, k).unwrap(),
                    want,
                    "{k} {index}"
                );
                builds += 1;
            }
        }
    }
    assert!(builds > 100, "{builds}");
}

/// An explore run that succeeded: status 0, and standard error holds only its own lines (the
/// count and estimate first, then progress lines if the run was estimated as long).
fn assert_explored(code: i32, err: &str, candidates: u64) {
    assert_eq!(code, 0, "{err}");
    let first = format!("explore: {candidates} candidates, about ");
    assert!(err.starts_with(&first), "{err}");
    assert!(err.lines().all(|l| l.starts_with("explore: ")), "{err}");
}

/// The WFW ratio and the mean capacity margin counted pose by pose in grid order from
/// [`cdpr::grid::pose_margin`] (the per-pose path: the robot's columns and
/// `ForceSpec::margin_2d` / `margin_3d`): the reference the explorer must match to the bit.
fn per_pose_forces(d: &Design) -> (f64, Option<f64>) {
    let robot = Robot::new(d).unwrap();
    let g = Grid::of(&robot);
    let (mut feasible, mut sum) = (0usize, 0.0f64);
    for r in 0..g.ny {
        for i in 0..g.nx {
            let margin = cdpr::grid::pose_margin(&robot, g.x_at(i), g.y_at(r), g.phi);
            if let Some(v) = margin.filter(|&v| v >= 0.0) {
                feasible += 1;
                sum += v;
            }
        }
    }
    let capacity = (feasible > 0).then(|| sum / feasible as f64);
    (feasible as f64 / g.poses() as f64, capacity)
}

/// For the force presets (a point platform, payload3b, and a rigid one, rigid8p-load), the
/// explorer's candidate with the preset's C has the WFW ratio and capacity margin of the
/// per-pose recount to the bit, and those of the grid (which sums the margins in lanes or by
/// bands) to rounding: the WFW exactly (a count), the capacity to 1e-12 relative (a mean of at
/// most 1,024 margins of tens of newtons summed in another order: a few hundred ulps at
/// most). Both lie strictly inside (0, 1) / above 0, so a wrong count or margin shows. The
/// indices without forces are those of the design without its `forces` section.
#[test]
fn explorer_forces_match_the_grid_and_a_per_pose_recount() {
    for (d, n) in [
        (presets::payload_3b(), 32),
        (presets::rigid_parallelogram_load(), 16),
    ] {
        let d = with_grid(d, n);
        let m = d.transmission.len();
        let ex = Explorer::new(&d, &Options::new(m)).unwrap();
        let index = ex
            .enumeration()
            .rank(&canonical(&d.transmission).unwrap())
            .unwrap();
        let c = ex.evaluate(index).unwrap();
        let (wfw, capacity) = per_pose_forces(&d);
        assert!(wfw > 0.1 && wfw < 0.9, "{}: WFW {wfw}", d.name);
        assert_eq!(c.global.wfw, Some(wfw), "{}", d.name);
        assert_eq!(c.global.capacity, capacity, "{}", d.name);
        let g = global_of(&d);
        assert_eq!(c.global.wfw, g.wfw, "{}", d.name);
        assert_relative_eq!(
            c.global.capacity.unwrap(),
            g.capacity.unwrap(),
            max_relative = 1e-12
        );
        assert!(g.capacity.unwrap() > 1.0);
        // without forces: no force indices, the others unchanged to the bit
        let mut bare = d.clone();
        bare.forces = None;
        let b = Explorer::new(&bare, &Options::new(m))
            .unwrap()
            .evaluate(index)
            .unwrap();
        assert_eq!((b.global.wfw, b.global.capacity), (None, None));
        assert_eq!(
            (b.global.gdi, b.global.gsi, b.global.gsm, b.global.wcw),
            (c.global.gdi, c.global.gsi, c.global.gsm, c.global.wcw)
        );
    }
}

/// Every candidate of a small point design with forces, and of a small rigid one, agrees with
/// the per-pose recount of its own design file to the bit (every kernel build), including the
/// candidates that leave cables out.
#[test]
fn every_candidate_has_the_forces_of_its_design() {
    use cdpr::lanes::Kernel;
    let point = with_grid(presets::payload_3b(), 8);
    let rigid = with_grid(presets::rigid_parallelogram_load(), 6);
    for (d, m, allow_unused) in [
        (point.clone(), 3, false),
        (point, 3, true),
        (rigid, 4, false),
    ] {
        let opts = Options {
            allow_unused,
            ..Options::new(m)
        };
        let ex = Explorer::new(&d, &opts).unwrap();
        let step = (ex.count() / 40).max(1);
        let mut some = 0;
        for i in (0..ex.count()).step_by(step as usize) {
            let want = per_pose_forces(&ex.design_of(i).unwrap());
            for k in Kernel::ALL.into_iter().filter(|k| k.available()) {
                let Some(c) = ex.evaluate_with_kernel(i, k) else {
                    continue;
                };
                assert_eq!((c.global.wfw, c.global.capacity), (Some(want.0), want.1));
                some += usize::from(want.1.is_some());
            }
        }
        assert!(some > 0, "{}: no candidate holds the load", d.name);
    }
}

/// Tension bounds per actuator belong to the base design's actuators: a list fits only
/// candidates with as many actuators; a single number fits every m.
#[test]
fn explorer_refuses_tension_lists_of_another_length() {
    let mut d = with_grid(presets::payload_3b(), 4);
    if let Some(f) = d.forces.as_mut() {
        f.tension.max = cdpr::design::PerActuator::List(vec![80.0, 70.0, 60.0, 50.0]);
    }
    if let Err(e) = Explorer::new(&d, &Options::new(4)) {
        panic!("{e}");
    }
    let e = Explorer::new(&d, &Options::new(3)).unwrap_err();
    assert_eq!(e.field_name(), Some("forces.tension"), "{e}");
    let text = e.to_string();
    assert!(
        text.contains("tension.max") && text.contains("3 actuators"),
        "{text}"
    );
    assert!(Explorer::new(&with_grid(presets::payload_3b(), 4), &Options::new(3)).is_ok());
}

/// `cdpr explore --rank capacity` on five of payload3b's cables and three actuators
/// (S(5, 3) = 25 candidates, 10 x 10): the first candidate is the one of highest mean capacity
/// margin found by brute force over every assignment of the cables to the actuators, each
/// evaluated by the grid on its own design file; the list is in decreasing capacity.
#[test]
fn command_line_rank_by_capacity_finds_the_brute_force_best() {
    let mut d = with_grid(presets::payload_3b(), 10);
    d.cables.truncate(5);
    d.transmission = vec![vec![1; 5]];
    let (code, out, err) = cdpr(
        &[
            "explore",
            "-",
            "--actuators",
            "3",
            "--rank",
            "capacity",
            "--top",
            "0",
        ],
        &d.to_json(),
    );
    assert_explored(code, &err, 25);
    let list: Vec<Candidate> = serde_json::from_str(&out).unwrap();
    assert_eq!(list.len(), 25);
    let cap = |c: &Candidate| c.global.capacity.unwrap_or(f64::NEG_INFINITY);
    assert!(list.windows(2).all(|w| cap(&w[0]) >= cap(&w[1])));
    // brute force: every map of 5 cables onto 3 actuators, each actuator used
    let mut scored: Vec<(f64, Vec<Vec<u8>>)> = Vec::new();
    for code in 0..3usize.pow(5) {
        let a: Vec<usize> = (0..5).map(|j| code / 3usize.pow(j) % 3).collect();
        if (0..3).any(|i| !a.contains(&i)) {
            continue;
        }
        let mut c: Vec<Vec<u8>> = (0..3)
            .map(|i| a.iter().map(|&v| u8::from(v == i)).collect())
            .collect();
        let mut cand = d.clone();
        cand.transmission = c.clone();
        let capacity = global_of(&cand).capacity.unwrap_or(f64::NEG_INFINITY);
        c.sort();
        scored.push((capacity, c));
    }
    scored.sort_by(|x, y| y.0.total_cmp(&x.0));
    let best = &scored[0];
    // the best is one candidate (its 3! relabellings) clearly ahead of the next
    assert!(scored[..6].iter().all(|s| s.1 == best.1));
    assert!(
        best.0 > scored[6].0 * (1.0 + 1e-9) && best.0 > 0.0,
        "{:?}",
        &scored[..8]
    );
    let mut top = list[0].transmission.clone();
    top.sort();
    assert_eq!(top, best.1);
    assert_relative_eq!(cap(&list[0]), best.0, max_relative = 1e-12);
}
