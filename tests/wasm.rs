//! The wasm bindings in a real browser (`wasm-pack test --headless --chrome`): a design built
//! from a plain JS object and evaluated, bad designs rejected as JS `Error`s that carry the
//! core's message and field, and maps drawn onto a canvas whose pixels are read back.
#![cfg(target_arch = "wasm32")]

#[path = "common/cells.rs"]
mod cells;
use cdpr::presets;
use cdpr::render::chart::MapLayout;
use cdpr::render::colormap::{Colormap, NAN_GREY, WCW_IN, WCW_OUT};
use cdpr::web::DesignHandle;
use cdpr::{Grid, Robot};
use serde::Serialize;
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::{wasm_bindgen_test, wasm_bindgen_test_configure};
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement};

wasm_bindgen_test_configure!(run_in_browser);

/// A JS value the way `serde_wasm_bindgen` turns a Rust value into a plain object.
fn js<T: Serialize>(v: &T) -> JsValue {
    v.serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .expect("serialisable")
}

fn get(obj: &JsValue, key: &str) -> JsValue {
    js_sys::Reflect::get(obj, &key.into()).expect("readable property")
}

fn number(obj: &JsValue, key: &str) -> f64 {
    get(obj, key)
        .as_f64()
        .unwrap_or_else(|| panic!("{key} is not a number"))
}

/// `JSON.parse(text)`: a JS object exactly as a page script would write it.
fn parse(text: &str) -> JsValue {
    js_sys::JSON::parse(text).expect("valid JSON")
}

/// A square frame, 1 m a side, a cable to each corner, one actuator per cable.
const SQUARE: &str = r#"{
    "name": "square",
    "platform": "point",
    "cables": [
        {"base": [0, 0]}, {"base": [1, 0]}, {"base": [1, 1]}, {"base": [0, 1]}
    ],
    "transmission": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]],
    "axial_stiffness": 1,
    "workspace": {"x": [0.1, 0.9], "y": [0.1, 0.9], "nx": 21, "ny": 21}
}"#;

/// The error thrown by `f`, checked to be a JS `Error`; returns (message, field).
fn js_error(r: Result<DesignHandle, JsValue>) -> (String, String) {
    let e = match r {
        Ok(_) => panic!("an invalid design was accepted"),
        Err(e) => e,
    };
    assert!(
        e.is_instance_of::<js_sys::Error>(),
        "thrown value is not an Error: {e:?}"
    );
    let err: &js_sys::Error = e.unchecked_ref();
    let message = String::from(err.message());
    let field = get(&e, "field").as_string().unwrap_or_default();
    (message, field)
}

#[wasm_bindgen_test]
fn a_design_from_a_js_object_is_evaluated() {
    let h = DesignHandle::new(parse(SQUARE)).expect("the square is a valid design");
    // At the centre the four unit vectors point to the corners: J J^T = 2 I, so 1/kappa(J) = 1
    // and the pose is in wrench closure.
    let at = h.indices_at(0.5, 0.5, 0.0).expect("indices at the centre");
    assert!((number(&at, "dexterity") - 1.0).abs() < 1e-12);
    assert!((number(&at, "stiffness_index") - 1.0).abs() < 1e-12);
    assert_eq!(get(&at, "wrench_closure").as_bool(), Some(true));
    // Every interior pose of the square is in wrench closure.
    let g = h.global().expect("global indices");
    assert_eq!(number(&g, "wcw"), 1.0);
    assert_eq!(number(&g, "poses"), 441.0);
    let gdi = number(&g, "gdi");
    assert!(gdi > 0.0 && gdi <= 1.0, "gdi = {gdi}");
    // The design read back is the one given.
    let back: serde_json::Value = serde_json::from_str(&h.to_json()).unwrap();
    assert_eq!(back["cables"][2]["base"], serde_json::json!([1.0, 1.0]));
    assert_eq!(back["workspace"]["nx"], 21);
}

#[wasm_bindgen_test]
fn the_papers_designs_give_table_1_through_the_bindings() {
    // Table 1 (averaging over the wrench-closure poses of a 101 x 101 grid, E S = 1).
    let table = [
        ("fig3a", 0.759, 0.474, 4.502, 0.663),
        ("fig4a", 0.684, 0.308, 1.308, 0.500),
        ("fig3b", 0.867, 0.828, 3.094, 1.000),
        ("fig4b", 0.819, 0.447, 2.783, 1.000),
    ];
    for (id, gdi, gsi, gsm, wcw) in table {
        let design = presets::get(id).expect("preset");
        // Through a JS object, as a page script would pass it.
        let h = DesignHandle::new(js(&design)).expect("preset is valid");
        let g = h.global().expect("global indices");
        for (key, want) in [("gdi", gdi), ("gsi", gsi), ("gsm", gsm), ("wcw", wcw)] {
            let got = number(&g, key);
            assert!(
                (got - want).abs() <= 5e-4,
                "{id} {key}: {got} through wasm, {want} in Table 1"
            );
        }
    }
}

#[wasm_bindgen_test]
fn bad_designs_are_rejected_with_the_core_message_as_a_js_error() {
    // Zero cells along x.
    let mut d: serde_json::Value = serde_json::from_str(SQUARE).unwrap();
    d["workspace"]["nx"] = 0.into();
    let (msg, field) = js_error(DesignHandle::new(js(&d)));
    assert_eq!(field, "workspace.nx");
    assert!(
        msg.contains("workspace.nx") && msg.contains("2048"),
        "{msg}"
    );

    // A cable that no actuator drives.
    let mut d: serde_json::Value = serde_json::from_str(SQUARE).unwrap();
    d["transmission"][3] = serde_json::json!([1, 0, 0, 0]);
    let (msg, field) = js_error(DesignHandle::new(js(&d)));
    assert_eq!(field, "transmission");
    assert!(msg.contains("cable 4"), "{msg}");

    // A field of the wrong type names its path.
    let mut d: serde_json::Value = serde_json::from_str(SQUARE).unwrap();
    d["cables"][1]["base"][0] = "one".into();
    let (msg, _) = js_error(DesignHandle::new(js(&d)));
    assert!(msg.contains("cables[1].base[0]"), "{msg}");

    // An unknown field (a typo) is refused, not ignored.
    let mut d: serde_json::Value = serde_json::from_str(SQUARE).unwrap();
    d["workspace"]["nxx"] = 5.into();
    let (msg, _) = js_error(DesignHandle::new(js(&d)));
    assert!(msg.contains("nxx"), "{msg}");

    // Not JSON at all, through the text entry point.
    let (msg, _) = js_error(DesignHandle::from_json("{\"name\": "));
    assert!(!msg.is_empty());
}

fn canvas(width: u32, height: u32) -> HtmlCanvasElement {
    let doc = web_sys::window().unwrap().document().unwrap();
    let c: HtmlCanvasElement = doc.create_element("canvas").unwrap().unchecked_into();
    c.set_width(width);
    c.set_height(height);
    doc.body().unwrap().append_child(&c).unwrap();
    c
}

struct Pixels {
    width: u32,
    data: Vec<u8>,
}

impl Pixels {
    fn of(c: &HtmlCanvasElement) -> Pixels {
        let ctx: CanvasRenderingContext2d = c.get_context("2d").unwrap().unwrap().unchecked_into();
        let img = ctx
            .get_image_data(0.0, 0.0, c.width() as f64, c.height() as f64)
            .unwrap();
        Pixels {
            width: c.width(),
            data: img.data().0,
        }
    }
    fn rgb(&self, x: i32, y: i32) -> [u8; 3] {
        let i = 4 * (y as usize * self.width as usize + x as usize);
        [self.data[i], self.data[i + 1], self.data[i + 2]]
    }
}

fn close(a: [u8; 3], b: [u8; 3]) -> bool {
    a.iter().zip(b).all(|(&x, y)| x.abs_diff(y) <= 2)
}

/// Draws `kind` of `design` on a fresh canvas and returns its pixels and its layout.
fn draw(design: &cdpr::Design, kind: &str, w: u32, h: u32) -> (Pixels, MapLayout) {
    let handle = DesignHandle::new(js(design)).unwrap();
    let c = canvas(w, h);
    handle.draw_map(c.clone(), kind).expect("drawn");
    let robot = Robot::new(design).unwrap();
    // The canvas may have been resized to its box (height from the workspace's aspect, pixels
    // from the device pixel ratio): lay out the panel as drawn.
    let ratio = web_sys::window().unwrap().device_pixel_ratio();
    let layout = MapLayout::with_scale(c.width(), c.height(), ratio).fit_to(&Grid::of(&robot));
    (Pixels::of(&c), layout)
}

#[wasm_bindgen_test]
fn a_dexterity_map_drawn_on_a_canvas_has_its_pixels_and_colour_bar() {
    let design = presets::get("fig3a").unwrap();
    let (px, l) = draw(&design, "dexterity", 480, 400);
    let lut = Colormap::Viridis.lut();
    // The plot area holds the heatmap: many colours, nearly all of them from the colour map
    // (or the grey of undefined poses); the rest is the dashed WCW boundary.
    let p = l.plot;
    let mut colours = std::collections::HashSet::new();
    let (mut in_map, mut total) = (0usize, 0usize);
    for y in p.y + 2..p.bottom() - 2 {
        for x in p.x + 2..p.right() - 2 {
            let c = px.rgb(x, y);
            colours.insert(c);
            total += 1;
            if c == NAN_GREY || lut.iter().any(|&l| close(l, c)) {
                in_map += 1;
            }
        }
    }
    assert!(
        colours.len() > 50,
        "only {} colours in the plot area",
        colours.len()
    );
    assert!(
        in_map as f64 > 0.9 * total as f64,
        "{in_map} of {total} plot pixels are colour-map colours"
    );
    // The colour bar runs from the map's end (top) to its start (bottom).
    let b = l.bar;
    let mid = b.x + b.w / 2;
    assert!(
        close(px.rgb(mid, b.y + 1), lut[255]),
        "bar top {:?}",
        px.rgb(mid, b.y + 1)
    );
    assert!(
        close(px.rgb(mid, b.bottom() - 2), lut[0]),
        "bar bottom {:?}",
        px.rgb(mid, b.bottom() - 2)
    );
    // Outside the plot and the bar the panel is white where nothing is written: the corners.
    assert_eq!(px.rgb(1, 1), [255, 255, 255]);
}

#[wasm_bindgen_test]
fn a_wrench_closure_map_shows_both_colours_where_the_core_says() {
    let design = presets::get("fig4a").unwrap();
    let (px, l) = draw(&design, "wrench_closure", 480, 400);
    let robot = Robot::new(&design).unwrap();
    let g = Grid::of(&robot);
    // Sample the plot at cell centres and compare with the core's own test at that pose.
    let p = l.plot;
    let (mut inside, mut outside, mut agree, mut n) = (0, 0, 0, 0);
    for k in 0..15 {
        for m in 0..15 {
            let x = g.x[0] + (g.x[1] - g.x[0]) * (k as f64 + 0.5) / 15.0;
            let y = g.y[0] + (g.y[1] - g.y[0]) * (m as f64 + 0.5) / 15.0;
            let (cx, cy) = l.to_px(x, y, &g);
            let (cx, cy) = (cx.floor() as i32, cy.floor() as i32);
            if cx <= p.x || cy <= p.y || cx >= p.right() - 1 || cy >= p.bottom() - 1 {
                continue;
            }
            let c = px.rgb(cx, cy);
            // The pixel shows the cell holding (x, y).
            let (i, j) = g.cell_of(x, y).expect("inside the grid");
            let (xc, yc) = (g.x_at(i), g.y_at(j));
            let wc = robot.indices_at(xc, yc, g.phi).wrench_closure;
            n += 1;
            if close(c, WCW_IN) {
                inside += 1;
                agree += wc as usize;
            } else if close(c, WCW_OUT) {
                outside += 1;
                agree += !wc as usize;
            }
        }
    }
    assert!(inside > 0 && outside > 0, "in {inside}, out {outside}");
    // Nearly all samples agree (a few may sit under the dashed boundary).
    assert!(
        agree * 10 >= n * 9,
        "{agree} of {n} samples agree with the core"
    );
    let b = l.bar;
    let mid = b.x + b.w / 2;
    assert!(close(px.rgb(mid, b.y + 1), WCW_IN));
    assert!(close(px.rgb(mid, b.bottom() - 2), WCW_OUT));
}

/// In the browser's WebAssembly too, every build of the lane kernel here (SIMD and portable,
/// 8 lanes whose masks are all-ones u64s on wasm32, 16 bytes natively) gives each preset the
/// bits of the per-pose path (`Robot::indices_at`, `grid::pose_margin`) at every cell, on a grid reaching outside the
/// anchors (poses without wrench closure) and on one whose cell centres fall on the corners
/// of the unit square (the anchors of the paper's designs: cables of zero length, indices
/// undefined).
#[wasm_bindgen_test]
fn the_lane_kernels_give_the_per_pose_bits_in_webassembly() {
    use cdpr::grid;
    use cdpr::lanes::Kernel;
    let (mut wc, mut nan, mut cells, mut forced) = (0, 0, 0, 0);
    // the second grid's cell centres are 0, 0.125, ..., 1 exactly
    let grids = [([-0.3, 1.3], 29, 23), ([-0.0625, 1.0625], 9, 9)];
    for (p, (span, nx, ny)) in presets::all()
        .into_iter()
        .flat_map(|p| grids.map(|g| (p.clone(), g)))
    {
        let mut d = p.design;
        let w = &mut d.workspace;
        (w.x, w.y, w.nx, w.ny) = (span, span, nx, ny);
        let r = Robot::new(&d).unwrap();
        let g = Grid::of(&r);
        let kernels: Vec<Kernel> = Kernel::ALL.into_iter().filter(|k| k.available()).collect();
        assert!(kernels.contains(&Kernel::Simd128), "{kernels:?}");
        for kernel in kernels {
            let (maps, _) = grid::evaluate_with_kernel(&r, &g, kernel).unwrap();
            for row in 0..g.ny {
                for col in 0..g.nx {
                    let li = r.indices_at(g.x_at(col), g.y_at(row), g.phi);
                    let q = row * g.nx + col;
                    let at = format!("{} {kernel} cell {q}", p.id);
                    cells::assert_cell_bits(&maps, q, &li, &at);
                    if r.forces().is_some() {
                        let (x, y) = (g.x_at(col), g.y_at(row));
                        let margin = cdpr::grid::pose_margin(&r, x, y, g.phi);
                        let m = margin.map_or(f32::NAN, |v| v as f32).to_bits();
                        assert_eq!(maps.capacity_margin[q].to_bits(), m, "{at}");
                        let ok = cdpr::forces::wrench_feasible(margin) as u8;
                        assert_eq!(maps.wrench_feasible[q], ok, "{at}");
                        forced += 1;
                    }
                    wc += li.wrench_closure as usize;
                    nan += li.stiffness_magnitude.is_none() as usize;
                    cells += 1;
                }
            }
        }
    }
    // both outcomes, and undefined cells, are exercised
    assert!(
        wc > 1000 && wc + 1000 < cells && nan > 20 && forced > 1000,
        "{wc} {nan} {forced} of {cells}"
    );
}
