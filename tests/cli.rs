//! The `cdpr` command through `cdpr::cli::run` (no process spawned): its JSON parses and
//! matches the library, bad input gives exit status 2 and one line naming the field, and no
//! input whatsoever makes it panic (property tests over arbitrary JSON and strings).
// native only: proptest and the bitmap backend do not build for wasm32, and `wasm-pack test`
// builds every file in tests/ for the browser
#![cfg(not(target_arch = "wasm32"))]

mod common;

use cdpr::grid::{self, AverageOver, Grid};
use cdpr::{Design, Robot, presets};
use common::cdpr;
use proptest::prelude::*;
use serde_json::Value;

fn json(s: &str) -> Value {
    serde_json::from_str(s).unwrap_or_else(|e| panic!("not JSON ({e}): {s}"))
}

fn preset_json(id: &str) -> String {
    presets::get(id).unwrap().to_json()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// Exit status 2 and exactly one line on stderr that contains `field`.
#[track_caller]
fn assert_bad(args: &[&str], stdin: &[u8], field: &str) {
    let (code, out, err) = cdpr(args, stdin);
    assert_eq!(code, 2, "{args:?}: stdout {out} stderr {err}");
    assert!(out.is_empty(), "{args:?}: {out}");
    assert!(
        err.ends_with('\n') && err.matches('\n').count() == 1,
        "{args:?}: {err:?}"
    );
    assert!(err.contains(field), "{args:?}: '{field}' not in {err}");
}

#[test]
fn eval_matches_the_library() {
    for id in ["fig3a", "fig4b", "rigid8p"] {
        let (code, out, err) = cdpr(
            &["eval", "-", "--nx", "21", "--ny", "17"],
            preset_json(id).as_bytes(),
        );
        assert_eq!(code, 0, "{err}");
        assert!(err.is_empty());
        let v = json(&out);
        let mut d = presets::get(id).unwrap();
        (d.workspace.nx, d.workspace.ny) = (21, 17);
        let r = Robot::new(&d).unwrap();
        let g = grid::global_indices(&r, &Grid::of(&r), AverageOver::Wcw);
        assert_eq!(v["poses"], 21 * 17);
        assert_eq!(v["grid"]["nx"], 21);
        let gl = &v["global"];
        for (k, want) in [("gdi", g.gdi), ("gsi", g.gsi), ("gsm", g.gsm)] {
            let want = want.unwrap();
            assert!((f(&gl[k]) - want).abs() <= 1e-15 * want, "{id} {k}");
        }
        assert_eq!(f(&gl["wcw"]), g.wcw);
        assert_eq!(gl["averaged_over"], "wcw");
        assert_eq!(gl["wrench_closure_poses"], g.wrench_closure_poses);
        assert_eq!(gl["averaged_poses"], g.wrench_closure_poses);
        assert_eq!(gl["undefined"]["dexterity"], 0);
        assert!(v.get("maps").is_none());
        if id == "rigid8p" {
            assert_eq!(f(&v["characteristic_length"]), r.characteristic_length());
            assert!(v["note"].as_str().unwrap().contains("rotation scaled by L"));
        } else {
            assert!(v.get("characteristic_length").is_none());
        }
    }
    // --over grid
    let (code, out, _) = cdpr(
        &["eval", "-", "--over", "grid", "--nx=9", "--ny=9"],
        preset_json("fig4a").as_bytes(),
    );
    assert_eq!(code, 0);
    let v = json(&out);
    assert_eq!(v["global"]["averaged_over"], "grid");
    assert_eq!(v["global"]["averaged_poses"], 81);
}

/// The maps are row-major with x fastest, from y_min, and null where undefined: the grid of
/// x, y in {-1, 0, 1} puts four cells of Fig. 4b on its anchors.
#[test]
fn eval_maps_are_row_major_with_null_where_undefined() {
    let mut d: Design = presets::get("fig4b").unwrap();
    d.workspace.x = [-1.5, 1.5];
    d.workspace.y = [-1.5, 1.5];
    (d.workspace.nx, d.workspace.ny) = (3, 3);
    let (code, out, err) = cdpr(
        &["eval", "-", "--maps", "--over", "grid"],
        d.to_json().as_bytes(),
    );
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    let r = Robot::new(&d).unwrap();
    let g = Grid::of(&r);
    let maps = &v["maps"];
    for name in [
        "dexterity",
        "stiffness_index",
        "stiffness_magnitude",
        "wrench_closure",
    ] {
        assert_eq!(maps[name].as_array().unwrap().len(), 9, "{name}");
    }
    let mut nulls = 0;
    for row in 0..3 {
        for col in 0..3 {
            let p = row * 3 + col;
            let li = r.indices_at(g.x_at(col), g.y_at(row), 0.0);
            let got = &maps["dexterity"][p];
            match li.dexterity {
                None => {
                    assert!(got.is_null());
                    assert!(maps["stiffness_magnitude"][p].is_null());
                    nulls += 1;
                }
                Some(want) => assert_eq!(f(got) as f32, want as f32),
            }
            assert_eq!(maps["wrench_closure"][p], li.wrench_closure as u8);
        }
    }
    assert_eq!(nulls, 4);
    // anchors at (0, 0) = cell (1, 1) and (1, 0) = cell (2, 1): row-major, x fastest
    assert!(maps["dexterity"][4].is_null() && maps["dexterity"][5].is_null());
    assert!(!maps["dexterity"][3].is_null());
    assert_eq!(v["global"]["undefined"]["dexterity"], 4);
    assert!(f(&v["global"]["gdi"]).is_finite());
}

#[test]
fn pose_matches_analyse() {
    let (code, out, err) = cdpr(
        &["pose", "-", "0.5", "0.5"],
        preset_json("fig4b").as_bytes(),
    );
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    let h = 0.5f64.sqrt();
    for l in v["lengths"].as_array().unwrap() {
        assert!((f(l) - h).abs() < 1e-15);
    }
    assert_eq!(v["total_lengths"].as_array().unwrap().len(), 4);
    let a = v["wrench_matrix"].as_array().unwrap();
    assert_eq!(a.len(), 2);
    assert_eq!(a[0].as_array().unwrap().len(), 4);
    let j = v["jacobian"].as_array().unwrap();
    assert_eq!(j.len(), 4);
    assert_eq!(f(&j[2][1]), -f(&a[1][2]));
    let k = v["stiffness_matrix"].as_array().unwrap();
    assert!((f(&k[0][0]) - 2.0 * std::f64::consts::SQRT_2).abs() < 1e-14);
    assert_eq!(f(&v["dexterity"]), 1.0);
    assert!((f(&v["stiffness_index"]) - 1.0).abs() < 1e-15);
    assert!((f(&v["stiffness_magnitude"]) - 4.0).abs() < 1e-14);
    assert_eq!(v["wrench_closure"], true);

    // a rigid platform at an explicit orientation, against the library
    let (code, out, _) = cdpr(
        &["pose", "-", "0.55", "0.45", "0.1"],
        preset_json("rigid8p").as_bytes(),
    );
    assert_eq!(code, 0);
    let v = json(&out);
    let r = Robot::new(&presets::get("rigid8p").unwrap()).unwrap();
    let want = r.analyse(0.55, 0.45, 0.1).unwrap();
    assert_eq!(v["wrench_matrix"].as_array().unwrap().len(), 3);
    assert_eq!(f(&v["wrench_matrix"][2][1]), want.wrench_matrix[(2, 1)]);
    assert_eq!(
        f(&v["stiffness_matrix"][2][2]),
        want.stiffness_matrix[(2, 2)]
    );
    assert_eq!(f(&v["dexterity"]), want.indices.dexterity.unwrap());
    assert_eq!(f(&v["pose"]["phi"]), 0.1);
    assert_eq!(f(&v["characteristic_length"]), r.characteristic_length());
    // PHI defaults to the workspace's
    let (code, out, _) = cdpr(
        &["pose", "-", "0.55", "0.45"],
        preset_json("rigid8p").as_bytes(),
    );
    assert_eq!(code, 0);
    assert_eq!(f(&json(&out)["pose"]["phi"]), 0.0);
}

#[test]
fn presets_preset_table1_bench_help() {
    let (code, out, _) = cdpr(&["presets"], b"");
    assert_eq!(code, 0);
    for p in presets::all() {
        assert!(out.contains(p.id), "{out}");
    }
    let (code, out, _) = cdpr(&["presets", "--json"], b"");
    assert_eq!(code, 0);
    assert_eq!(json(&out).as_array().unwrap().len(), presets::all().len());
    for p in presets::all() {
        let (code, out, _) = cdpr(&["preset", p.id], b"");
        assert_eq!(code, 0);
        assert_eq!(Design::from_json(&out).unwrap(), p.design);
        // a printed preset is a design file the command reads back
        let (code, _, err) = cdpr(&["eval", "-", "--nx", "3", "--ny", "3"], out.as_bytes());
        assert_eq!(code, 0, "{err}");
    }
    let (code, out, _) = cdpr(&["table1", "--json"], b"");
    assert_eq!(code, 0);
    let rows = json(&out);
    assert_eq!(rows.as_array().unwrap().len(), 4);
    for (row, t) in rows.as_array().unwrap().iter().zip(presets::TABLE1) {
        assert_eq!(row["id"], t.id);
        let r = Robot::new(&presets::get(t.id).unwrap()).unwrap();
        let g = grid::global_indices(&r, &Grid::of(&r), AverageOver::Wcw);
        assert_eq!(f(&row["paper"]["gsm"]), t.values[2]);
        assert_eq!(f(&row["ours"]["gdi"]), g.gdi.unwrap());
        assert_eq!(f(&row["ours"]["wcw"]), g.wcw);
        let d = f(&row["difference"]["gsi"]);
        assert_eq!(d, g.gsi.unwrap() - t.values[1]);
    }
    let (code, out, _) = cdpr(&["table1"], b"");
    assert_eq!(code, 0);
    assert!(
        out.contains("fig4b") && out.contains("2.80") && out.contains("2.7825"),
        "{out}"
    );
    let (code, out, err) = cdpr(
        &["bench", "--n", "16", "--preset", "fig4a", "--repeat", "1"],
        b"",
    );
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("fig4a") && out.contains("M poses/s"), "{out}");
    let (code, out, _) = cdpr(&["bench", "--n", "8", "--repeat", "1", "--json"], b"");
    assert_eq!(code, 0);
    let figs = json(&out);
    assert_eq!(figs.as_array().unwrap().len(), presets::all().len());
    assert!(f(&figs[0]["best_poses_per_second"]) > 0.0);
    let (code, out, _) = cdpr(&["help"], b"");
    assert_eq!(code, 0);
    assert!(out.contains("cdpr eval DESIGN.json"));
}

/// A change made to a design file's JSON.
type Edit = fn(&mut Value);

/// A bad design file of every kind: status 2, one line, naming the field.
#[test]
fn bad_input_exits_2_with_one_line_naming_the_field() {
    let p = preset_json("fig4a");
    let edit = |f: &dyn Fn(&mut Value)| {
        let mut v = json(&p);
        f(&mut v);
        v.to_string()
    };
    let eval = ["eval", "-"];
    // not-a-number, in the several spellings JSON does not have
    for bad in ["NaN", "Infinity", "-Infinity", "nan", "1e999"] {
        let text = p.replacen(
            "\"base\": [\n        0.0",
            &format!("\"base\": [\n        {bad}"),
            1,
        );
        assert_ne!(text, p);
        assert_bad(&eval, text.as_bytes(), "cables[0].base[0]");
    }
    // one field edited: the message names it
    let edits: [(Edit, &str); 21] = [
        (|v| v["colour"] = "red".into(), "colour"),
        (|v| v["workspace"]["nz"] = 3.into(), "workspace.nz"),
        (
            |v| v["cables"][1]["tension"] = 3.into(),
            "cables[1].tension",
        ),
        (
            |v| v["transmission"][0] = Value::Array(vec![]),
            "transmission[0]",
        ),
        (
            |v| v["transmission"][1] = serde_json::json!([0, 0, 0]),
            "transmission[1]",
        ),
        (|v| v["transmission"][2][2] = 7.into(), "transmission[2][2]"),
        (|v| v["transmission"] = Value::Array(vec![]), "transmission"),
        (|v| v["workspace"]["nx"] = 100000.into(), "workspace.nx"),
        (|v| v["workspace"]["ny"] = 0.into(), "workspace.ny"),
        (|v| v["workspace"]["nx"] = (-3).into(), "workspace.nx"),
        (|v| v["workspace"]["nx"] = 2.5.into(), "workspace.nx"),
        (
            |v| v["workspace"]["x"] = serde_json::json!([1, 0]),
            "workspace.x",
        ),
        (
            |v| v["workspace"]["y"] = serde_json::json!([0, 1e300]),
            "workspace.y[1]",
        ),
        (|v| v["axial_stiffness"] = (-1).into(), "axial_stiffness"),
        (|v| v["axial_stiffness"] = "x".into(), "axial_stiffness"),
        (
            |v| v["axial_stiffness"] = serde_json::json!([1, 2]),
            "axial_stiffness",
        ),
        (|v| v["platform"] = "triangle".into(), "platform"),
        (
            |v| v["cables"][2]["base"] = serde_json::json!([1]),
            "cables[2].base",
        ),
        (
            |v| v["cables"][0]["platform"] = serde_json::json!([0.1, 0]),
            "cables[0].platform",
        ),
        (|v| v["cables"] = Value::Array(vec![]), "cables"),
        (|v| v["name"] = "x".repeat(500).into(), "name"),
    ];
    for (change, field) in edits {
        assert_bad(&eval, edit(&change).as_bytes(), field);
    }
    assert_bad(
        &eval,
        edit(&|v| {
            v.as_object_mut()
                .unwrap()
                .remove("workspace")
                .map(|_| ())
                .unwrap()
        })
        .as_bytes(),
        "workspace",
    );
    assert_bad(&eval, b"", "design file");
    assert_bad(&eval, b"[1, 2]", "design file");
    assert_bad(&eval, b"{\"platform\": \"point\",", "design file");
    assert_bad(&eval, format!("{p} {{}}").as_bytes(), "design file");
    assert_bad(&eval, b"\xff\xfe{}", "DESIGN.json");
    assert_bad(&["eval", "/no/such/design.json"], b"", "DESIGN.json");
}

/// Bad arguments: status 2, one line, naming the argument.
#[test]
fn bad_arguments_exit_2_with_one_line_naming_the_argument() {
    let p = preset_json("fig4a");
    let pb = p.as_bytes();
    assert_bad(&["eval", "-", "--nx", "0"], pb, "--nx");
    assert_bad(&["eval", "-", "--nx", "ten"], pb, "--nx");
    assert_bad(&["eval", "-", "--ny", "4096"], pb, "--ny");
    assert_bad(&["eval", "-", "--nx"], pb, "--nx");
    assert_bad(&["eval", "-", "--over", "all"], pb, "--over");
    assert_bad(&["eval", "-", "--maps=yes"], pb, "--maps");
    assert_bad(&["eval", "-", "--bogus"], pb, "--bogus");
    assert_bad(&["eval"], pb, "arguments");
    assert_bad(&["eval", "-", "extra"], pb, "arguments");
    assert_bad(&["pose", "-", "abc", "0.5"], pb, "X");
    assert_bad(&["pose", "-", "0.5", "NaN"], pb, "Y");
    assert_bad(&["pose", "-", "0.5", "inf"], pb, "Y");
    assert_bad(&["pose", "-", "0.5", "1e400"], pb, "Y");
    assert_bad(&["pose", "-", "0.5", "0.5", "0.3"], pb, "PHI");
    assert_bad(&["pose", "-", "0.5"], pb, "arguments");
    assert_bad(&["pose", "-", "0", "1"], pb, "cable 1 has zero length");
    assert_bad(
        &["pose", "-", "0.5", "0.5", "x"],
        preset_json("rigid8p").as_bytes(),
        "PHI",
    );
    assert_bad(&["preset", "fig9"], b"", "NAME");
    assert_bad(&["preset"], b"", "arguments");
    assert_bad(&["presets", "extra"], b"", "arguments");
    assert_bad(&["table1", "--csv"], b"", "--csv");
    assert_bad(&["bench", "--n", "0"], b"", "--n");
    assert_bad(&["bench", "--preset", "nope"], b"", "--preset");
    assert_bad(&["bench", "--repeat", "1000"], b"", "--repeat");
    assert_bad(&["frobnicate"], b"", "command");
    assert_bad(&[], b"", "command");
}

// ---------------------------------------------------------------- no panic on any input

/// Arbitrary JSON values, nested a few levels.
fn any_json() -> impl Strategy<Value = Value> {
    let leaf = prop_oneof![
        Just(Value::Null),
        any::<bool>().prop_map(Value::Bool),
        any::<i64>().prop_map(Value::from),
        any::<u64>().prop_map(Value::from),
        prop_oneof![
            any::<f64>(),
            -3.0f64..3.0,
            Just(0.0),
            Just(-0.0),
            Just(1e308),
            Just(5e-324)
        ]
        .prop_map(|x| serde_json::Number::from_f64(x).map_or(Value::Null, Value::Number)),
        ".{0,12}".prop_map(Value::String),
        prop_oneof![Just("point"), Just("rigid"), Just("wcw")]
            .prop_map(|s| Value::String(s.into())),
    ];
    leaf.prop_recursive(4, 48, 6, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..6).prop_map(Value::Array),
            prop::collection::vec(
                (
                    prop_oneof![
                        Just("name".to_string()),
                        Just("platform".to_string()),
                        Just("cables".to_string()),
                        Just("base".to_string()),
                        Just("transmission".to_string()),
                        Just("axial_stiffness".to_string()),
                        Just("workspace".to_string()),
                        Just("nx".to_string()),
                        Just("x".to_string()),
                        "[a-z_]{0,8}",
                    ],
                    inner
                ),
                0..6
            )
            .prop_map(|kv| Value::Object(kv.into_iter().collect())),
        ]
    })
}

/// Every JSON pointer into `v`.
fn pointers(v: &Value, at: String, out: &mut Vec<String>) {
    out.push(at.clone());
    match v {
        Value::Array(a) => a
            .iter()
            .enumerate()
            .for_each(|(i, x)| pointers(x, format!("{at}/{i}"), out)),
        Value::Object(o) => o
            .iter()
            .for_each(|(k, x)| pointers(x, format!("{at}/{k}"), out)),
        _ => {}
    }
}

/// One call: no panic (a panic fails the test), status 0 or 2; on 2 exactly one line on
/// stderr; on 0 JSON on stdout.
fn check(args: &[&str], stdin: &[u8]) -> Result<(), TestCaseError> {
    let (code, out, err) = cdpr(args, stdin);
    prop_assert!(code == 0 || code == 2, "{args:?}: status {code}");
    if code == 2 {
        prop_assert!(
            err.ends_with('\n') && err.matches('\n').count() == 1,
            "{err:?}"
        );
        prop_assert!(out.is_empty());
    } else if args[0] != "presets" && args[0] != "table1" && args[0] != "help" {
        prop_assert!(serde_json::from_str::<Value>(&out).is_ok(), "{out}");
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// A preset with one value, anywhere in it, replaced by arbitrary JSON: reaches every
    /// field's validation, not only the parser's first line of defence.
    #[test]
    fn mutated_presets_never_panic(
        which in 0usize..6,
        at in any::<prop::sample::Index>(),
        value in any_json(),
        pose in (-2.0f64..3.0, -2.0f64..3.0),
    ) {
        let id = presets::all()[which].id;
        let mut v = json(&preset_json(id));
        let mut ps = Vec::new();
        pointers(&v, String::new(), &mut ps);
        let p = at.get(&ps).clone();
        if p.is_empty() { v = value } else { *v.pointer_mut(&p).unwrap() = value }
        let text = v.to_string();
        check(&["eval", "-", "--nx", "5", "--ny", "4", "--maps"], text.as_bytes())?;
        let (x, y) = (pose.0.to_string(), pose.1.to_string());
        check(&["pose", "-", &x, &y], text.as_bytes())?;
    }

    /// Arbitrary JSON as the design file.
    #[test]
    fn arbitrary_json_never_panics(value in any_json()) {
        check(&["eval", "-", "--nx", "3", "--ny", "3"], value.to_string().as_bytes())?;
    }

    /// Arbitrary bytes on standard input and arbitrary strings as arguments.
    #[test]
    fn arbitrary_text_and_arguments_never_panic(
        stdin in prop::collection::vec(any::<u8>(), 0..200),
        cmd in prop_oneof![
            Just("eval".to_string()), Just("pose".to_string()), Just("preset".to_string()),
            Just("presets".to_string()), Just("help".to_string()), ".{0,6}"
        ],
        args in prop::collection::vec(
            prop_oneof![Just("-".to_string()), Just("--nx".to_string()), Just("--maps".to_string()),
                        Just("--over".to_string()), Just("--json".to_string()), Just("0.5".to_string()),
                        Just("fig3a".to_string()), ".{0,10}"],
            0..5),
    ) {
        if cmd == "bench" || cmd == "table1" {
            return Ok(()); // fixed work, no input to speak of: tested above
        }
        let mut all = vec![cmd.as_str()];
        all.extend(args.iter().map(|s| s.as_str()));
        check(&all, &stdin)?;
    }
}

/// A stdout that refuses every write with `kind`.
struct Broken(std::io::ErrorKind);

impl std::io::Write for Broken {
    fn write(&mut self, _: &[u8]) -> std::io::Result<usize> {
        Err(std::io::Error::new(self.0, "refused"))
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// Output that cannot be written is status 1 (not 2: the input was fine), with one line; a
/// broken pipe (the reader closed it, as `| head` does) is status 0 and says nothing.
#[test]
fn unwritable_output_is_status_1_and_a_closed_pipe_is_quiet() {
    for args in [
        vec!["presets"],
        vec!["preset", "fig3a"],
        vec!["table1", "--json"],
    ] {
        let args: Vec<String> = args.iter().map(|s| s.to_string()).collect();
        let mut err = Vec::new();
        let mut out = Broken(std::io::ErrorKind::Other);
        let code = cdpr::cli::run(&args, &mut &b""[..], &mut out, &mut err);
        let err = String::from_utf8(err).unwrap();
        assert_eq!(code, 1, "{args:?}");
        assert!(err.contains("cannot write the output") && err.matches('\n').count() == 1);
        let mut err = Vec::new();
        let mut out = Broken(std::io::ErrorKind::BrokenPipe);
        let code = cdpr::cli::run(&args, &mut &b""[..], &mut out, &mut err);
        assert_eq!((code, err.as_slice()), (0, &b""[..]), "{args:?}");
    }
}

/// `cdpr ARGS` as a process (the built binary) with the design on standard input, whose
/// standard output is read for `keep` bytes and then closed: (exit status, what was read,
/// standard error).
fn spawn_and_close_early(args: &[&str], design: &str, keep: usize) -> (i32, Vec<u8>, String) {
    use std::io::{Read, Write};
    use std::process::{Command, Stdio};
    let mut child = Command::new(env!("CARGO_BIN_EXE_cdpr"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the built cdpr runs");
    let mut stdin = child.stdin.take().unwrap();
    stdin.write_all(design.as_bytes()).unwrap();
    drop(stdin);
    let mut stdout = child.stdout.take().unwrap();
    let mut head = vec![0; keep];
    stdout.read_exact(&mut head).unwrap();
    drop(stdout); // the reader goes away, as `head` does
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    let status = child.wait().unwrap();
    (status.code().unwrap_or(-1), head, err)
}

/// `cdpr eval --maps | head -c 100` and `cdpr explore ... | head -c 100`: exit 0 and no error
/// on standard error. Both answers are far longer than a pipe's buffer (64 KiB on Linux): the
/// maps of fig3a's 101 x 101 grid are ~350 kB, explore's 966 candidates one line each ~140 kB,
/// so the command is still writing when the reader leaves and its next write meets the closed
/// pipe.
#[test]
fn a_reader_closing_the_pipe_early_is_a_quiet_success() {
    let fig3a = preset_json("fig3a");
    let (code, head, err) = spawn_and_close_early(&["eval", "-", "--maps"], &fig3a, 100);
    assert!(
        head.starts_with(b"{\"name\":"),
        "{}",
        String::from_utf8_lossy(&head)
    );
    assert_eq!((code, err.as_str()), (0, ""));
    let args = ["explore", "-", "--actuators", "3", "--nx", "8", "--ny", "8"];
    let (code, head, err) = spawn_and_close_early(&args, &fig3a, 100);
    assert!(head.starts_with(b"[\n  {\"index\":"));
    // only the notes explore always writes (the count and the estimate, and the progress of a
    // run estimated at over 3 s, as on a busy machine): no error about the closed pipe
    assert_eq!(code, 0, "{err}");
    assert!(err.starts_with("explore: 966 candidates, about "), "{err}");
    assert!(
        err.lines().all(|l| l.starts_with("explore: ")) && !err.contains("cannot write"),
        "{err}"
    );
}

// ---------------------------------------------------------------- help, clap's errors

/// Every subcommand answers `--help` and `cdpr help CMD` with the same text (exit 0, on
/// standard output, nothing on standard error), naming its own usage.
#[test]
fn every_subcommand_answers_help() {
    for cmd in [
        "eval",
        "pose",
        "presets",
        "preset",
        "table1",
        "bench",
        "link",
        "unlink",
        "explore",
        "merge",
        "bench-explore",
    ] {
        let (code, out, err) = cdpr(&[cmd, "--help"], b"");
        assert_eq!((code, err.as_str()), (0, ""), "{cmd}");
        assert!(out.contains(&format!("Usage: cdpr {cmd}")), "{cmd}: {out}");
        let (code, via_help, _) = cdpr(&["help", cmd], b"");
        assert_eq!(code, 0, "{cmd}");
        assert_eq!(via_help, out, "{cmd}");
        // -h is the short form
        assert_eq!(cdpr(&[cmd, "-h"], b"").0, 0);
    }
    let (code, out, _) = cdpr(&["--help"], b"");
    assert_eq!(code, 0);
    assert!(out.contains("cdpr eval DESIGN.json") && out.contains("bench-explore"));
    // `cdpr help` of something that is not a command is a usage error like any other
    assert_bad(&["help", "frobnicate"], b"", "command");
}

/// clap's errors, reduced to the one line: the argument first, then what is wrong, then where
/// the help is.
#[test]
fn argument_errors_are_one_line_with_the_argument_first() {
    let p = preset_json("fig4a");
    let pb = p.as_bytes();
    for (args, want) in [
        (
            vec!["eval", "-", "--nx", "0"],
            "cdpr: --nx: '0' is not a whole number from 1 to 2048: give the cells along x \
             (see cdpr eval --help)\n",
        ),
        (
            vec!["eval", "-", "--bogus"],
            "cdpr: --bogus: unknown option for `cdpr eval` (see cdpr eval --help)\n",
        ),
        (
            vec!["eval", "-", "--mpas"],
            "cdpr: --mpas: unknown option for `cdpr eval`: did you mean --maps? \
             (see cdpr eval --help)\n",
        ),
        (
            vec!["eval"],
            "cdpr: arguments: missing DESIGN.json (see cdpr eval --help)\n",
        ),
        (
            vec!["pose", "-", "0.5", "0.5", "0.1", "7"],
            "cdpr: arguments: unexpected '7' (see cdpr pose --help)\n",
        ),
    ] {
        let (code, out, err) = cdpr(&args, pb);
        assert_eq!((code, out.as_str()), (2, ""), "{args:?}");
        assert_eq!(err, want, "{args:?}");
    }
    // an option given twice is refused, naming it
    assert_bad(&["eval", "-", "--nx", "3", "--nx", "4"], pb, "--nx");
}

/// Negative numbers are values, not options: a pose left of the origin, and a lower bound.
#[test]
fn negative_numbers_stay_positional() {
    let mut d = presets::fig4b();
    d.workspace.x = [-1.0, 1.0];
    let r = Robot::new(&d).unwrap();
    let (code, out, err) = cdpr(&["pose", "-", "-0.5", "0.2"], d.to_json().as_bytes());
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    assert_eq!(f(&v["pose"]["x"]), -0.5);
    let want = r.analyse(-0.5, 0.2, 0.0).unwrap();
    assert_eq!(f(&v["lengths"][0]), want.lengths[0]);
    // (-0.5, 0.2) from anchor 1 at (0, 1): length sqrt(0.5^2 + 0.8^2) = sqrt(0.89)
    assert!((f(&v["lengths"][0]) - 0.89f64.sqrt()).abs() < 1e-15);
    let (code, _, err) = cdpr(
        &[
            "explore",
            "-",
            "--actuators",
            "2",
            "--nx",
            "4",
            "--ny",
            "4",
            "--min-gsi",
            "-1",
        ],
        d.to_json().as_bytes(),
    );
    assert_eq!(code, 0, "{err}");
}

// ---------------------------------------------------------------- long explorer runs

/// A design of `k` cables at distinct anchors round the unit square, all on one actuator.
fn many_cables(k: usize) -> String {
    let mut d = presets::fig4b();
    let base = d.cables[0].clone();
    d.cables = (0..k)
        .map(|j| {
            let t = j as f64 / k as f64 * std::f64::consts::TAU;
            let mut c = base.clone();
            c.base = [0.5 + t.cos(), 0.5 + t.sin()];
            c
        })
        .collect();
    d.transmission = vec![vec![1; k]];
    d.to_json()
}

/// 20 cables and 8 actuators are S(20, 8) = 15,170,932,662,679 candidates: refused at once
/// (the enumeration would never end, so the test finishing shows it did not start), naming
/// the count, the cap and the ways out.
#[test]
fn explore_refuses_a_run_above_the_cap_at_once() {
    let design = many_cables(20);
    assert!(Design::from_json(&design).is_ok());
    let (code, out, err) = cdpr(&["explore", "-", "--actuators", "8"], design.as_bytes());
    assert_eq!((code, out.as_str()), (2, ""));
    assert_eq!(err.lines().count(), 1, "{err}");
    for want in [
        "--max-candidates",
        "15170932662679 candidates",
        "the cap of 10000000",
        "--shard",
        "--distinct",
        // ceil(15170932662679 / 10^7) shards of at most the cap
        "N = 1517094 or more",
    ] {
        assert!(err.contains(want), "'{want}' not in {err}");
    }
    // the count alone is still given
    let (code, out, _) = cdpr(
        &["explore", "-", "--actuators", "8", "--count"],
        design.as_bytes(),
    );
    assert_eq!(code, 0);
    assert_eq!(json(&out)["candidates"], 15_170_932_662_679u64);
    // fig3a, 8 cables and 4 actuators: 1701 candidates; a cap of 1000 refuses the run, and
    // the half that shard 1/2 holds (indices 0 to floor(1701 / 2) - 1: 850) passes it
    let fig3a = preset_json("fig3a");
    let small = ["explore", "-", "--actuators", "4", "--nx", "4", "--ny", "4"];
    let (code, _, err) = cdpr(
        &[&small[..], &["--max-candidates", "1000"]].concat(),
        fig3a.as_bytes(),
    );
    assert_eq!(code, 2);
    assert!(
        err.contains("1701 candidates") && err.contains("N = 2 or more"),
        "{err}"
    );
    let (code, out, err) = cdpr(
        &[
            &small[..],
            &["--max-candidates", "1000", "--shard", "1/2", "--top", "0"],
        ]
        .concat(),
        fig3a.as_bytes(),
    );
    assert_explored(code, &err);
    assert_eq!(json(&out).as_array().unwrap().len(), 850);
    assert_bad(
        &[&small[..], &["--max-candidates", "0"]].concat(),
        fig3a.as_bytes(),
        "--max-candidates",
    );
}

/// A small run prints only the count and the estimate on standard error; with `--progress` it
/// also prints the time taken last, and its answer is the same.
#[test]
fn explore_prints_count_and_estimate() {
    let fig3a = preset_json("fig3a");
    let small = [
        "explore",
        "-",
        "--actuators",
        "3",
        "--nx",
        "6",
        "--ny",
        "6",
        "--top",
        "0",
    ];
    let (code, quiet, err) = cdpr(&small, fig3a.as_bytes());
    assert_explored(code, &err);
    let (code, loud, err) = cdpr(&[&small[..], &["--progress"]].concat(), fig3a.as_bytes());
    assert_eq!(code, 0, "{err}");
    assert_eq!(loud, quiet);
    let lines: Vec<&str> = err.lines().collect();
    // S(8, 3) = 966 candidates
    assert!(
        lines[0].starts_with("explore: 966 candidates, about ") && lines[0].contains(" s on "),
        "{err}"
    );
    assert!(
        lines[lines.len() - 1].starts_with("explore: 966 candidates in "),
        "{err}"
    );
    // a few lines at most: the estimate, three quarters, the end
    assert!(lines.len() <= 5, "{err}");
    assert_eq!(json(&loud).as_array().unwrap().len(), 966);
}

/// `(index, gdi, gsi, wcw)` of each candidate of an explore or merge output.
fn gdi_gsi_wcw(out: &str) -> Vec<(u64, Option<f64>, Option<f64>, f64)> {
    json(out)
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            let g = &c["global"];
            (
                c["index"].as_u64().unwrap(),
                g["gdi"].as_f64(),
                g["gsi"].as_f64(),
                f(&g["wcw"]),
            )
        })
        .collect()
}

/// The selection flags of `cdpr explore` and `cdpr merge` against a brute-force reference on
/// the whole run: `--min-wcw` then `--pareto gdi,gsi` (kept: no other passing candidate at least
/// as good in both and better in one, checked pair by pair) then `--rank gsi` (ties by index)
/// then `--top`; and `cdpr merge --distinct DESIGN.json` of two shards equals
/// `cdpr explore --distinct`.
#[test]
fn selection_flags_match_a_brute_force_reference() {
    let fig3a = preset_json("fig3a");
    let base = ["explore", "-", "--actuators", "3", "--nx", "7", "--ny", "7"];
    let run = |extra: &[&str]| {
        let (code, out, err) = cdpr(&[&base[..], extra].concat(), fig3a.as_bytes());
        assert_explored(code, &err);
        out
    };
    let all = gdi_gsi_wcw(&run(&["--top", "0"]));
    assert_eq!(all.len(), 966);
    let passed: Vec<_> = all.iter().filter(|c| c.3 >= 0.3).copied().collect();
    let dominated = |a: &(u64, Option<f64>, Option<f64>, f64)| {
        let (Some(x), Some(y)) = (a.1, a.2) else {
            return true;
        };
        passed.iter().any(|b| match (b.1, b.2) {
            (Some(bx), Some(by)) => bx >= x && by >= y && (bx > x || by > y),
            _ => false,
        })
    };
    let mut want: Vec<_> = passed.iter().filter(|c| !dominated(c)).copied().collect();
    assert!(
        want.len() >= 2,
        "a front of one point tests little: {want:?}"
    );
    want.sort_by(|a, b| b.2.unwrap().total_cmp(&a.2.unwrap()).then(a.0.cmp(&b.0)));
    want.truncate(3);
    let got = gdi_gsi_wcw(&run(&[
        "--min-wcw",
        "0.3",
        "--pareto",
        "gdi,gsi",
        "--rank",
        "gsi",
        "--top",
        "3",
    ]));
    assert_eq!(got, want);
    // merge --distinct of two shards = explore --distinct
    let dir = std::env::temp_dir().join(format!("cdpr-cli-sel-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let design = dir.join("fig3a.json");
    std::fs::write(&design, &fig3a).unwrap();
    let mut args = vec!["merge".to_string(), "--top".into(), "0".into()];
    for i in 1..=2 {
        let p = dir.join(format!("p{i}.json"));
        std::fs::write(&p, run(&["--top", "0", "--shard", &format!("{i}/2")])).unwrap();
        args.push(p.to_string_lossy().into_owned());
    }
    args.extend(["--distinct".into(), design.to_string_lossy().into_owned()]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let (code, merged, err) = cdpr(&args, b"");
    assert_eq!((code, err.as_str()), (0, ""));
    let distinct = run(&["--top", "0", "--distinct"]);
    assert_eq!(merged, distinct);
    assert!(gdi_gsi_wcw(&distinct).len() < all.len());
    std::fs::remove_dir_all(&dir).unwrap();
    // the core's message names no flag; the command line puts the argument first
    let (code, _, err) = cdpr(
        &[&base[..], &["--rank", "speed"]].concat(),
        fig3a.as_bytes(),
    );
    assert_eq!(code, 2);
    assert!(
        err.starts_with("cdpr: --rank: 'speed' is not an index: give gdi")
            && err.matches("--rank").count() == 1,
        "{err}"
    );
}

// ---------------------------------------------------------------- cdpr pose with forces

/// A design's JSON with `forces` set to `forces`.
fn with_forces(design: &str, forces: Value) -> String {
    let mut v = json(design);
    v["forces"] = forces;
    v.to_string()
}

/// The square of side 1, one cable per corner, one actuator per cable.
fn square(platform: &str, points: [[f64; 2]; 4]) -> String {
    let cables: Vec<Value> = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]
        .iter()
        .zip(points)
        .map(|(a, b)| match platform {
            "point" => serde_json::json!({ "base": a }),
            _ => serde_json::json!({ "base": a, "platform": b }),
        })
        .collect();
    serde_json::json!({
        "platform": platform,
        "cables": cables,
        "transmission": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]],
        "workspace": { "x": [0.1, 0.9], "y": [0.1, 0.9], "nx": 3, "ny": 3 },
    })
    .to_string()
}

fn pose_json(args: &[&str], design: &str) -> Value {
    let (code, out, err) = cdpr(&[&["pose", "-"], args].concat(), design.as_bytes());
    assert_eq!((code, err.as_str()), (0, ""), "{args:?}");
    json(&out)
}

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(f).collect()
}

/// The output's wrench matrix A (n x m, the moment row in N m per N).
fn wrench_matrix(v: &Value) -> Vec<Vec<f64>> {
    v["wrench_matrix"]
        .as_array()
        .unwrap()
        .iter()
        .map(numbers)
        .collect()
}

/// An independent reference for m = n + 1 actuators: the tensions with A tau = w form the line
/// tau0 + s v (tau0 = A^T (A A^T)^-1 w, v the null vector of A from its n x n minors), the
/// bounds cut it to an interval of s, and |tau|^2 is a parabola in s: its minimum clamped to
/// the interval. `None` when the interval is empty.
fn min_norm_on_the_line(a: &[Vec<f64>], w: &[f64], lo: f64, hi: f64) -> Option<Vec<f64>> {
    use nalgebra::{DMatrix, DVector};
    let (n, m) = (a.len(), a[0].len());
    assert_eq!(m, n + 1);
    let am = DMatrix::from_fn(n, m, |r, c| a[r][c]);
    let tau0 = am.transpose() * (&am * am.transpose()).try_inverse()? * DVector::from_row_slice(w);
    let v: Vec<f64> = (0..m)
        .map(|k| {
            let minor = DMatrix::from_fn(n, n, |r, c| a[r][if c < k { c } else { c + 1 }]);
            if k % 2 == 0 {
                minor.determinant()
            } else {
                -minor.determinant()
            }
        })
        .collect();
    let (mut s_lo, mut s_hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for i in 0..m {
        if v[i].abs() < 1e-14 {
            if tau0[i] < lo || tau0[i] > hi {
                return None;
            }
            continue;
        }
        let (p, q) = ((lo - tau0[i]) / v[i], (hi - tau0[i]) / v[i]);
        s_lo = s_lo.max(p.min(q));
        s_hi = s_hi.min(p.max(q));
    }
    if s_lo > s_hi {
        return None;
    }
    let vv: f64 = v.iter().map(|x| x * x).sum();
    let s = (-(0..m).map(|i| tau0[i] * v[i]).sum::<f64>() / vv).clamp(s_lo, s_hi);
    Some((0..m).map(|i| tau0[i] + s * v[i]).collect())
}

/// The centre of the symmetric square with a point platform: the unit vectors are the
/// diagonals, so with bounds [5, 50] W is the square of half-width 2 x 22.5 = 45 N along each
/// diagonal around 0, and the margin for the weight 49.05 N and a tolerance of 2 N each way
/// is 45 - (49.05 + 2 + 2) / sqrt(2) = 7.487...; the tensions are 5, 5 (the lower cables, at
/// their bound) and 5 + 49.05 / sqrt(2) (the upper ones), so the tension margin is 0. A
/// design without `forces` prints the fields it printed before (and the contacts).
#[test]
fn pose_forces_at_the_centre_of_the_square() {
    let plain = square("point", [[0.0; 2]; 4]);
    // the top-level keys in the order printed (two spaces in)
    let keys = |design: &str, args: &[&str]| -> Vec<String> {
        let (_, out, _) = cdpr(&[&["pose", "-"], args].concat(), design.as_bytes());
        out.lines()
            .filter_map(|l| l.strip_prefix("  \""))
            .map(|l| l.split('"').next().unwrap().to_string())
            .collect()
    };
    let before = [
        "name",
        "platform",
        "pose",
        "lengths",
        "unit_vectors",
        "total_lengths",
        "wrench_matrix",
        "jacobian",
        "stiffness_matrix",
        "dexterity",
        "stiffness_index",
        "stiffness_magnitude",
        "wrench_closure",
    ];
    // every design then gets the cable contacts (issue 10); the forces come between
    let contacts = ["interference", "platform_crossing"];
    assert_eq!(
        keys(&plain, &["0.5", "0.5"]),
        [&before[..], &contacts[..]].concat()
    );
    let design = with_forces(
        &plain,
        serde_json::json!({
            "tension": { "min": 5.0, "max": 50.0 },
            "load": { "force": [0.0, -49.05] },
            "tolerance": { "force": [2.0, 2.0] },
        }),
    );
    let v = pose_json(&["0.5", "0.5"], &design);
    let mut after: Vec<&str> = before.to_vec();
    after.extend([
        "wrench_feasible",
        "capacity_margin",
        "tensions",
        "tension_margin",
    ]);
    after.extend(contacts);
    assert_eq!(keys(&design, &["0.5", "0.5"]), after);
    let r2 = std::f64::consts::SQRT_2;
    // a few roundings of numbers of size 50: 1e-12 is some 100 ulps
    assert!(
        (f(&v["capacity_margin"]) - (45.0 - 53.05 / r2)).abs() < 1e-12,
        "{v}"
    );
    assert_eq!(v["wrench_feasible"], true);
    let b = 5.0 + 49.05 / r2;
    for (got, want) in numbers(&v["tensions"]).iter().zip([5.0, 5.0, b, b]) {
        assert!((got - want).abs() < 1e-12, "{v}");
    }
    assert!(f(&v["tension_margin"]).abs() < 1e-12);
    // 200 N is more than the square holds: margin 45 - 204 / sqrt(2) < 0, no tensions
    let heavy = with_forces(
        &plain,
        serde_json::json!({
            "tension": { "min": 5.0, "max": 50.0 },
            "load": { "force": [0.0, -200.0] },
            "tolerance": { "force": [2.0, 2.0] },
        }),
    );
    let v = pose_json(&["0.5", "0.5"], &heavy);
    assert!(
        (f(&v["capacity_margin"]) - (45.0 - 204.0 / r2)).abs() < 1e-12,
        "{v}"
    );
    assert_eq!(v["wrench_feasible"], false);
    assert!(
        v["tensions"].is_null() && v["tension_margin"].is_null(),
        "{v}"
    );
    assert_eq!(keys(&heavy, &["0.5", "0.5"]), after);
}

/// A point triangle (m = n + 1) carrying 30 N at an unsymmetric pose: the tensions equal the
/// reference on the line of solutions, hold the load, and the tension margin is theirs; the
/// capacity margin is that of the output's own columns with the box built here.
#[test]
fn pose_forces_of_a_point_triangle() {
    let design = serde_json::json!({
        "platform": "point",
        "cables": [{ "base": [0.0, 0.0] }, { "base": [1.0, 0.0] }, { "base": [0.4, 1.0] }],
        "transmission": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
        "workspace": { "x": [0.2, 0.8], "y": [0.1, 0.6], "nx": 3, "ny": 3 },
        "forces": {
            "tension": { "min": 2.0, "max": 60.0 },
            "load": { "force": [3.0, -30.0] },
            "tolerance": { "force": [1.0, 0.5] },
        },
    })
    .to_string();
    let v = pose_json(&["0.45", "0.35"], &design);
    let a = wrench_matrix(&v);
    let w = [-3.0, 30.0];
    let want = min_norm_on_the_line(&a, &w, 2.0, 60.0).unwrap();
    let tau = numbers(&v["tensions"]);
    // tensions of size 30 through two different 3 x 3 eliminations: 1e-10 is about 1e5 ulps
    for (t, r) in tau.iter().zip(&want) {
        assert!((t - r).abs() < 1e-10, "{tau:?} against {want:?}");
    }
    for (row, wr) in a.iter().zip(w) {
        let s: f64 = row.iter().zip(&tau).map(|(x, t)| x * t).sum();
        assert!((s - wr).abs() < 1e-10);
    }
    let tm = tau
        .iter()
        .map(|t| (t - 2.0).min(60.0 - t))
        .fold(f64::INFINITY, f64::min);
    assert!((f(&v["tension_margin"]) - tm).abs() < 1e-12);
    assert!(tm > 0.0 || tau.iter().any(|&t| t == 2.0 || t == 60.0));
    let cols: Vec<[f64; 2]> = (0..3).map(|i| [a[0][i], a[1][i]]).collect();
    let margin =
        cdpr::forces::capacity_margin_2d(&cols, &[2.0; 3], &[60.0; 3], w, [1.0, 0.5]).unwrap();
    assert_eq!(f(&v["capacity_margin"]), margin);
    assert_eq!(v["wrench_feasible"], margin >= 0.0);
    assert!(margin > 0.0, "the test wants a feasible pose: {margin}");
}

/// rigid4x's geometry (crossed cables, m = n + 1 = 4) carrying 20 N down, applied at
/// `at` = (0.03, 0) of the platform frame, at phi = 0.2: the moment about the reference point
/// is (R(phi) at) x f = 0.03 cos(0.2) (-20) N m, and the tensions must hold it in the output's
/// moment row (N m per N); they equal the reference on the line of solutions, and differ from
/// those of the same load at the reference point (so the moment does enter). The capacity
/// margin is that of the columns with the moment row over L and the box (0, 20, -M / L).
#[test]
fn pose_forces_of_a_rigid_platform_with_an_offset_load() {
    let h = 0.05;
    let plain = square("rigid", [[h, -h], [-h, -h], [-h, h], [h, h]]);
    let forces = |at: [f64; 2]| {
        serde_json::json!({
            "tension": { "min": 1.0, "max": 100.0 },
            "load": { "force": [0.0, -20.0], "at": at },
        })
    };
    let phi = 0.2f64;
    let moment = 0.03 * phi.cos() * -20.0 - 0.03 * phi.sin() * 0.0;
    let v = pose_json(
        &["0.4", "0.6", "0.2"],
        &with_forces(&plain, forces([0.03, 0.0])),
    );
    let a = wrench_matrix(&v);
    assert_eq!(a.len(), 3);
    let w = [0.0, 20.0, -moment];
    let tau = numbers(&v["tensions"]);
    let want = min_norm_on_the_line(&a, &w, 1.0, 100.0).unwrap();
    for (t, r) in tau.iter().zip(&want) {
        assert!((t - r).abs() < 1e-9, "{tau:?} against {want:?}");
    }
    for (row, wr) in a.iter().zip(w) {
        let s: f64 = row.iter().zip(&tau).map(|(x, t)| x * t).sum();
        assert!((s - wr).abs() < 1e-9, "{s} against {wr}");
    }
    let at_reference = pose_json(
        &["0.4", "0.6", "0.2"],
        &with_forces(&plain, forces([0.0; 2])),
    );
    let t0 = numbers(&at_reference["tensions"]);
    assert!(
        tau.iter().zip(&t0).any(|(a, b)| (a - b).abs() > 0.1),
        "{tau:?} {t0:?}"
    );
    let l = f(&v["characteristic_length"]);
    assert!((l - h * std::f64::consts::SQRT_2).abs() < 1e-15);
    let cols: Vec<[f64; 3]> = (0..4).map(|i| [a[0][i], a[1][i], a[2][i] / l]).collect();
    let margin = cdpr::forces::capacity_margin_3d(
        &cols,
        &[1.0; 4],
        &[100.0; 4],
        [0.0, 20.0, -moment / l],
        [0.0; 3],
    )
    .unwrap();
    // the columns here are the output's moment row divided by L again: a rounding or two
    assert!((f(&v["capacity_margin"]) - margin).abs() < 1e-12 * margin.abs().max(1.0));
    assert_eq!(v["wrench_feasible"], true);
    assert!(margin > 0.0);
}

/// Every cable of a rigid platform pointing through its reference point: the moment row of A
/// is zero, rank A = 2 < 3, so the margin is undefined, the pose is not wrench-feasible and
/// there are no tensions, whatever the load.
#[test]
fn pose_forces_when_rank_a_is_below_n() {
    let h = 0.05;
    let design = with_forces(
        &square("rigid", [[-h, -h], [h, -h], [h, h], [-h, h]]),
        serde_json::json!({ "tension": { "min": 1.0, "max": 100.0 } }),
    );
    let v = pose_json(&["0.5", "0.5", "0"], &design);
    for m in &wrench_matrix(&v)[2] {
        assert!(m.abs() < 1e-15);
    }
    assert!(
        v["capacity_margin"].is_null() && v["tensions"].is_null(),
        "{v}"
    );
    assert!(v["tension_margin"].is_null());
    assert_eq!(v["wrench_feasible"], false);
}

/// Bad values of the `forces` section through `cdpr pose`: status 2, one line naming the
/// field.
#[test]
fn pose_refuses_a_bad_forces_section() {
    let point = square("point", [[0.0; 2]; 4]);
    let rigid = square(
        "rigid",
        [[0.05, -0.05], [-0.05, -0.05], [-0.05, 0.05], [0.05, 0.05]],
    );
    let t = serde_json::json!({ "min": 5.0, "max": 50.0 });
    for (design, forces, field) in [
        (
            &point,
            serde_json::json!({ "tension": { "min": 60.0, "max": 50.0 } }),
            "forces.tension.max",
        ),
        (
            &point,
            serde_json::json!({ "tension": { "min": -1.0, "max": 50.0 } }),
            "forces.tension.min",
        ),
        (
            &point,
            serde_json::json!({ "tension": { "min": 1.0, "max": [50.0, 50.0] } }),
            "forces.tension.max",
        ),
        (
            &point,
            serde_json::json!({ "tension": t, "load": { "at": [0.1, 0.0] } }),
            "forces.load.at",
        ),
        (
            &point,
            serde_json::json!({ "tension": t, "load": { "moment": 1.0 } }),
            "forces.load.moment",
        ),
        (
            &point,
            serde_json::json!({ "tension": t, "tolerance": { "force": [-1.0, 0.0] } }),
            "forces.tolerance.force[0]",
        ),
        (
            &rigid,
            serde_json::json!({ "tension": t, "load": { "force": [0.0, 1e300] } }),
            "forces.load.force[1]",
        ),
        (
            &rigid,
            serde_json::json!({ "tension": t, "tolerance": { "moment": -0.5 } }),
            "forces.tolerance.moment",
        ),
        (
            &rigid,
            serde_json::json!({ "tension": t, "load": { "mass": 1.0 } }),
            "mass",
        ),
        (
            &rigid,
            serde_json::json!({ "load": { "force": [0.0, -1.0] } }),
            "tension",
        ),
    ] {
        assert_bad(
            &["pose", "-", "0.5", "0.5"],
            with_forces(design, forces).as_bytes(),
            field,
        );
    }
    // a NaN cannot be written in JSON; a number beyond f64 is refused at the field too
    let huge = with_forces(&point, serde_json::json!({ "tension": t }))
        .replace("\"max\":50.0", "\"max\":1e999");
    assert!(huge.contains("1e999"));
    assert_bad(
        &["pose", "-", "0.5", "0.5"],
        huge.as_bytes(),
        "forces.tension.max",
    );
}

// ---------------------------------------------------------------- explore and merge by forces

/// `cdpr merge` ranks and filters hand-made parts by `wfw` and `capacity` and writes their
/// columns (JSON and CSV) when the parts carry them; a design with forces gets the columns from
/// `cdpr explore` too; selecting by them without forces is refused at the option.
#[test]
fn explore_and_merge_by_wfw_and_capacity() {
    let cand = |i: u64, wcw: f64, wfw: f64, capacity: &str| {
        format!(
            r#"{{"index":{i},"transmission":[[1,0],[0,1]],"global":{{"gdi":0.5,"gsi":0.5,"gsm":1.0,"wcw":{wcw},"wfw":{wfw},"capacity":{capacity}}}}}"#
        )
    };
    let part = format!(
        "[{}]",
        [
            cand(0, 1.0, 0.2, "3.0"),
            cand(1, 0.9, 0.6, "1.0"),
            cand(2, 0.8, 0.6, "2.0"),
            cand(3, 0.7, 0.0, "null"),
            cand(4, 0.5, 0.9, "0.5"),
        ]
        .join(",")
    );
    let order = |extra: &[&str]| -> Vec<u64> {
        let (code, out, err) = cdpr(
            &[&["merge", "-", "--top", "0"], extra].concat(),
            part.as_bytes(),
        );
        assert_eq!((code, err.as_str()), (0, ""), "{extra:?}");
        json(&out)
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c["index"].as_u64().unwrap())
            .collect()
    };
    assert_eq!(order(&["--rank", "wfw"]), vec![4, 1, 2, 0, 3]);
    assert_eq!(order(&["--rank", "capacity"]), vec![0, 2, 1, 4, 3]);
    assert_eq!(order(&["--rank", "wcw", "--min-wfw", "0.6"]), vec![1, 2, 4]);
    assert_eq!(
        order(&["--rank", "wfw", "--min-capacity", "1"]),
        vec![1, 2, 0]
    );
    assert_eq!(
        order(&["--rank", "capacity", "--pareto", "wfw,capacity"]),
        vec![0, 2, 4]
    );
    let (_, out, _) = cdpr(
        &["merge", "-", "--rank", "wfw", "--top", "2"],
        part.as_bytes(),
    );
    assert_eq!(
        out,
        format!(
            "[\n  {},\n  {}\n]\n",
            cand(4, 0.5, 0.9, "0.5"),
            cand(1, 0.9, 0.6, "1.0")
        )
    );
    let (_, csv, _) = cdpr(&["merge", "-", "--rank", "wfw", "--csv"], part.as_bytes());
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "index,gdi,gsi,gsm,wcw,wfw,capacity,transmission");
    assert_eq!(lines[1], "4,0.5,0.5,1,0.5,0.9,0.5,10 01");
    assert_eq!(lines[5], "3,0.5,0.5,1,0.7,0,,10 01");
    // a WFW ratio outside [0, 1] is not explore's output
    let bad = part.replace("\"wfw\":0.9", "\"wfw\":1.5");
    assert_bad(&["merge", "-"], bad.as_bytes(), "PART.json");

    // explore: without forces, selecting by them is refused at the option; with forces the
    // columns are there (null until the grid evaluates them, numbers after)
    let fig3a = preset_json("fig3a");
    let small = ["explore", "-", "--actuators", "3", "--nx", "4", "--ny", "4"];
    for (extra, name) in [
        (
            vec!["--rank", "wfw"],
            "--rank: wfw needs the force analysis",
        ),
        (vec!["--rank", "gdi+capacity"], "--rank: capacity"),
        (vec!["--min-capacity", "1"], "--min-capacity: capacity"),
        (vec!["--pareto", "gdi,wfw"], "--pareto: wfw"),
        (vec!["--min-wfw", "x"], "--min-wfw"),
    ] {
        assert_bad(&[&small[..], &extra].concat(), fig3a.as_bytes(), name);
    }
    let (code, out, _) = cdpr(&["merge", "-", "--rank", "wfw"], b"[]");
    assert_eq!((code, out.as_str()), (0, "[]\n"));
    let plain = cdpr(&small, fig3a.as_bytes()).1;
    assert_bad(
        &["merge", "-", "--rank", "capacity"],
        plain.as_bytes(),
        "--rank: capacity",
    );
    let loaded = with_forces(
        &fig3a,
        serde_json::json!({ "tension": { "min": 1.0, "max": 100.0 }, "load": { "force": [0.0, -20.0] } }),
    );
    let (code, out, err) = cdpr(
        &[&small[..], &["--rank", "wfw"]].concat(),
        loaded.as_bytes(),
    );
    assert_explored(code, &err);
    let list = json(&out);
    assert_eq!(list.as_array().unwrap().len(), 20);
    for c in list.as_array().unwrap() {
        let g = c["global"].as_object().unwrap();
        assert!(g.contains_key("wfw") && g.contains_key("capacity"), "{c}");
        assert!(g["wfw"].is_null() || (0.0..=1.0).contains(&f(&g["wfw"])));
    }
    let (_, csv, _) = cdpr(&[&small[..], &["--csv"]].concat(), loaded.as_bytes());
    assert!(csv.starts_with("index,gdi,gsi,gsm,wcw,wfw,capacity,transmission\n"));
    // and without forces nothing changed
    assert!(!plain.contains("wfw"));
}

/// The cable contacts at a pose, worked by hand on the unit square with the platform at its
/// centre (h = 0.05):
///
/// - crossed cables (anchor (0, 0) to the platform's lower right corner (0.55, 0.45), (1, 0) to
///   the lower left, (1, 1) to the upper left, (0, 1) to the upper right): cables 1 and 2 cross
///   at (0.5, 0.409), 3 and 4 at the mirror image (0.5, 0.591); 1 and 4 (and 2 and 3) only on
///   their lines' extensions; none enters the outline (each leaves its corner outwards);
/// - the same with cable 2 on layer 1: only 3 and 4 are left;
/// - cable 1 to the far corner (0.55, 0.55) runs along the diagonal through the middle of the
///   platform: it crosses the platform; cable 3 comes to that corner from (1, 1), collinear but
///   from the other side (no overlap: no interference). Turned a quarter turn, that corner is
///   at (0.45, 0.55) and cable 1 leaves it outwards: no crossing; now cable 1, from (0, 0) to
///   (0.45, 0.55), meets cable 4, from (0, 1) to (0.45, 0.45), at (0.409, 0.5); cable 2, from
///   (1, 0) to (0.55, 0.55), and cable 3 would meet only beyond cable 2's end (at 1.09 of it);
/// - a point platform with an anchor (0.25, 0.25) on cable 1's segment: a collinear overlap.
#[test]
fn pose_prints_interference_and_platform_crossing() {
    let h = 0.05;
    let contacts = |design: &str, args: &[&str]| {
        let v = pose_json(args, design);
        (v["interference"].clone(), v["platform_crossing"].clone())
    };
    let crossed = square("rigid", [[h, -h], [-h, -h], [-h, h], [h, h]]);
    let (pairs, crossing) = contacts(&crossed, &["0.5", "0.5", "0"]);
    assert_eq!(pairs, serde_json::json!([[1, 2], [3, 4]]));
    assert_eq!(crossing, serde_json::json!([]));
    let mut layered = json(&crossed);
    layered["cables"][1]["layer"] = 1.into();
    let (pairs, crossing) = contacts(&layered.to_string(), &["0.5", "0.5", "0"]);
    assert_eq!(
        (pairs, crossing),
        (serde_json::json!([[3, 4]]), serde_json::json!([]))
    );
    let through = square("rigid", [[h, h], [h, -h], [h, h], [-h, h]]);
    let (pairs, crossing) = contacts(&through, &["0.5", "0.5", "0"]);
    assert_eq!(
        (pairs, crossing),
        (serde_json::json!([]), serde_json::json!([1]))
    );
    let (pairs, crossing) = contacts(&through, &["0.5", "0.5", "1.5707963267948966"]);
    assert_eq!(
        (pairs, crossing),
        (serde_json::json!([[1, 4]]), serde_json::json!([]))
    );
    let mut point = json(&square("point", [[0.0; 2]; 4]));
    point["cables"][1]["base"] = serde_json::json!([0.25, 0.25]);
    let (pairs, crossing) = contacts(&point.to_string(), &["0.5", "0.5"]);
    assert_eq!(
        (pairs, crossing),
        (serde_json::json!([[1, 2]]), serde_json::json!([]))
    );
    // the paper's point platform: every cable ends at the one platform point, none overlaps
    let (pairs, crossing) = contacts(&preset_json("fig3a"), &["0.4", "0.6"]);
    assert_eq!(
        (pairs, crossing),
        (serde_json::json!([]), serde_json::json!([]))
    );
}

/// An explore run that succeeded: status 0, and standard error holds only its own lines (the
/// count and estimate first, then progress lines if the run was estimated as long).
fn assert_explored(code: i32, err: &str) {
    assert_eq!(code, 0, "{err}");
    let first = err.lines().next().unwrap_or_default();
    assert!(
        first.starts_with("explore: ") && first.contains(" candidates, about "),
        "{err}"
    );
    assert!(err.lines().all(|l| l.starts_with("explore: ")), "{err}");
}
