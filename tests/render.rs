//! Native tests of `cdpr::render`: colour maps, heatmap pixels, the WCW contour, the map and
//! robot layouts, and pixels drawn into an in-memory bitmap.
// native only: proptest and the bitmap backend do not build for wasm32, and `wasm-pack test`
// builds every file in tests/ for the browser
#![cfg(not(target_arch = "wasm32"))]

mod common;

use cdpr::render::chart::{MapFrame, MapLayout, draw_map_frame, draw_overlay};
use cdpr::render::colormap::{Colormap, NAN_GREY, lightness};
use cdpr::render::contour::{wcw_boundary, wcw_polylines};
use cdpr::render::figure::figure_svg;
use cdpr::render::heatmap::{fill_rgba, fill_rgba_wcw};
use cdpr::render::palette::{actuator_css, actuator_rgb};
use cdpr::render::robot::{RobotView, draw_robot, platform_point_at};
use cdpr::render::scatter::{PARETO, ScatterLayout, draw_scatter};
use cdpr::*;
use common::fonts;
use plotters::prelude::*;

fn grid_of(design: &Design) -> Grid {
    Grid::of(&Robot::new(design).unwrap())
}

fn pixel(buf: &[u8], w: u32, x: i32, y: i32) -> [u8; 3] {
    let i = 3 * (y as usize * w as usize + x as usize);
    [buf[i], buf[i + 1], buf[i + 2]]
}

// ---------------------------------------------------------------- colour maps

#[test]
fn viridis_ends_are_the_published_ends() {
    // viridis runs from #440154 to #fde725.
    assert_eq!(Colormap::Viridis.rgb(0.0), [0x44, 0x01, 0x54]);
    assert_eq!(Colormap::Viridis.rgb(1.0), [0xfd, 0xe7, 0x25]);
    assert_eq!(Colormap::Viridis.css(1.0), "#fde725");
    // Clamped beyond the ends; NaN is the neutral grey.
    assert_eq!(Colormap::Viridis.rgb(-3.0), Colormap::Viridis.rgb(0.0));
    assert_eq!(Colormap::Viridis.rgb(7.0), Colormap::Viridis.rgb(1.0));
    assert_eq!(Colormap::Viridis.rgb(f64::NAN), NAN_GREY);
    assert_eq!(NAN_GREY[0], NAN_GREY[1]);
    assert_eq!(NAN_GREY[1], NAN_GREY[2]);
}

#[test]
fn viridis_lightness_rises_evenly() {
    let lut = Colormap::Viridis.lut();
    let l: Vec<f64> = lut.iter().map(|&c| lightness(c)).collect();
    // CIE L* of #440154 is 14.9 and of #fde725 90.9 (by hand: linearise each channel with the
    // sRGB transfer function, Y = 0.2126 R + 0.7152 G + 0.0722 B, L* = 116 Y^(1/3) - 16).
    assert!((l[0] - 14.9).abs() < 0.1, "{}", l[0]);
    assert!((l[255] - 90.9).abs() < 0.1, "{}", l[255]);
    // Lightness rises evenly: the mean step is (90.9 - 14.9) / 255 = 0.30 L*. Rounding each
    // channel to a byte moves L* by up to about 0.1, so a single step may dip by that much,
    // but over four steps (mean 1.2) it always rises, and no step exceeds three means.
    for i in 1..256 {
        let d = l[i] - l[i - 1];
        assert!(d > -0.1 && d < 0.9, "step {i}: {d}");
        if i >= 4 {
            assert!(
                l[i] - l[i - 4] > 0.6,
                "steps {} to {i}: {}",
                i - 4,
                l[i] - l[i - 4]
            );
        }
    }
    // No entry is the NaN grey (grey must not be mistaken for a value).
    assert!(!lut.contains(&NAN_GREY));
}

#[test]
fn wcw_map_has_two_colours() {
    let lut = Colormap::Wcw.lut();
    assert_eq!(lut[0], lut[127]);
    assert_eq!(lut[128], lut[255]);
    assert_ne!(lut[0], lut[255]);
    // Inside is darker than outside by a clear margin.
    assert!(lightness(lut[0]) - lightness(lut[255]) > 40.0);
}

#[test]
fn twelve_actuator_colours_are_distinct_and_visible_on_white() {
    let cs: Vec<(u8, u8, u8)> = (0..12).map(actuator_rgb).collect();
    for (i, &(r, g, b)) in cs.iter().enumerate() {
        assert!(lightness([r, g, b]) < 75.0, "actuator {i} too light");
        for (j, &(r2, g2, b2)) in cs.iter().enumerate().take(i) {
            let d = ((r as f64 - r2 as f64).powi(2)
                + (g as f64 - g2 as f64).powi(2)
                + (b as f64 - b2 as f64).powi(2))
            .sqrt();
            assert!(d > 60.0, "actuators {i} and {j} too close: {d}");
        }
    }
    assert_eq!(actuator_css(2), "#009e73");
    // Past twelve the colours go on (and differ from their neighbours).
    assert_ne!(actuator_rgb(12), actuator_rgb(13));
}

// ---------------------------------------------------------------- heatmap

#[test]
fn fill_rgba_puts_y_max_on_the_top_row() {
    // A 3 x 4 map increasing with y (row r holds r / 3): the brightest row is image row 0.
    let (nx, ny) = (3, 4);
    let values: Vec<f32> = (0..nx * ny).map(|p| (p / nx) as f32 / 3.0).collect();
    let mut out = vec![0u8; 4 * nx * ny];
    fill_rgba(&values, nx, ny, 0.0, 1.0, Colormap::Viridis, &mut out);
    let lut = Colormap::Viridis.lut();
    let px = |x: usize, y: usize| {
        [
            out[4 * (y * nx + x)],
            out[4 * (y * nx + x) + 1],
            out[4 * (y * nx + x) + 2],
        ]
    };
    for x in 0..nx {
        assert_eq!(px(x, 0), lut[255]);
        assert_eq!(px(x, 3), lut[0]);
        // Row 1 of the image is map row 2: t = 2/3, entry round(170) = 170.
        assert_eq!(px(x, 1), lut[170]);
    }
    assert!(out.chunks(4).all(|c| c[3] == 255));
}

#[test]
fn fill_rgba_nan_is_grey_at_its_cell_and_values_clamp() {
    let (nx, ny) = (4, 2);
    let mut values = vec![0.5f32; nx * ny];
    values[1] = f32::NAN; // map row 0 (y_min), column 1 -> image row 1
    values[6] = 9.0; // above hi: clamps to the top colour; map row 1 -> image row 0
    values[7] = -9.0;
    let mut out = vec![0u8; 4 * nx * ny];
    fill_rgba(&values, nx, ny, 0.0, 1.0, Colormap::Viridis, &mut out);
    let px = |x: usize, y: usize| {
        [
            out[4 * (y * nx + x)],
            out[4 * (y * nx + x) + 1],
            out[4 * (y * nx + x) + 2],
        ]
    };
    assert_eq!(px(1, 1), NAN_GREY);
    assert_eq!(px(2, 0), Colormap::Viridis.rgb(1.0));
    assert_eq!(px(3, 0), Colormap::Viridis.rgb(0.0));
    // 0.5 -> entry round(127.5 + 0.5 floor) = 128.
    assert_eq!(px(0, 0), Colormap::Viridis.lut()[128]);
    // A buffer that is too short is filled as far as it goes, without a panic.
    let mut short = vec![0u8; 4 * nx];
    fill_rgba(&values, nx, ny, 0.0, 1.0, Colormap::Viridis, &mut short);
    assert_eq!(&short[..], &out[..4 * nx]);
}

#[test]
fn fill_rgba_wcw_orientation() {
    // Only the bottom-left cell (map row 0) is inside: it is the image's bottom-left pixel.
    let (nx, ny) = (2, 2);
    let mut out = vec![0u8; 16];
    fill_rgba_wcw(&[1, 0, 0, 0], nx, ny, &mut out);
    let lut = Colormap::Wcw.lut();
    assert_eq!(&out[8..11], &lut[255]); // image (0, 1)
    assert_eq!(&out[0..3], &lut[0]); // image (0, 0)
    assert_eq!(out[15], 255);
}

// ---------------------------------------------------------------- contour

/// Distance from p to segment ab.
fn dist_to_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let t = (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
    (p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dy)
}

#[test]
fn fig4a_contour_lies_on_the_triangle() {
    // The WCW of the triangle of Fig. 4a is the triangle of its anchors (a point inside the
    // convex hull of the anchors is pulled every way). The marching-squares boundary runs
    // between cell centres, so it is within one cell diagonal of the true edges.
    let design = presets::fig4a();
    let robot = Robot::new(&design).unwrap();
    let grid = Grid::of(&robot);
    let (maps, _) = grid::evaluate(&robot, &grid);
    let segs = wcw_boundary(&maps.wrench_closure, &grid);
    assert!(segs.len() > 100);
    let tri = [[0.0, 1.0], [1.0, 1.0], [0.5, 0.0]];
    let cell =
        ((grid.x[1] - grid.x[0]) / grid.nx as f64).hypot((grid.y[1] - grid.y[0]) / grid.ny as f64);
    let near = |p: [f64; 2]| {
        (0..3)
            .map(|e| dist_to_segment(p, tri[e], tri[(e + 1) % 3]))
            .fold(f64::INFINITY, f64::min)
    };
    for s in &segs {
        for p in s {
            assert!(near(*p) <= cell, "{p:?} is {} from the triangle", near(*p));
        }
    }
    // Every edge is traced: some contour point lies near each edge's midpoint.
    for e in 0..3 {
        let m = [
            0.5 * (tri[e][0] + tri[(e + 1) % 3][0]),
            0.5 * (tri[e][1] + tri[(e + 1) % 3][1]),
        ];
        assert!(
            segs.iter()
                .flatten()
                .any(|p| (p[0] - m[0]).hypot(p[1] - m[1]) <= cell),
            "edge {e}"
        );
    }
    // One closed curve.
    let lines = wcw_polylines(&maps.wrench_closure, &grid);
    assert_eq!(lines.len(), 1);
    assert_eq!(lines[0].first(), lines[0].last());
    assert_eq!(lines[0].len(), segs.len() + 1);
}

// ---------------------------------------------------------------- map layout

#[test]
fn map_layout_round_trips_and_corners() {
    let design = presets::fig3a();
    let grid = grid_of(&design);
    let l = MapLayout::new(420, 380).fit_to(&grid);
    // The unit square workspace gets a square plot, right of the y labels.
    assert_eq!(l.plot.w, l.plot.h);
    assert!(l.plot.x > 30 && l.bar.x > l.plot.right());
    assert!(l.bar.right() < 420 && l.plot.bottom() < 380);
    for &(px, py) in &[
        (l.plot.x as f64 + 0.5, l.plot.y as f64 + 0.5),
        (200.25, 150.75),
        (l.plot.right() as f64 - 0.5, l.plot.bottom() as f64 - 0.5),
    ] {
        let (x, y) = l.to_pose(px, py, &grid).unwrap();
        let (qx, qy) = l.to_px(x, y, &grid);
        assert!((qx - px).abs() < 1e-9 && (qy - py).abs() < 1e-9);
    }
    // Top-left of the plot is (x_min, y_max); bottom-right (x_max, y_min).
    assert_eq!(l.to_px(0.0, 1.0, &grid), (l.plot.x as f64, l.plot.y as f64));
    assert_eq!(
        l.to_px(1.0, 0.0, &grid),
        (l.plot.right() as f64, l.plot.bottom() as f64)
    );
    // The pixel at the plot's centre shows the pose (0.5, 0.5).
    let c = l
        .to_pose(
            l.plot.x as f64 + l.plot.w as f64 / 2.0,
            l.plot.y as f64 + l.plot.h as f64 / 2.0,
            &grid,
        )
        .unwrap();
    assert!((c.0 - 0.5).abs() < 1e-12 && (c.1 - 0.5).abs() < 1e-12);
    // Outside the plot: no pose.
    assert_eq!(l.to_pose(l.plot.x as f64 - 1.0, 100.0, &grid), None);
    assert_eq!(l.to_pose(200.0, l.plot.bottom() as f64, &grid), None);
    // Scale 2 doubles the margins.
    let l2 = MapLayout::with_scale(840, 760, 2.0);
    assert_eq!(l2.plot.x, 2 * MapLayout::new(420, 380).plot.x);
}

#[test]
fn map_frame_colour_bar_ends_are_the_colour_map_ends() {
    fonts();
    let design = presets::fig4a();
    let grid = grid_of(&design);
    let (w, h) = (420u32, 380u32);
    let layout = MapLayout::new(w, h).fit_to(&grid);
    for cmap in [Colormap::Viridis, Colormap::Wcw] {
        let mut buf = vec![0u8; (3 * w * h) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
            let frame = MapFrame {
                title: "Dexterity 1/κ(J)",
                grid: &grid,
                lo: 0.0,
                hi: 1.0,
                cmap,
                unit: "",
            };
            draw_map_frame(&root, &layout, &frame).unwrap();
            root.present().unwrap();
        }
        let b = layout.bar;
        for x in [b.x, b.x + b.w / 2, b.right() - 1] {
            assert_eq!(
                pixel(&buf, w, x, b.y),
                cmap.rgb(1.0),
                "top of {cmap:?} at x {x}"
            );
            assert_eq!(
                pixel(&buf, w, x, b.bottom() - 1),
                cmap.rgb(0.0),
                "bottom of {cmap:?}"
            );
        }
        // The middle row of the bar is the middle of the map.
        let mid = pixel(&buf, w, b.x + b.w / 2, b.y + (b.h - 1) / 2);
        let want = cmap.rgb(1.0 - ((b.h - 1) / 2) as f64 / (b.h - 1) as f64);
        assert_eq!(mid, want);
        // The plot area is left white for the image; the frame around it is dark.
        let p = layout.plot;
        assert_eq!(pixel(&buf, w, p.x + 5, p.y + 5), [255, 255, 255]);
        assert_eq!(pixel(&buf, w, p.x + p.w / 2, p.y - 1), [34, 34, 34]);
        // Some tick label was drawn left of the plot (dark pixels in the margin).
        let dark = (0..p.h).any(|y| (10..p.x - 6).any(|x| pixel(&buf, w, x, p.y + y)[0] < 128));
        assert!(dark);
    }
}

#[test]
fn overlay_dashes_the_triangle_over_the_plot() {
    let design = presets::fig4a();
    let robot = Robot::new(&design).unwrap();
    let grid = Grid::of(&robot);
    let (maps, _) = grid::evaluate(&robot, &grid);
    let segs = wcw_boundary(&maps.wrench_closure, &grid);
    let (w, h) = (420u32, 380u32);
    let layout = MapLayout::new(w, h).fit_to(&grid);
    let mut buf = vec![255u8; (3 * w * h) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        draw_overlay(&root, &layout, &grid, &segs, Some((0.5, 0.5))).unwrap();
        root.present().unwrap();
    }
    // Along the left edge of the triangle, from (0, 1) to (0.5, 0), black dash pixels appear
    // within 3 px of the line, and white gaps too (it is dashed, not solid).
    let (mut black, mut samples) = (0, 0);
    for k in 10..90 {
        let t = k as f64 / 100.0;
        let (px, py) = layout.to_px(0.5 * t, 1.0 - t, &grid);
        samples += 1;
        let hit =
            (-3..=3).any(|d| pixel(&buf, w, px.round() as i32 + d, py.round() as i32) == [0, 0, 0]);
        black += hit as usize;
    }
    assert!(
        black > samples / 3 && black < samples,
        "{black} of {samples}"
    );
    // The pose marker: black centre dot at (0.5, 0.5).
    let (cx, cy) = layout.to_px(0.5, 0.5, &grid);
    assert_eq!(
        pixel(&buf, w, cx.round() as i32, cy.round() as i32),
        [0, 0, 0]
    );
}

// ---------------------------------------------------------------- robot view

#[test]
fn robot_view_transforms_and_hit_anchor() {
    let design = presets::fig3a();
    let view = RobotView::new(400, 300, &design);
    // Equal aspect: one metre is as long along x as along y.
    let (ox, oy) = view.to_px(0.0, 0.0);
    let (x1, _) = view.to_px(1.0, 0.0);
    let (_, y1) = view.to_px(0.0, 1.0);
    assert!(((x1 - ox) - (oy - y1)).abs() < 1e-9);
    // y goes up; the 1 m frame fits the 300 px height with the 30 px margins: 240 px a metre.
    assert!(y1 < oy);
    assert!((view.px_per_m - 240.0).abs() < 1e-9);
    // Centred: the frame's centre (0.5, 0.5) is the canvas centre.
    let (cx, cy) = view.to_px(0.5, 0.5);
    assert!((cx - 200.0).abs() < 1e-9 && (cy - 150.0).abs() < 1e-9);
    // Round trip.
    let (mx, my) = view.to_m(123.4, 56.7);
    let (px, py) = view.to_px(mx, my);
    assert!((px - 123.4).abs() < 1e-9 && (py - 56.7).abs() < 1e-9);
    // Anchors: (0, 1) carries cables 1 and 2 (indices 0, 1), (1, 1) cables 3 and 4.
    let (ax, ay) = view.to_px(0.0, 1.0);
    assert_eq!(view.hit_anchor(ax + 3.0, ay - 4.0), Some(0));
    let (bx, by) = view.to_px(1.0, 1.0);
    assert_eq!(view.hit_anchor(bx, by), Some(2));
    assert_eq!(view.cables_at_anchor(2), vec![2, 3]);
    let (dx, dy) = view.to_px(0.0, 0.0);
    assert_eq!(view.hit_anchor(dx - 6.0, dy + 6.0), Some(6));
    // Too far (12 px) or in the middle: nothing.
    assert_eq!(view.hit_anchor(ax + 12.0, ay), None);
    assert_eq!(view.hit_anchor(cx, cy), None);
    // update_anchors keeps the transform and moves the hit target.
    let mut moved = design.clone();
    moved.cables[0].base = [0.5, 1.0];
    let mut v2 = view.clone();
    v2.update_anchors(&moved);
    assert_eq!(v2.px_per_m, view.px_per_m);
    let (mx, my) = v2.to_px(0.5, 1.0);
    assert_eq!(v2.hit_anchor(mx, my), Some(0));
    assert_eq!(v2.hit_anchor(ax, ay), Some(1));
}

/// Whether a pixel of colour `c` lies within `r` px of (x, y).
fn colour_near(buf: &[u8], w: u32, h: u32, x: f64, y: f64, r: i32, c: (u8, u8, u8)) -> bool {
    (-r..=r).any(|dy| {
        (-r..=r).any(|dx| {
            let (px, py) = (x.round() as i32 + dx, y.round() as i32 + dy);
            px >= 0
                && py >= 0
                && (px as u32) < w
                && (py as u32) < h
                && pixel(buf, w, px, py) == [c.0, c.1, c.2]
        })
    })
}

#[test]
fn draw_robot_colours_cables_by_actuator() {
    fonts();
    let (w, h) = (400u32, 400u32);
    for id in ["fig4a", "fig3a", "rigid8p"] {
        let design = presets::get(id).unwrap();
        let view = RobotView::new(w, h, &design);
        let pose = (0.4, 0.55, 0.2);
        let mut buf = vec![0u8; (3 * w * h) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
            draw_robot(&root, &view, &design, pose).unwrap();
            root.present().unwrap();
        }
        for j in 0..design.cables.len() {
            let a = design.cables[j].base;
            let b = platform_point_at(&design, j, pose);
            let i = design
                .transmission
                .iter()
                .position(|row| row[j] == 1)
                .unwrap();
            // At 40 % along the cable (clear of badges, anchors and the platform).
            let (x, y) = view.to_px(a[0] + 0.4 * (b[0] - a[0]), a[1] + 0.4 * (b[1] - a[1]));
            assert!(
                colour_near(&buf, w, h, x, y, 4, actuator_rgb(i)),
                "{id}: cable {} not in actuator {}'s colour",
                j + 1,
                i + 1
            );
        }
        // The canvas was cleared to white.
        assert_eq!(pixel(&buf, w, 2, 2), [255, 255, 255]);
    }
    // Fig. 3a: cables 3 and 4 leave (1, 1) together for actuators 1 and 2: both colours show
    // side by side, a few pixels apart, near the same point.
    let design = presets::fig3a();
    let view = RobotView::new(w, h, &design);
    let mut buf = vec![0u8; (3 * w * h) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        draw_robot(&root, &view, &design, (0.4, 0.55, 0.0)).unwrap();
    }
    let (x, y) = view.to_px(1.0 + 0.3 * (0.4 - 1.0), 1.0 + 0.3 * (0.55 - 1.0));
    assert!(colour_near(&buf, w, h, x, y, 6, actuator_rgb(0)));
    assert!(colour_near(&buf, w, h, x, y, 6, actuator_rgb(1)));
}

// ---------------------------------------------------------------- scatter

#[test]
fn scatter_draws_the_front_in_its_colour() {
    fonts();
    let (w, h) = (360u32, 280u32);
    let points = vec![(0.1, 0.9), (0.5, 0.5), (0.9, 0.1), (0.3, 0.3), (0.6, 0.2)];
    let pareto = [0, 1, 2];
    let mut buf = vec![0u8; (3 * w * h) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        draw_scatter(&root, &points, &pareto, &[(1, "fig3a")], "GDI", "GSI").unwrap();
    }
    let layout = ScatterLayout::new(w, h, 1.0, &points);
    let c = (PARETO.0, PARETO.1, PARETO.2);
    // The front's points and the line between the first two.
    for &i in &pareto {
        let (x, y) = layout.to_px(points[i].0, points[i].1);
        assert!(colour_near(&buf, w, h, x, y, 1, c));
    }
    let (x, y) = layout.to_px(0.3, 0.7);
    assert!(colour_near(&buf, w, h, x, y, 2, c));
    // A point off the front is not in the front's colour.
    let (x, y) = layout.to_px(0.3, 0.3);
    assert!(!colour_near(&buf, w, h, x, y, 1, c));
    // Hover picks the nearest point.
    let (x, y) = layout.to_px(0.6, 0.2);
    assert_eq!(layout.nearest(&points, x + 2.0, y - 1.0, 8.0), Some(4));
    assert_eq!(layout.nearest(&points, 1.0, 1.0, 8.0), None);
}

// ---------------------------------------------------------------- SVG figure

/// Checks that every tag of an SVG document is closed in order (a small XML well-formedness
/// check: names, self-closing tags, no stray '<' in text).
fn balanced(svg: &str) -> bool {
    let mut stack: Vec<&str> = Vec::new();
    let mut rest = svg;
    while let Some(i) = rest.find('<') {
        let Some(j) = rest[i..].find('>') else {
            return false;
        };
        let tag = &rest[i + 1..i + j];
        rest = &rest[i + j + 1..];
        if tag.starts_with('?') || tag.starts_with('!') {
            continue;
        }
        if let Some(name) = tag.strip_prefix('/') {
            if stack.pop() != Some(name.trim()) {
                return false;
            }
        } else if !tag.ends_with('/') {
            let name = tag.split_whitespace().next().unwrap_or("");
            if name.is_empty() {
                return false;
            }
            stack.push(name);
        }
    }
    stack.is_empty()
}

#[test]
fn figure_svg_has_four_titled_panels_and_is_well_formed() {
    let mut design = presets::fig3a();
    design.name = "A <b>&</b> \"test\"".to_string();
    let robot = Robot::new(&design).unwrap();
    let grid = Grid::of(&robot);
    let (maps, acc) = grid::evaluate(&robot, &grid);
    let svg = figure_svg(&design, &maps, &acc.global(AverageOver::Wcw));
    assert!(svg.starts_with("<svg"));
    assert!(svg.trim_end().ends_with("</svg>"));
    assert!(balanced(&svg));
    for t in [
        "Dexterity 1/κ(J)",
        "Stiffness index 1/κ(K)",
        "Stiffness magnitude M",
        "Wrench-closure workspace",
    ] {
        assert!(svg.contains(t), "missing {t}");
    }
    // The name is escaped, not markup.
    assert!(svg.contains("A &lt;b&gt;&amp;&lt;/b&gt;"));
    assert!(!svg.contains("<b>"));
    // Four embedded heatmaps of 101 x 101 px, and the global indices of Table 1 (GDI 0.759).
    assert_eq!(svg.matches("<image ").count(), 4);
    assert_eq!(svg.matches("data:image/png;base64,").count(), 4);
    assert!(svg.contains("GDI 0.759"));
    // The dashed boundary: many short black paths after the images.
    let after = &svg[svg.rfind("<image ").unwrap()..];
    assert!(after.matches("<polyline").count() > 20);
    // Size stays sane: under 400 kB for 101 x 101.
    assert!(svg.len() < 400_000, "{} bytes", svg.len());
}

#[test]
fn figure_svg_of_a_512_grid_stays_small() {
    let mut design = presets::fig4b();
    design.workspace.nx = 512;
    design.workspace.ny = 512;
    let robot = Robot::new(&design).unwrap();
    let grid = Grid::of(&robot);
    let (maps, acc) = grid::evaluate(&robot, &grid);
    let svg = figure_svg(&design, &maps, &acc.global(AverageOver::Wcw));
    assert!(balanced(&svg));
    // 4 maps of 262,144 cells: under 3 MB in all (about 3 bytes a cell raw; deflate does well).
    assert!(svg.len() < 3_000_000, "{} bytes", svg.len());
}

#[test]
fn height_for_width_gives_a_plot_without_slack() {
    // A 2 m x 1 m workspace in a 400 px panel: the plot is 400 - 116 = 284 px wide and so
    // 142 px high; the panel adds the 70 px of title and x axis.
    let mut design = presets::fig4b();
    design.workspace.x = [0.0, 2.0];
    let grid = grid_of(&design);
    let h = MapLayout::height_for_width(400.0, &grid);
    assert!((h - (284.0 / 2.0 + 70.0)).abs() < 1e-9, "{h}");
    let l = MapLayout::new(400, h as u32).fit_to(&grid);
    assert_eq!((l.plot.w, l.plot.h), (284, 142));
}

#[test]
fn figure_on_a_bitmap_shows_each_map_where_its_layout_says() {
    fonts();
    use cdpr::render::figure::{FigureLayout, draw_figure, figure_rgb};
    let design = presets::fig4a();
    let robot = Robot::new(&design).unwrap();
    let grid = Grid::of(&robot);
    let (maps, acc) = grid::evaluate(&robot, &grid);
    let fig = FigureLayout::new(&grid);
    let (w, h) = (fig.width, fig.height);
    let mut buf = vec![0u8; (3 * w * h) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        draw_figure(&root, &design, &maps, &acc.global(AverageOver::Wcw)).unwrap();
    }
    let mut rgb = vec![0u8; 3 * grid.poses()];
    for (q, kind) in MapKind::ALL.iter().enumerate() {
        figure_rgb(*kind, &maps, &mut rgb);
        let r = fig.image_rect(q);
        // Pixel (r.x + 10, r.y + r.h - 10) shows, by nearest neighbour, image pixel
        // (10 nx / w, (h - 10) ny / h) of the map (top row first).
        let (px, py) = (10usize, r.h as usize - 10);
        let (ix, iy) = (px * grid.nx / r.w as usize, py * grid.ny / r.h as usize);
        let want = &rgb[3 * (iy * grid.nx + ix)..3 * (iy * grid.nx + ix) + 3];
        assert_eq!(
            &pixel(&buf, w, r.x + px as i32, r.y + py as i32)[..],
            want,
            "{kind:?}"
        );
    }
    // The bottom corners of the triangle's map are outside the WCW, the top centre inside.
    let r = fig.image_rect(3);
    assert_eq!(
        pixel(&buf, w, r.x + 3, r.bottom() - 3),
        Colormap::Wcw.rgb(0.0)
    );
    assert_eq!(
        pixel(&buf, w, r.x + r.w / 2, r.y + 3),
        Colormap::Wcw.rgb(1.0)
    );
}

#[test]
fn rigid_platform_is_its_hull_rotated_by_phi() {
    fonts();
    let (w, h) = (400u32, 400u32);
    let design = presets::rigid_traditional();
    let view = RobotView::new(w, h, &design);
    // Every anchor and the workspace grown by the platform's reach (0.05 sqrt 2) fit inside
    // the 30 px margin.
    for c in &design.cables {
        let (x, y) = view.to_px(c.base[0], c.base[1]);
        assert!(
            (29.0..=371.0).contains(&x) && (29.0..=371.0).contains(&y),
            "{x} {y}"
        );
    }
    let fill = [205, 212, 222];
    for phi in [0.0, 0.5] {
        let mut buf = vec![0u8; (3 * w * h) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
            draw_robot(&root, &view, &design, (0.5, 0.5, phi)).unwrap();
        }
        // Inside the 0.1 m square platform, 0.03 m from the centre along its own x axis
        // (turned by phi), the hull's fill shows; 0.09 m out along that axis (beyond the
        // half-side of 0.05) it does not.
        let at = |r: f64| view.to_px(0.5 + r * phi.cos(), 0.5 + r * phi.sin());
        let (x, y) = at(0.03);
        assert_eq!(
            pixel(&buf, w, x.round() as i32, y.round() as i32),
            fill,
            "phi {phi}"
        );
        let (x, y) = at(0.09);
        assert_ne!(
            pixel(&buf, w, x.round() as i32, y.round() as i32),
            fill,
            "phi {phi}"
        );
        // Along the diagonal at 0.06 m the corner is inside only for phi = 0 (a corner at
        // 0.0707 m); turned by 0.5 rad the diagonal direction is cut by an edge at
        // 0.05 / cos(pi/4 - 0.5) = 0.0515 m.
        let d = std::f64::consts::FRAC_PI_4;
        let (x, y) = view.to_px(0.5 + 0.06 * d.cos(), 0.5 + 0.06 * d.sin());
        let inside = pixel(&buf, w, x.round() as i32, y.round() as i32) == fill;
        assert_eq!(inside, phi == 0.0, "phi {phi}");
    }
}

#[test]
fn compare_svg_has_two_rows_and_the_ratios() {
    use cdpr::render::figure::{CompareRow, compare_magnitude_scale, compare_svg};
    let eval = |id: &str| {
        let design = presets::get(id).unwrap();
        let robot = Robot::new(&design).unwrap();
        let grid = Grid::of(&robot);
        let (maps, acc) = grid::evaluate(&robot, &grid);
        (design, maps, acc.global(AverageOver::Wcw))
    };
    let (da, ma, ga) = eval("fig3a");
    let (db, mb, gb) = eval("fig4a");
    let rows = [
        CompareRow {
            design: &da,
            maps: &ma,
            global: &ga,
        },
        CompareRow {
            design: &db,
            maps: &mb,
            global: &gb,
        },
    ];
    let svg = compare_svg(&rows);
    assert!(svg.starts_with("<svg") && balanced(&svg));
    assert!(svg.contains(&da.name) && svg.contains(&db.name));
    assert_eq!(svg.matches("<image ").count(), 8);
    for t in ["Dexterity 1/κ(J)", "Wrench-closure workspace"] {
        assert_eq!(svg.matches(t).count(), 2);
    }
    // Table 1's ratios: GDI 0.759 / 0.684 = 1.110, WCW 0.663 / 0.500 = 1.33 (printed from the
    // computed indices with three decimals).
    let gdi = format!("GDI {:.3}", ga.gdi.unwrap() / gb.gdi.unwrap());
    assert!(gdi.starts_with("GDI 1.1"), "{gdi}");
    assert!(svg.contains(&gdi));
    assert!(svg.contains(&format!("WCW {:.3}", ga.wcw / gb.wcw)));
    // One magnitude scale for both rows: the larger maximum (Fig. 3a's).
    let hi = compare_magnitude_scale(&rows);
    assert_eq!(
        hi,
        ma.max(MapKind::StiffnessMagnitude)
            .max(mb.max(MapKind::StiffnessMagnitude))
    );
    assert!(hi > mb.max(MapKind::StiffnessMagnitude));
}

#[test]
fn a_cable_of_two_actuators_shows_both_colours() {
    fonts();
    // Fig. 4b with cable 1 driven by actuators 1 and 2.
    let mut design = presets::fig4b();
    design.transmission[1][0] = 1;
    let (w, h) = (400u32, 400u32);
    let view = RobotView::new(w, h, &design);
    let mut buf = vec![0u8; (3 * w * h) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        draw_robot(&root, &view, &design, (0.5, 0.5, 0.0)).unwrap();
    }
    // Along cable 1, from (0, 1) to (0.5, 0.5), both colours appear.
    let (mut first, mut second) = (0, 0);
    for k in 10..90 {
        let t = k as f64 / 100.0;
        let (x, y) = view.to_px(0.5 * t, 1.0 - 0.5 * t);
        first += colour_near(&buf, w, h, x, y, 1, actuator_rgb(0)) as usize;
        second += colour_near(&buf, w, h, x, y, 1, actuator_rgb(1)) as usize;
    }
    assert!(first > 10 && second > 10, "{first} {second}");
}
