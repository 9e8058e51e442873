#![cfg(not(target_arch = "wasm32"))]
//! The crate's modules import one way (issue 15): read from the `crate::` and `super::` paths
//! of every file under `src/` (comments and unit-test modules aside), no module imports one
//! that imports it back, at any depth of the module tree, and no per-pose or over-the-poses
//! module imports a front end (the layers of `src/lib.rs`).

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// Module path of a file under `src/` (`grid/mod.rs` -> ["grid"], `cli/eval.rs` -> ["cli",
/// "eval"]); `None` for the binaries.
fn module_of(rel: &Path) -> Option<Vec<String>> {
    let mut parts: Vec<String> = rel
        .with_extension("")
        .iter()
        .map(|p| p.to_string_lossy().into_owned())
        .collect();
    if parts.first().is_some_and(|p| p == "bin") {
        return None;
    }
    if parts.last().is_some_and(|p| p == "mod" || p == "lib") {
        parts.pop();
    }
    Some(parts)
}

/// The source without `//` comments and without a trailing `#[cfg(test)] mod tests`.
fn code(text: &str) -> String {
    let text = text.split("#[cfg(test)]\nmod tests").next().unwrap_or("");
    text.lines()
        .map(|l| l.split("//").next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n")
}

/// The identifiers of a path that follows `at` in `s` (`a::b::c`), up to two.
fn path_after(s: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = s;
    while out.len() < 2 {
        let end = rest
            .find(|c: char| !(c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_'))
            .unwrap_or(rest.len());
        if end == 0 {
            break;
        }
        out.push(rest[..end].to_string());
        match rest[end..].strip_prefix("::") {
            Some(r) => rest = r,
            None => break,
        }
    }
    out
}

/// Every module's references to other modules, as module paths.
fn references() -> BTreeMap<Vec<String>, BTreeSet<Vec<String>>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    let mut dirs = vec![root.clone()];
    while let Some(d) = dirs.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                dirs.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                files.push(p);
            }
        }
    }
    let mut refs = BTreeMap::new();
    for f in files {
        let Some(m) = module_of(f.strip_prefix(&root).unwrap()) else {
            continue;
        };
        let src = code(&std::fs::read_to_string(&f).unwrap());
        let mut to = BTreeSet::new();
        for (i, _) in src.match_indices("crate::") {
            to.insert(path_after(&src[i + 7..]));
        }
        for (i, _) in src.match_indices("super::") {
            // `super::x` from a file's module is its parent's `x`
            if src[..i].ends_with("::") {
                continue; // super::super is read by its first `super`
            }
            let mut base = m.clone();
            base.pop();
            let mut rest = &src[i..];
            while let Some(r) = rest.strip_prefix("super::") {
                rest = r;
                if r.starts_with("super::") {
                    base.pop();
                }
            }
            base.extend(path_after(rest));
            to.insert(base);
        }
        to.retain(|t| !t.is_empty());
        refs.insert(m, to);
    }
    refs
}

/// The graph of references between module paths cut to `depth` segments (a reference within
/// one module is no edge; a reference to an item is cut at its module's depth).
fn graph(depth: usize) -> BTreeMap<String, BTreeSet<String>> {
    let cut = |p: &[String]| p[..p.len().min(depth)].join("::");
    let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for (from, tos) in references() {
        if from.is_empty() {
            continue; // lib.rs declares every module
        }
        let a = cut(&from);
        for t in tos {
            let b = cut(&t);
            // `crate::x::Item` from inside x, or a reference to an ancestor, is no edge
            if b != a && !a.starts_with(&format!("{b}::")) && !b.starts_with(&format!("{a}::")) {
                g.entry(a.clone()).or_default().insert(b);
            }
        }
    }
    g
}

/// A cycle of `g`, if any (depth-first search, colours).
fn cycle(g: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        v: &str,
        g: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        stack: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        state.insert(v.to_string(), 1);
        stack.push(v.to_string());
        for w in g.get(v).into_iter().flatten() {
            match state.get(w.as_str()).copied().unwrap_or(0) {
                1 => {
                    let at = stack.iter().position(|s| s == w).unwrap();
                    let mut c = stack[at..].to_vec();
                    c.push(w.clone());
                    return Some(c);
                }
                0 => {
                    if let Some(c) = visit(w, g, state, stack) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        stack.pop();
        state.insert(v.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for v in g.keys() {
        if state.get(v.as_str()).copied().unwrap_or(0) == 0 {
            let mut stack = Vec::new();
            if let Some(c) = visit(v, g, &mut state, &mut stack) {
                return Some(c);
            }
        }
    }
    None
}

#[test]
fn the_cycle_finder_finds_a_cycle_and_the_reader_reads_paths() {
    // the checks below can fail: a graph with a way back is found, one without is not
    let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    g.entry("a".into()).or_default().insert("b".into());
    g.entry("b".into()).or_default().insert("c".into());
    assert_eq!(cycle(&g), None);
    g.entry("c".into()).or_default().insert("a".into());
    assert_eq!(cycle(&g).unwrap().len(), 4, "a -> b -> c -> a");
    assert_eq!(path_after("grid::forces::rows(x)"), ["grid", "forces"]);
    assert_eq!(path_after("Error"), Vec::<String>::new());
    assert_eq!(code("use a; // crate::b\nx"), "use a; \nx");
    // and the real crate has references to read (the grid imports the robot)
    let g = graph(1);
    assert!(g["grid"].contains("robot"), "{:?}", g["grid"]);
}

#[test]
fn no_module_imports_one_that_imports_it_back() {
    for depth in 1..=3 {
        let g = graph(depth);
        assert_eq!(
            cycle(&g),
            None,
            "an import circle among modules at depth {depth}"
        );
    }
}

#[test]
fn the_maths_never_imports_a_front_end() {
    // src/lib.rs's layers: formats, the maths at one pose, over many poses; then front ends
    let layer = |m: &str| match m {
        "error" | "design" | "lanes" => 1,
        "closure" | "forces" | "robot" | "statics" => 2,
        "motion" | "grid" | "orientation" | "explore" | "interference" | "synthesis" => 3,
        _ => 4,
    };
    let mut up = Vec::new();
    for (a, tos) in graph(1) {
        for b in tos {
            if layer(&b) > layer(&a) {
                up.push(format!("{a} -> {b}"));
            }
        }
    }
    assert!(up.is_empty(), "imports from a lower layer: {up:?}");
}
