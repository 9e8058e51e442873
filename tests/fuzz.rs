//! Fuzzing of the two parsers that take text from anyone: the share-link decoder and the design
//! file parser. A deterministic mutation loop (xorshift, fixed seed) over a corpus of the
//! presets' links and design files: bit flips, byte insertions, deletions, duplications,
//! truncations, splices between inputs and "interesting" numbers and tokens. Link mutations are
//! made both on the text and on the decoded body (re-packed stored or deflated, under its own
//! version or now and then the other one), so that they reach the binary reader behind the
//! base64 and the compression. The corpus holds v1 links (the presets) and v2 links (designs
//! with a forces section, layers and an orientation range), and design files with them and
//! with issue 16's sections (payload3b-move: `forces.mass`, `forces.gravity`, `trajectory`;
//! a rigid design with an inertia and a centre of mass on a cubic path) and issue 17's
//! synthesis sections (synth3b's; a rigid requirement with a phi range, platform boxes and a
//! list of matrices), as design files and as v3 links.
//!
//! Checked on every input: no panic; an accepted input gives a design that passes
//! `validate`, that compiles into a `Robot` and an `Interference` and evaluates at a pose
//! (and at the ends of its orientation range) without panicking, and that
//! round-trips (link -> state -> link -> same state; JSON -> design -> JSON -> same design).
//!
//! Cases per target: `CDPR_FUZZ_CASES` (default 20,000 so that CI stays fast). For a long run:
//! `CDPR_FUZZ_CASES=1000000 cargo test --release --test fuzz -- --nocapture`.
// native only: proptest and the bitmap backend do not build for wasm32, and `wasm-pack test`
// builds every file in tests/ for the browser
#![cfg(not(target_arch = "wasm32"))]

mod common;

use base64::Engine as _;
use base64::engine::general_purpose::URL_SAFE_NO_PAD as B64;
use cdpr::design::{Forces, Load, PerActuator, TensionBounds, Tolerance};
use cdpr::interference::{Interference, Report};
use cdpr::link::{self, Compare, Embed, LinkState, View};
use cdpr::motion::{Motion, Scratchpad};
use cdpr::{Design, MapKind, Robot, presets};
use serde_json::json;
use std::time::Instant;

fn cases() -> u64 {
    std::env::var("CDPR_FUZZ_CASES")
        .ok()
        .and_then(|v| v.trim().replace('_', "").parse().ok())
        .unwrap_or(20_000)
}

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        // xorshift64*
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

const INTERESTING_BYTES: [u8; 12] = [0, 1, 0x7f, 0x80, 0xff, 0x0f, 0x10, 0x3f, 0x40, 0xfe, 2, 15];

/// One mutation of `data`, with `other` for splices.
fn mutate(rng: &mut Rng, data: &mut Vec<u8>, other: &[u8], tokens: &[&[u8]]) {
    let len = data.len();
    match rng.below(9) {
        0 if len > 0 => {
            let i = rng.below(len);
            data[i] ^= 1 << rng.below(8);
        }
        1 if len > 0 => {
            let i = rng.below(len);
            data[i] = INTERESTING_BYTES[rng.below(INTERESTING_BYTES.len())];
        }
        2 => {
            let i = rng.below(len + 1);
            data.insert(i, rng.next() as u8);
        }
        3 if len > 0 => {
            let i = rng.below(len);
            let n = 1 + rng.below(8.min(len - i));
            data.drain(i..i + n);
        }
        4 if len > 0 => {
            // duplicate a run (repeated fields, long arrays)
            let i = rng.below(len);
            let n = 1 + rng.below(32.min(len - i));
            let run: Vec<u8> = data[i..i + n].to_vec();
            let reps = 1 + rng.below(16);
            for _ in 0..reps {
                data.splice(i..i, run.iter().copied());
            }
        }
        5 => data.truncate(rng.below(len + 1)),
        6 if !other.is_empty() => {
            // splice: our head, the other's tail
            let i = rng.below(len + 1);
            let j = rng.below(other.len());
            data.truncate(i);
            data.extend_from_slice(&other[j..]);
        }
        7 if !tokens.is_empty() => {
            let t = tokens[rng.below(tokens.len())];
            let i = rng.below(len + 1);
            data.splice(i..i, t.iter().copied());
        }
        _ if len > 0 => {
            // overwrite with random bytes
            let i = rng.below(len);
            let n = 1 + rng.below(4.min(len - i));
            for b in &mut data[i..i + n] {
                *b = rng.next() as u8;
            }
        }
        _ => data.push(rng.next() as u8),
    }
}

/// Everything an accepted design must survive.
fn check_design(d: &Design) {
    d.validate().expect("accepted design fails validate");
    let robot = Robot::new(d).expect("accepted design does not compile");
    let w = &d.workspace;
    let (x, y) = (0.5 * (w.x[0] + w.x[1]), 0.5 * (w.y[0] + w.y[1]));
    let _ = robot.indices_at(x, y, w.phi);
    let _ = robot.analyse(x, y, w.phi);
    let contacts = Interference::new(d).expect("accepted design has no interference model");
    let mut report = Report::new();
    let ends = w.phi_range.unwrap_or([w.phi, w.phi]);
    for phi in [w.phi, ends[0], ends[1]] {
        contacts.at(x, y, phi, &mut report);
        assert_eq!(contacts.free_at(x, y, phi), report.is_free());
        let _ = contacts.pairs(w.x[0], w.y[1], phi);
    }
    if d.synthesis.is_some() && d.to_json().len().is_multiple_of(16) {
        // one in about 16 accepted sections (the search enumerates up to thousands of C),
        // with a few evaluations and boxes: the search and the certificate take any accepted
        // section without panicking
        let opts = cdpr::synthesis::Options {
            evaluations: Some(20),
            max_boxes: 50,
            ..Default::default()
        };
        if let Ok(out) = cdpr::synthesis::synthesize(d, &opts, None) {
            assert!(out.evaluations <= 20);
        }
    }
    check_motion(d);
}

/// A design with a trajectory evaluates along it: a few samples always, the whole path with
/// its intervals when it is short.
fn check_motion(d: &Design) {
    let Some(tr) = &d.trajectory else {
        return;
    };
    let m = Motion::new(d, None).expect("accepted trajectory does not compile");
    let times = m.times();
    assert!(times.len() >= 2 && times.len() <= cdpr::motion::MAX_SAMPLES);
    assert_eq!(times[0], tr.points[0].t);
    let mut w = Scratchpad::new();
    for t in [times[0], times[times.len() / 2], times[times.len() - 1]] {
        m.sample(t, &mut w);
    }
    if times.len() <= 300 {
        let path = m.run();
        assert_eq!(path.len(), times.len());
        for iv in &path.infeasible {
            assert!(iv[0] <= iv[1]);
        }
    }
}

/// Designs with every field link v1 cannot hold: a payload on fig3b (one bound for all,
/// a load, a tolerance box), rigid8p with per-actuator bounds, a load off its reference
/// point, moments and layers, and rigid4x on two layers with an orientation range.
fn v2_designs() -> Vec<Design> {
    let mut payload = presets::fig3b();
    payload.forces = Some(Forces {
        mass: None,
        gravity: None,
        tension: TensionBounds {
            min: PerActuator::Uniform(5.0),
            max: PerActuator::Uniform(80.0),
        },
        load: Load {
            force: [0.0, -49.05],
            at: None,
            moment: None,
        },
        tolerance: Tolerance {
            force: [2.0, 2.0],
            moment: None,
        },
    });
    let mut rigid = presets::rigid_parallelogram();
    rigid.forces = Some(Forces {
        mass: None,
        gravity: None,
        tension: TensionBounds {
            min: PerActuator::List(vec![5.0, 4.0, 2.5, 0.0]),
            max: PerActuator::List(vec![50.0, 60.0, 50.0, 40.0]),
        },
        load: Load {
            force: [1.5, -49.05],
            at: Some([0.04, -0.01]),
            moment: Some(-0.25),
        },
        tolerance: Tolerance {
            force: [2.0, 0.5],
            moment: Some(0.5),
        },
    });
    rigid.cables[1].layer = 2;
    let mut layered = presets::rigid_traditional();
    layered.cables[0].layer = 1;
    layered.cables[2].layer = 1;
    layered.workspace.phi_range = Some([-0.5, 0.5]);
    layered.workspace.nphi = Some(21);
    vec![payload, rigid, layered]
}

/// Designs with issue 16's sections beyond payload3b-move's: a rigid platform with an
/// inertia and an offset centre of mass on a cubic path with velocities and a linear one.
fn motion_designs() -> Vec<Design> {
    let d = common::moving_rigid();
    let mut linear = presets::fig3a();
    linear.trajectory = Some(
        serde_json::from_str(
            r#"{"interpolation": "linear", "time_step": 0.1, "points": [
                {"t": 0, "pose": [0.2, 0.2]}, {"t": 1, "pose": [0.8, 0.5]}]}"#,
        )
        .unwrap(),
    );
    vec![d, linear]
}

/// Designs with a synthesis section: synth3b's requirement, and rigid8p's with every part
/// the page edits (a phi range, anchor and platform boxes, a list of two matrices, the wcw
/// objective, interference required).
fn synthesis_designs() -> Vec<Design> {
    let mut v: serde_json::Value =
        serde_json::from_str(&presets::rigid_parallelogram().to_json()).unwrap();
    let anchors: Vec<serde_json::Value> = (0..8)
        .map(|j| {
            let (x, y) = (
                if j % 4 < 2 { 0.0 } else { 1.0 },
                if j < 4 { 1.0 } else { 0.0 },
            );
            json!({"x": [x, x], "y": [y * 0.8, y * 0.8 + 0.2]})
        })
        .collect();
    let platform: Vec<serde_json::Value> = (0..8)
        .map(|j| json!({"x": [-0.02 - 0.01 * j as f64, 0.02], "y": [-0.05, 0.05]}))
        .collect();
    v["synthesis"] = json!({
        "region": {"x": [0.4, 0.6], "y": [0.4, 0.6], "phi_range": [-0.1, 0.1]},
        "anchors": anchors,
        "platform": platform,
        "actuators": 4,
        "transmission": [v["transmission"].clone(),
            [[1, 0, 0, 0, 0, 0, 0, 1], [0, 1, 1, 0, 0, 0, 0, 0],
             [0, 0, 0, 1, 1, 0, 0, 0], [0, 0, 0, 0, 0, 1, 1, 0]]],
        "objective": "wcw",
        "require": {"interference_free": true, "min_anchor_spacing": 0.01},
        "budget": {"evaluations": 2000},
        "seed": 7
    });
    let rigid = Design::from_json(&v.to_string()).expect("the rigid requirement is valid");
    let mut out: Vec<Design> = presets::requirements()
        .into_iter()
        .map(|p| p.design)
        .collect();
    out.push(rigid);
    out
}

fn link_corpus() -> Vec<LinkState> {
    let mut out = Vec::new();
    let designs = presets::all().into_iter().map(|p| p.design);
    let more = v2_designs().into_iter().chain(synthesis_designs());
    for (i, design) in designs.chain(more).enumerate() {
        // compare with a preset, or with a design of v2
        let compare = if i % 2 == 0 {
            presets::fig4a()
        } else {
            v2_designs()[i % 3].clone()
        };
        out.push(LinkState::of(design.clone()));
        out.push(LinkState {
            design,
            view: View {
                maps: vec![MapKind::StiffnessIndex, MapKind::WrenchClosure],
                compare: Some(Compare::Design(Box::new(compare))),
                pose: Some([0.3, 0.6]),
                phi: Some(0.2),
                embed: Embed {
                    enabled: true,
                    editors: true,
                    editable: false,
                },
            },
        });
    }
    out
}

fn body_of(text: &str) -> Vec<u8> {
    let blob = B64.decode(text.split_once('.').unwrap().1).unwrap();
    match blob[0] {
        0 => blob[1..].to_vec(),
        _ => miniz_oxide::inflate::decompress_to_vec(&blob[1..]).unwrap(),
    }
}

#[test]
fn fuzz_link_decoder() {
    let n = cases();
    let corpus = link_corpus();
    let texts: Vec<String> = corpus.iter().map(link::encode).collect();
    let bodies: Vec<Vec<u8>> = texts.iter().map(|t| body_of(t)).collect();
    let versions: Vec<&str> = texts.iter().map(|t| t.split_once('.').unwrap().0).collect();
    assert!(["v1", "v2", "v3"].iter().all(|v| versions.contains(v)));
    let tokens: [&[u8]; 7] = [b"v1.", b"#", b"v2.", b"v3.", b"AAAA", b"_-_-", b"=="];
    let mut rng = Rng(0x5eed_1234_abcd_0001);
    let (mut accepted, mut refused, mut accepted_v2) = (0u64, 0u64, 0u64);
    let start = Instant::now();
    for case in 0..n {
        let pick = rng.below(texts.len());
        let input: String = if rng.below(3) == 0 {
            // mutate the text
            let mut t = texts[pick].as_bytes().to_vec();
            let other = texts[rng.below(texts.len())].as_bytes();
            for _ in 0..1 + rng.below(4) {
                mutate(&mut rng, &mut t, other, &tokens);
            }
            String::from_utf8_lossy(&t).into_owned()
        } else {
            // mutate the body, then pack it stored or deflated
            let mut b = bodies[pick].clone();
            let other = &bodies[rng.below(bodies.len())];
            for _ in 0..1 + rng.below(4) {
                mutate(&mut rng, &mut b, other, &[]);
            }
            let mut blob = vec![(rng.below(2)) as u8];
            if blob[0] == 0 {
                blob.extend_from_slice(&b);
            } else {
                blob.extend_from_slice(&miniz_oxide::deflate::compress_to_vec(&b, 1));
                if rng.below(8) == 0 && blob.len() > 1 {
                    // damage the compressed stream too
                    let i = 1 + rng.below(blob.len() - 1);
                    blob[i] ^= 1 << rng.below(8);
                }
            }
            // its own version, or one time in eight another one
            let version = if rng.below(8) == 0 {
                ["v1", "v2", "v3"][rng.below(3)]
            } else {
                versions[pick]
            };
            format!("{version}.{}", B64.encode(blob))
        };
        let result = std::panic::catch_unwind(|| match link::decode(&input) {
            Ok(state) => {
                check_design(&state.design);
                if let Some(Compare::Design(d)) = &state.view.compare {
                    check_design(d);
                }
                let again = link::decode(&link::encode(&state)).expect("re-encoded link refused");
                assert_eq!(again, state, "link does not round-trip");
                true
            }
            Err(e) => {
                let msg = e.to_string();
                assert!(msg.starts_with("link: "), "message without 'link:': {msg}");
                assert!(!msg.contains('\n'), "multi-line message: {msg}");
                false
            }
        });
        match result {
            Ok(true) => {
                accepted += 1;
                accepted_v2 += input.contains("v2.") as u64;
            }
            Ok(false) => refused += 1,
            Err(_) => panic!("case {case}: decoder panicked on {input:?}"),
        }
    }
    println!(
        "fuzz link decoder: {n} inputs in {:.2} s, {accepted} accepted ({accepted_v2} of v2), \
         {refused} refused, 0 panics",
        start.elapsed().as_secs_f64()
    );
    assert_eq!(accepted + refused, n);
    // the corpus mutates into both valid and invalid links, of both versions
    if n >= 1000 {
        assert!(accepted > 0 && refused > 0 && accepted_v2 > 0);
    }
}

/// JSON pointers of every node of `v`.
fn pointers(v: &serde_json::Value, at: String, out: &mut Vec<String>) {
    match v {
        serde_json::Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                pointers(x, format!("{at}/{i}"), out);
            }
        }
        serde_json::Value::Object(o) => {
            for (k, x) in o {
                pointers(x, format!("{at}/{k}"), out);
            }
        }
        _ => {}
    }
    out.push(at);
}

/// Replaces, removes or repeats one node of a JSON value.
fn mutate_value(rng: &mut Rng, v: &mut serde_json::Value) {
    use serde_json::{Value, json};
    let mut all = Vec::new();
    pointers(v, String::new(), &mut all);
    let at = all[rng.below(all.len())].clone();
    let replacements = [
        json!(0),
        json!(-0.0),
        json!(1),
        json!(2),
        json!(-1),
        json!(0.5),
        json!(1e300),
        json!(-1e300),
        json!(1e-300),
        json!(1.0e6),
        json!(1.000001e6),
        json!(2048),
        json!(2049),
        json!(64),
        json!(65),
        json!(u64::MAX),
        json!(null),
        json!(true),
        json!("rigid"),
        json!("point"),
        json!(""),
        json!([]),
        json!({}),
        json!([0, 0]),
        json!([1, 1, 1, 1, 1, 1, 1, 1]),
        json!({"base": [0.5, 0.5]}),
        json!({"base": [0.5, 0.5], "platform": [0.1, 0.0]}),
    ];
    match rng.below(4) {
        0 | 1 => {
            if let Some(node) = v.pointer_mut(&at) {
                *node = replacements[rng.below(replacements.len())].clone();
            }
        }
        2 => {
            // remove it from its parent
            if let Some((parent, key)) = at.rsplit_once('/')
                && let Some(p) = v.pointer_mut(parent)
            {
                match p {
                    Value::Array(a) => {
                        if let Ok(i) = key.parse::<usize>()
                            && i < a.len()
                        {
                            a.remove(i);
                        }
                    }
                    Value::Object(o) => {
                        o.remove(key);
                    }
                    _ => {}
                }
            }
        }
        _ => {
            // repeat it in its parent array
            if let Some((parent, key)) = at.rsplit_once('/')
                && let Some(Value::Array(a)) = v.pointer_mut(parent)
                && let Ok(i) = key.parse::<usize>()
                && i < a.len()
            {
                let x = a[i].clone();
                for _ in 0..1 + rng.below(70) {
                    a.insert(i, x.clone());
                }
            }
        }
    }
}

/// Tokens spliced into design files: extreme numbers, wrong types, the new fields.
const DESIGN_TOKENS: [&[u8]; 43] = [
    b"\"mass\":{\"mass\":5,\"inertia\":0.1,\"com\":[0.01,0]},\"gravity\":[0,-9.81],",
    b"\"mass\":{\"mass\":-1}",
    b",\"trajectory\":{\"interpolation\":\"cubic\",\"time_step\":0.1,\"points\":[{\"t\":0,\"pose\":[0.3,0.3]},{\"t\":1,\"pose\":[0.6,0.6],\"velocity\":[0.1,0]}]}",
    b"\"interpolation\":\"linear\"",
    b"\"time_step\":1e-9",
    b"{\"t\":0.5,\"pose\":[0.4,0.5,0.1],\"acceleration\":[1,1,1]},",
    b"\"velocity\":[0,0]",
    b"\"actuators\":[3,5]",
    b"\"transmission\":\"fixed\"",
    b"\"objective\":\"gdi\"",
    b"\"objective\":\"wcw\"",
    b"\"budget\":{\"evaluations\":0}",
    b"\"region\":{\"x\":[0.4,0.6],\"y\":[0.4,0.6],\"phi_range\":[0.1,-0.1]}",
    b",\"layer\":1",
    b",\"layer\":65",
    b",\"phi_range\":[-0.5,0.5],\"nphi\":3",
    b",\"nphi\":1000000",
    b",\"forces\":{\"tension\":{\"min\":1,\"max\":2}}",
    b"\"load\":{\"force\":[0,-10],\"at\":[0.1,0],\"moment\":1}",
    b"\"tolerance\":{\"force\":[-1,1]}",
    b"\"min\":[1,2,3]",
    b"1e308",
    b"-1e308",
    b"1e999",
    b"NaN",
    b"-0",
    b"0.0",
    b"4294967297",
    b"18446744073709551616",
    b"null",
    b"true",
    b"[]",
    b"{}",
    b"\"\"",
    b"[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[",
    b"\"rigid\"",
    b"\"platform\":[0.1,0.2]",
    b",\"name\":\"x\"",
    b",\"characteristic_length\":0",
    b"\"nx\":2048,\"ny\":2048",
    b"\\u0000",
    b"\xf0\x9f\x92\xa9",
    b"\"\\ud800\"",
];

#[test]
fn fuzz_design_parser() {
    let n = cases();
    let mut corpus: Vec<Vec<u8>> = presets::all()
        .iter()
        .map(|p| p.design.to_json().into_bytes())
        .chain(v2_designs().iter().map(|d| d.to_json().into_bytes()))
        .chain(motion_designs().iter().map(|d| d.to_json().into_bytes()))
        .chain(synthesis_designs().iter().map(|d| d.to_json().into_bytes()))
        .collect();
    assert!(
        corpus
            .iter()
            .any(|c| String::from_utf8_lossy(c).contains("\"trajectory\""))
    );
    // compact forms and the short spellings (single E S, omitted platform points)
    corpus.extend(
        presets::all()
            .iter()
            .map(|p| serde_json::to_vec(&p.design).unwrap()),
    );
    corpus.push(
        br#"{"platform":"point","cables":[{"base":[0,1]},{"base":[1,1]},{"base":[0.5,0]}],
        "transmission":[[1,0,0],[0,1,0],[0,0,1]],"axial_stiffness":[1,2,3],
        "workspace":{"x":[0,1],"y":[0,1],"nx":5,"ny":5}}"#
            .to_vec(),
    );
    let tokens = DESIGN_TOKENS;
    let mut rng = Rng(0x5eed_5678_ef01_0002);
    let (mut accepted, mut refused) = (0u64, 0u64);
    let start = Instant::now();
    for case in 0..n {
        let pick = rng.below(corpus.len());
        let text = if rng.below(2) == 0 {
            // structured: a few values of the parsed design replaced, removed or repeated
            let mut v: serde_json::Value = serde_json::from_slice(&corpus[pick]).unwrap();
            for _ in 0..1 + rng.below(3) {
                mutate_value(&mut rng, &mut v);
            }
            v.to_string()
        } else {
            let mut t = corpus[pick].clone();
            let other = corpus[rng.below(corpus.len())].clone();
            for _ in 0..1 + rng.below(4) {
                mutate(&mut rng, &mut t, &other, &tokens);
            }
            String::from_utf8_lossy(&t).into_owned()
        };
        let result = std::panic::catch_unwind(|| match Design::from_json(&text) {
            Ok(d) => {
                check_design(&d);
                let again = Design::from_json(&d.to_json()).expect("re-written design refused");
                assert_eq!(again, d, "design does not round-trip");
                true
            }
            Err(e) => {
                assert!(!e.to_string().is_empty());
                false
            }
        });
        match result {
            Ok(true) => accepted += 1,
            Ok(false) => refused += 1,
            Err(_) => panic!("case {case}: parser panicked on {text:?}"),
        }
    }
    println!(
        "fuzz design parser: {n} inputs in {:.2} s, {accepted} accepted, {refused} refused, \
         0 panics",
        start.elapsed().as_secs_f64()
    );
    assert_eq!(accepted + refused, n);
    if n >= 1000 {
        assert!(accepted > 0 && refused > 0);
    }
}
