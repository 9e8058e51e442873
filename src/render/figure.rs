//! The whole figure: four panels in two rows (dexterity with the dashed WCW boundary,
//! stiffness index; stiffness magnitude, wrench-closure workspace), each with axes in metres
//! and a colour bar, under the design's name, with the global indices underneath.
//!
//! Entry points: [`figure_svg`] (an SVG document, for export), [`draw_figure`] (any backend,
//! e.g. a bitmap), and the parts a page uses to draw it onto a canvas with fast image blits:
//! [`FigureLayout`], [`draw_figure_frames`], [`figure_rgb`], [`draw_figure_overlay`].
//! [`compare_svg`] draws two designs in two rows, as the paper's Figs. 5 and 6, with their
//! global indices and ratios as in Table 1.
//!
//! In the SVG the heatmaps are embedded as PNG images (data URLs) with
//! `image-rendering: pixelated`, one pixel a grid cell: drawing 10,201 (101 x 101) or 262,144
//! (512 x 512) cells as SVG rectangles would take megabytes and slow every viewer down, while
//! the PNG of a smooth index map deflates well and keeps every cell exact (the whole figure is
//! about 130 kB at 101 x 101 and 320 kB at 512 x 512). Axes, labels, colour bars and the
//! contour stay vector (plotters' SVG backend), so the figure scales and its text can be
//! edited.

use super::chart::{MapFrame, MapLayout, Rect, draw_heatmap, draw_map_frame, draw_overlay};
use super::colormap::Colormap;
use super::contour::wcw_boundary;
use super::heatmap::{ColourScale, fill_pixels, fill_pixels_wcw};
use super::png::data_url_rgb;
use super::{DrawResult, INK, Shift, bold_style, text_style};
use crate::design::Design;
use crate::grid::{AverageOver, GlobalIndices, MapKind, Maps};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

/// Panel size, px.
const PANEL: (u32, u32) = (420, 380);
/// Height of the heading and of the footer, px.
const HEAD: u32 = 40;
const FOOT: u32 = 34;

/// Title, colour scale (lo, hi), colour map and unit of each map as the figure draws it. The
/// stiffness magnitude is shown in N/m from 0 to its largest value over the grid.
pub fn map_frame_spec(kind: MapKind, maps: &Maps) -> MapFrame<'_> {
    let (hi, cmap, unit) = match kind {
        MapKind::Dexterity | MapKind::StiffnessIndex => (1.0, Colormap::Viridis, ""),
        MapKind::StiffnessMagnitude => {
            let hi = maps.max(MapKind::StiffnessMagnitude);
            let hi = if hi > 0.0 { hi } else { 1.0 };
            (hi, Colormap::Viridis, "N/m")
        }
        MapKind::WrenchClosure => (1.0, Colormap::Wcw, ""),
    };
    let title = kind.title();
    MapFrame {
        title,
        grid: &maps.grid,
        lo: 0.0,
        hi,
        cmap,
        unit,
    }
}

/// Where the figure's parts go, in pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FigureLayout {
    /// Figure width.
    pub width: u32,
    /// Figure height.
    pub height: u32,
    /// Top-left corner of each panel, in the order of [`MapKind::ALL`].
    pub panels: [(i32, i32); 4],
    /// The layout of one panel (relative to its corner).
    pub panel: MapLayout,
}

impl FigureLayout {
    /// The figure of maps on `grid` (plots keep the workspace's aspect).
    pub fn new(grid: &crate::grid::Grid) -> FigureLayout {
        let panels = std::array::from_fn(|q| {
            let q = q as i32;
            (
                (q % 2) * PANEL.0 as i32,
                HEAD as i32 + (q / 2) * PANEL.1 as i32,
            )
        });
        FigureLayout {
            width: 2 * PANEL.0,
            height: HEAD + 2 * PANEL.1 + FOOT,
            panels,
            panel: MapLayout::new(PANEL.0, PANEL.1).fit_to(grid),
        }
    }

    /// Where panel `q`'s heatmap goes, in figure pixels.
    pub fn image_rect(&self, q: usize) -> Rect {
        let (ox, oy) = self.panels[q.min(3)];
        let p = self.panel.plot;
        Rect {
            x: ox + p.x,
            y: oy + p.y,
            w: p.w,
            h: p.h,
        }
    }
}

fn fmt4(v: Option<f64>) -> String {
    v.map_or("—".to_string(), |v| format!("{v:.4}"))
}

fn panel<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &FigureLayout,
    q: usize,
) -> DrawingArea<DB, Shift> {
    root.clone().shrink(fig.panels[q], PANEL)
}

/// Draws everything but the heatmaps and the overlay: clears to white, the design's name,
/// the four panel frames with their colour bars, and the global indices.
pub fn draw_figure_frames<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &FigureLayout,
    design: &Design,
    maps: &Maps,
    global: &GlobalIndices,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let name = if design.name.is_empty() {
        "Design"
    } else {
        design.name.as_str()
    };
    root.draw(&Text::new(
        name.to_string(),
        (fig.width as i32 / 2, 12),
        bold_style(17.0, INK, HPos::Center, VPos::Top),
    ))?;
    for (q, kind) in MapKind::ALL.iter().enumerate() {
        draw_map_frame(
            &panel(root, fig, q),
            &fig.panel,
            &map_frame_spec(*kind, maps),
        )?;
    }
    let footer = format!(
        "GDI {}  ·  GSI {}  ·  GSM {} N/m  ·  WCW {:.4}  ({} × {} poses, averaged over {})",
        fmt4(global.gdi),
        fmt4(global.gsi),
        fmt4(global.gsm),
        global.wcw,
        maps.grid.nx,
        maps.grid.ny,
        match global.averaged_over {
            AverageOver::Wcw => "the WCW",
            AverageOver::Grid => "the grid",
        }
    );
    root.draw(&Text::new(
        footer,
        (fig.width as i32 / 2, (fig.height - FOOT / 2) as i32),
        text_style(13.0, INK, HPos::Center, VPos::Center),
    ))?;
    Ok(())
}

/// The RGB pixels (`3 * nx * ny` bytes, top row first) of the map `kind` as the figure
/// colours it.
pub fn figure_rgb(kind: MapKind, maps: &Maps, out: &mut [u8]) {
    let (nx, ny) = (maps.grid.nx, maps.grid.ny);
    let MapFrame { lo, hi, cmap, .. } = map_frame_spec(kind, maps);
    let scale = ColourScale { lo, hi, cmap };
    match kind {
        MapKind::Dexterity => fill_pixels::<3>(&maps.dexterity, (nx, ny), scale, out),
        MapKind::StiffnessIndex => fill_pixels::<3>(&maps.stiffness_index, (nx, ny), scale, out),
        MapKind::StiffnessMagnitude => {
            fill_pixels::<3>(&maps.stiffness_magnitude, (nx, ny), scale, out)
        }
        MapKind::WrenchClosure => fill_pixels_wcw::<3>(&maps.wrench_closure, nx, ny, out),
    }
}

/// Draws the dashed WCW boundary over the dexterity panel (after the heatmaps).
pub fn draw_figure_overlay<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &FigureLayout,
    maps: &Maps,
) -> DrawResult<DB> {
    let segments = wcw_boundary(&maps.wrench_closure, &maps.grid);
    draw_overlay(
        &panel(root, fig, 0),
        &fig.panel,
        &maps.grid,
        &segments,
        None,
    )
}

/// Draws the whole figure on any backend, the heatmaps blitted pixel by pixel
/// ([`draw_heatmap`]). The root should be [`FigureLayout::new`]'s width x height.
pub fn draw_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    design: &Design,
    maps: &Maps,
    global: &GlobalIndices,
) -> DrawResult<DB> {
    let fig = FigureLayout::new(&maps.grid);
    draw_figure_frames(root, &fig, design, maps, global)?;
    let (nx, ny) = (maps.grid.nx, maps.grid.ny);
    let mut rgb = vec![0u8; 3 * nx * ny];
    let mut rgba = vec![255u8; 4 * nx * ny];
    for (q, kind) in MapKind::ALL.iter().enumerate() {
        figure_rgb(*kind, maps, &mut rgb);
        for (d, s) in rgba.chunks_exact_mut(4).zip(rgb.chunks_exact(3)) {
            d[..3].copy_from_slice(s);
        }
        draw_heatmap(&panel(root, &fig, q), &fig.panel, &rgba, nx, ny)?;
    }
    draw_figure_overlay(root, &fig, maps)
}

/// Splits plotters' SVG output into its opening `<svg ...>` tag and its body.
fn split_svg(doc: &str) -> (&str, &str) {
    let open_end = doc.find('>').map_or(0, |i| i + 1);
    let close = doc.rfind("</svg>").unwrap_or(doc.len());
    (&doc[..open_end], &doc[open_end..close.max(open_end)])
}

/// The 2 x 2 figure of `maps` (of `design`) with the global indices `global`, as SVG.
pub fn figure_svg(design: &Design, maps: &Maps, global: &GlobalIndices) -> String {
    figure(design, maps, global).text
}

/// As [`figure_svg`], with the document's size.
pub fn figure(design: &Design, maps: &Maps, global: &GlobalIndices) -> super::Svg {
    let fig = FigureLayout::new(&maps.grid);
    let size = (fig.width, fig.height);
    // Pass 1: heading, frames, colour bars, footer. Pass 2: the overlay. The images go
    // between the two, so the dashed boundary lies over the heatmap. (Drawing into a String
    // cannot fail; an error would only leave a part out.)
    let mut frames = String::new();
    {
        let root = SVGBackend::with_string(&mut frames, size).into_drawing_area();
        let _ = draw_figure_frames(&root, &fig, design, maps, global);
        let _ = root.present();
    }
    let mut overlay = String::new();
    {
        let root = SVGBackend::with_string(&mut overlay, size).into_drawing_area();
        let _ = draw_figure_overlay(&root, &fig, maps);
        let _ = root.present();
    }
    let (nx, ny) = (maps.grid.nx, maps.grid.ny);
    let mut rgb = vec![0u8; 3 * nx * ny];
    let mut images = String::new();
    for (q, kind) in MapKind::ALL.iter().enumerate() {
        figure_rgb(*kind, maps, &mut rgb);
        images.push_str(&image_tag(fig.image_rect(q), &rgb, nx, ny));
    }
    super::Svg {
        text: assemble(&frames, &images, &overlay),
        width: size.0,
        height: size.1,
    }
}

/// One row of the comparison figure: a design, its maps and its global indices.
#[derive(Debug, Clone, Copy)]
pub struct CompareRow<'a> {
    /// The design (its name heads the row).
    pub design: &'a Design,
    /// Its maps.
    pub maps: &'a Maps,
    /// Its global indices.
    pub global: &'a GlobalIndices,
}

/// Height of a row heading and of the ratio line, px.
const ROW_HEAD: u32 = 30;
const RATIO: u32 = 30;

/// The size of the comparison figure: four panels a row, two rows.
pub fn compare_size() -> (u32, u32) {
    (4 * PANEL.0, 2 * (ROW_HEAD + PANEL.1) + RATIO)
}

fn row_heading(letter: char, row: &CompareRow<'_>) -> String {
    let g = row.global;
    let name = if row.design.name.is_empty() {
        "Design"
    } else {
        row.design.name.as_str()
    };
    format!(
        "({letter}) {name}   GDI {} · GSI {} · GSM {} N/m · WCW {:.4}",
        fmt4(g.gdi),
        fmt4(g.gsi),
        fmt4(g.gsm),
        g.wcw
    )
}

fn ratio(a: Option<f64>, b: Option<f64>) -> String {
    match (a, b) {
        (Some(a), Some(b)) if b != 0.0 => format!("{:.3}", a / b),
        _ => "—".to_string(),
    }
}

/// Corner of panel `q` (column) of row `r`.
fn compare_panel_at(r: usize, q: usize) -> (i32, i32) {
    (
        q as i32 * PANEL.0 as i32,
        ((r as u32 + 1) * ROW_HEAD + r as u32 * PANEL.1) as i32,
    )
}

/// Draws the comparison figure (two designs in two rows, the four maps of each in a row,
/// as in the paper's Figs. 5 and 6) except its heatmaps and overlays. The stiffness
/// magnitude of both rows shares one scale (0 to the larger maximum) so that colours compare.
pub fn draw_compare_frames<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    rows: &[CompareRow<'_>; 2],
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let mag_hi = compare_magnitude_scale(rows);
    for (r, row) in rows.iter().enumerate() {
        let grid = &row.maps.grid;
        let layout = MapLayout::new(PANEL.0, PANEL.1).fit_to(grid);
        root.draw(&Text::new(
            row_heading((b'a' + r as u8) as char, row),
            (
                12,
                (r as u32 * (ROW_HEAD + PANEL.1) + ROW_HEAD / 2 + 2) as i32,
            ),
            bold_style(14.0, INK, HPos::Left, VPos::Center),
        ))?;
        for (q, kind) in MapKind::ALL.iter().enumerate() {
            let mut frame = map_frame_spec(*kind, row.maps);
            if *kind == MapKind::StiffnessMagnitude {
                frame.hi = mag_hi;
            }
            let area = root.clone().shrink(compare_panel_at(r, q), PANEL);
            draw_map_frame(&area, &layout, &frame)?;
        }
    }
    let (a, b) = (rows[0].global, rows[1].global);
    let line = format!(
        "(a) / (b):   GDI {} · GSI {} · GSM {} · WCW {}",
        ratio(a.gdi, b.gdi),
        ratio(a.gsi, b.gsi),
        ratio(a.gsm, b.gsm),
        ratio(Some(a.wcw), Some(b.wcw))
    );
    let (w, h) = compare_size();
    root.draw(&Text::new(
        line,
        (w as i32 / 2, (h - RATIO / 2) as i32),
        text_style(13.0, INK, HPos::Center, VPos::Center),
    ))?;
    Ok(())
}

/// The shared top of the stiffness-magnitude scale of a comparison: the larger maximum.
pub fn compare_magnitude_scale(rows: &[CompareRow<'_>; 2]) -> f64 {
    let hi = rows
        .iter()
        .map(|r| r.maps.max(MapKind::StiffnessMagnitude))
        .fold(0.0, f64::max);
    if hi > 0.0 { hi } else { 1.0 }
}

/// Where the heatmap of map `q` (in the order of [`MapKind::ALL`]) of row `r` goes, in
/// figure pixels.
pub fn compare_image_rect(rows: &[CompareRow<'_>; 2], r: usize, q: usize) -> Rect {
    let (r, q) = (r.min(1), q.min(3));
    let p = MapLayout::new(PANEL.0, PANEL.1)
        .fit_to(&rows[r].maps.grid)
        .plot;
    let (ox, oy) = compare_panel_at(r, q);
    Rect {
        x: ox + p.x,
        y: oy + p.y,
        w: p.w,
        h: p.h,
    }
}

/// The comparison figure of two designs as SVG: rows (a) and (b) with the four maps each,
/// the dashed WCW boundary over both dexterity maps, each row's global indices and their
/// ratios (a) / (b) as in Table 1.
pub fn compare_svg(rows: &[CompareRow<'_>; 2]) -> String {
    compare(rows).text
}

/// As [`compare_svg`], with the document's size.
pub fn compare(rows: &[CompareRow<'_>; 2]) -> super::Svg {
    let size = compare_size();
    let mut frames = String::new();
    {
        let root = SVGBackend::with_string(&mut frames, size).into_drawing_area();
        let _ = draw_compare_frames(&root, rows);
        let _ = root.present();
    }
    let mut overlay = String::new();
    {
        let root = SVGBackend::with_string(&mut overlay, size).into_drawing_area();
        for (r, row) in rows.iter().enumerate() {
            let grid = &row.maps.grid;
            let layout = MapLayout::new(PANEL.0, PANEL.1).fit_to(grid);
            let segments = wcw_boundary(&row.maps.wrench_closure, grid);
            let area = root.clone().shrink(compare_panel_at(r, 0), PANEL);
            let _ = draw_overlay(&area, &layout, grid, &segments, None);
        }
        let _ = root.present();
    }
    let mag_hi = compare_magnitude_scale(rows);
    let mut images = String::new();
    for (r, row) in rows.iter().enumerate() {
        let (nx, ny) = (row.maps.grid.nx, row.maps.grid.ny);
        let mut rgb = vec![0u8; 3 * nx * ny];
        for (q, kind) in MapKind::ALL.iter().enumerate() {
            if *kind == MapKind::StiffnessMagnitude {
                let scale = ColourScale {
                    lo: 0.0,
                    hi: mag_hi,
                    cmap: Colormap::Viridis,
                };
                fill_pixels::<3>(&row.maps.stiffness_magnitude, (nx, ny), scale, &mut rgb);
            } else {
                figure_rgb(*kind, row.maps, &mut rgb);
            }
            let rect = compare_image_rect(rows, r, q);
            images.push_str(&image_tag(rect, &rgb, nx, ny));
        }
    }
    super::Svg {
        text: assemble(&frames, &images, &overlay),
        width: size.0,
        height: size.1,
    }
}

/// The SVG `<image>` of a map's cells (`rgb`, `nx` x `ny`) stretched over the plot `r`, its
/// cells kept sharp.
pub(crate) fn image_tag(r: Rect, rgb: &[u8], nx: usize, ny: usize) -> String {
    format!(
        "<image x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" preserveAspectRatio=\"none\" \
         style=\"image-rendering:pixelated;image-rendering:crisp-edges\" href=\"{}\"/>\n",
        r.x,
        r.y,
        r.w,
        r.h,
        data_url_rgb(rgb, nx as u32, ny as u32)
    )
}

/// Frames, then images, then the overlay, in one document.
fn assemble(frames: &str, images: &str, overlay: &str) -> String {
    let (open, body) = split_svg(frames);
    let (_, over) = split_svg(overlay);
    let mut out = String::with_capacity(open.len() + body.len() + images.len() + over.len() + 16);
    out.push_str(open);
    out.push_str(body);
    out.push_str(images);
    out.push_str(over);
    out.push_str("</svg>\n");
    out
}
