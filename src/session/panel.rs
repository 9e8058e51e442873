//! The page's map panels, apart from the browser: each panel's title, colour map and pixels,
//! and the size a panel takes in its box. (Drawing maths, here until it can join
//! `crate::render`.)

use super::{OrientationView, RigidMaps, Slot};
use crate::grid::{Grid, MapKind, Maps};
use crate::render::chart::{LineStyle, MARGINS, MapFrame, Overlay};
use crate::render::colormap::Colormap;
use crate::render::forces::ForceMap;
use crate::render::heatmap::{fill_rgba, fill_rgba_wcw};

/// One map panel of a row: one of the paper's four, one of the two force maps (shown when
/// the design has a `forces` section), or one of the issue-10 maps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Panel {
    /// One of the paper's maps.
    Index(MapKind),
    /// A force map.
    Force(ForceMap),
    /// The orientation fraction of wrench closure (a design with a `phi_range`).
    Orientation,
    /// The orientation fraction of wrench feasibility (a `phi_range` and a `forces` section).
    OrientationFeasible,
    /// The interference-free map.
    Interference,
}

/// What a panel is drawn from: a slot's maps, its issue-10 maps and its boundaries.
#[derive(Debug, Clone, Copy)]
pub struct Source<'a> {
    /// The single-phi maps.
    pub maps: &'a Maps,
    /// The interference and orientation maps, when computed.
    pub rigid: Option<&'a RigidMaps>,
    /// The WCW's boundary.
    pub wcw: &'a [[[f64; 2]; 2]],
    /// The WFW's boundary.
    pub wfw: &'a [[[f64; 2]; 2]],
}

impl<'a> Source<'a> {
    /// Maps alone, with the WCW's boundary.
    pub fn of_maps(maps: &'a Maps, wcw: &'a [[[f64; 2]; 2]]) -> Source<'a> {
        Source {
            maps,
            rigid: None,
            wcw,
            wfw: &[],
        }
    }

    fn orientation(&self) -> Option<&'a OrientationView> {
        self.rigid?.orientation_on(&self.maps.grid)
    }

    fn orientation_feasible(&self) -> Option<&'a OrientationView> {
        self.rigid?.orientation_feasible_on(&self.maps.grid)
    }

    /// The orientation view a panel shows, if it is one and `self` has it.
    fn orientation_of(&self, p: Panel) -> Option<&'a OrientationView> {
        match p {
            Panel::Orientation => self.orientation(),
            Panel::OrientationFeasible => self.orientation_feasible(),
            _ => None,
        }
    }

    fn interference(&self) -> Option<&'a [u8]> {
        let r = self.rigid?;
        r.has_interference(&self.maps.grid)
            .then_some(&r.interference_free[..])
    }
}

impl Slot {
    /// What its panels are drawn from.
    pub fn source(&self) -> Source<'_> {
        Source {
            maps: &self.maps,
            rigid: Some(&self.rigid),
            wcw: &self.segments,
            wfw: &self.wfw_segments,
        }
    }
}

impl Panel {
    /// The nine, in the page's order.
    pub const ALL: [Panel; 9] = [
        Panel::Index(MapKind::Dexterity),
        Panel::Index(MapKind::StiffnessIndex),
        Panel::Index(MapKind::StiffnessMagnitude),
        Panel::Index(MapKind::WrenchClosure),
        Panel::Force(ForceMap::WrenchFeasible),
        Panel::Force(ForceMap::CapacityMargin),
        Panel::Orientation,
        Panel::OrientationFeasible,
        Panel::Interference,
    ];

    /// The name of its canvas (`#map-<name>`) and of its file.
    pub fn name(self) -> &'static str {
        match self {
            Panel::Index(k) => k.name(),
            Panel::Force(f) => f.name(),
            Panel::Orientation => "orientation_fraction",
            Panel::OrientationFeasible => "orientation_fraction_wrench_feasible",
            Panel::Interference => "interference_free",
        }
    }

    /// Whether `src` has this panel (the force maps only with a force analysis, the
    /// orientation fraction only with a phi range).
    pub fn shown(self, src: Source<'_>) -> bool {
        let maps = src.maps;
        match self {
            Panel::Index(_) => true,
            Panel::Force(_) => maps.wrench_feasible.len() == maps.grid.poses(),
            Panel::Orientation | Panel::OrientationFeasible => src.orientation_of(self).is_some(),
            Panel::Interference => src.interference().is_some(),
        }
    }

    /// The page's title.
    pub fn title(self) -> String {
        match self {
            Panel::Index(k) => title(k),
            Panel::Force(f) => f.title().to_string(),
            Panel::Orientation => "Orientation fraction (WCW)".into(),
            Panel::OrientationFeasible => "Orientation fraction (WFW)".into(),
            Panel::Interference => "Interference-free workspace".into(),
        }
    }

    /// The frame (title given, see [`Panel::title`]).
    pub fn frame<'a>(self, title: &'a str, src: Source<'a>) -> MapFrame<'a> {
        let grid = &src.maps.grid;
        match self {
            Panel::Index(k) => frame(k, title, grid),
            Panel::Force(f) => MapFrame {
                title,
                ..f.frame(src.maps)
            },
            Panel::Orientation | Panel::OrientationFeasible => {
                frame(MapKind::Dexterity, title, grid)
            }
            Panel::Interference => frame(MapKind::WrenchClosure, title, grid),
        }
    }

    /// The RGBA pixels (see [`rgba`]); a panel `src` does not have is left blank.
    pub fn rgba(self, src: Source<'_>, norm: f64, out: &mut Vec<u8>) {
        let maps = src.maps;
        let (nx, ny) = (maps.grid.nx, maps.grid.ny);
        out.resize(4 * nx * ny, 0);
        match self {
            Panel::Index(k) => rgba(k, maps, norm, out),
            Panel::Force(f) => f.pixels::<4>(maps, out),
            Panel::Orientation | Panel::OrientationFeasible => match src.orientation_of(self) {
                Some(o) => fill_rgba(&o.fraction, nx, ny, 0.0, 1.0, Colormap::Viridis, out),
                None => out.fill(0),
            },
            Panel::Interference => match src.interference() {
                Some(f) => fill_rgba_wcw(f, nx, ny, out),
                None => out.fill(0),
            },
        }
    }

    /// The boundaries drawn over it: the WCW's dashed over the dexterity, the WFW's over both
    /// force maps, the total-orientation (solid) and maximal (dashed) workspaces' over the
    /// orientation fraction, the usable workspace's (dashed) over the interference map.
    pub fn overlays<'a>(self, src: Source<'a>) -> Vec<Overlay<'a>> {
        let dashed = |segments: &'a [[[f64; 2]; 2]]| Overlay {
            segments,
            style: LineStyle::Dashed,
        };
        match self {
            Panel::Index(MapKind::Dexterity) => vec![dashed(src.wcw)],
            Panel::Force(_) => vec![dashed(src.wfw)],
            Panel::Index(_) => Vec::new(),
            Panel::Orientation | Panel::OrientationFeasible => {
                src.orientation_of(self).map_or_else(Vec::new, |o| {
                    vec![
                        Overlay {
                            segments: &o.total_segments,
                            style: LineStyle::Solid,
                        },
                        dashed(&o.maximal_segments),
                    ]
                })
            }
            Panel::Interference => match src.rigid {
                Some(r) if src.interference().is_some() => vec![dashed(&r.usable_segments)],
                _ => Vec::new(),
            },
        }
    }

    /// What besides the maps' generation changes its pixels: M's normalisation.
    pub fn norm_key(self, norm: f64) -> u64 {
        match self {
            Panel::Index(MapKind::StiffnessMagnitude) => norm.to_bits(),
            _ => 0,
        }
    }
}

/// The page's title of a panel: [`MapKind::title`], M with "/ max M" since the page shows M
/// divided by its largest value.
pub fn title(kind: MapKind) -> String {
    match kind {
        MapKind::StiffnessMagnitude => format!("{} / max M", kind.title()),
        _ => kind.title().to_string(),
    }
}

/// The colour map of a panel.
pub fn colormap(kind: MapKind) -> Colormap {
    match kind {
        MapKind::WrenchClosure => Colormap::Wcw,
        _ => Colormap::Viridis,
    }
}

/// The frame of a panel (every bar runs from 0 to 1: M is normalised).
pub fn frame<'a>(kind: MapKind, title: &'a str, grid: &'a Grid) -> MapFrame<'a> {
    MapFrame {
        title,
        grid,
        lo: 0.0,
        hi: 1.0,
        cmap: colormap(kind),
        unit: "",
    }
}

/// Writes the RGBA pixels of map `kind` into `out` (resized to 4 nx ny), one pixel a cell,
/// rows from y_min; M is divided by `norm` (by 1 when `norm` is not positive).
pub fn rgba(kind: MapKind, maps: &Maps, norm: f64, out: &mut Vec<u8>) {
    let (nx, ny) = (maps.grid.nx, maps.grid.ny);
    out.resize(4 * nx * ny, 0);
    let cmap = colormap(kind);
    let hi = if norm > 0.0 { norm } else { 1.0 };
    match kind {
        MapKind::Dexterity => fill_rgba(&maps.dexterity, nx, ny, 0.0, 1.0, cmap, out),
        MapKind::StiffnessIndex => fill_rgba(&maps.stiffness_index, nx, ny, 0.0, 1.0, cmap, out),
        MapKind::StiffnessMagnitude => {
            fill_rgba(&maps.stiffness_magnitude, nx, ny, 0.0, hi, cmap, out)
        }
        MapKind::WrenchClosure => fill_rgba_wcw(&maps.wrench_closure, nx, ny, out),
    }
}

/// The CSS size (width, height) of a panel in a box `box_w` wide: the height follows the
/// workspace's aspect (between 0.55 and 1.1 widths); with `max_h` (at least 80 px) the panel
/// is at most that tall, and then only as wide as a plot of that aspect needs. `None` for a
/// box under 20 px (not laid out yet).
pub fn size(box_w: f64, grid: &Grid, max_h: Option<f64>) -> Option<(f64, f64)> {
    if box_w < 20.0 {
        return None;
    }
    let aspect = (grid.x[1] - grid.x[0]) / (grid.y[1] - grid.y[0]);
    let aspect = if aspect.is_finite() && aspect > 0.0 {
        aspect
    } else {
        1.0
    };
    let [l, r, t, b] = MARGINS;
    let mut css_w = box_w;
    let mut css_h = ((css_w - l - r).max(1.0) / aspect + t + b).clamp(0.55 * css_w, 1.1 * css_w);
    if let Some(cap) = max_h.filter(|c| c.is_finite() && *c >= 80.0)
        && css_h > cap
    {
        css_h = cap;
        css_w = ((cap - t - b).max(1.0) * aspect + l + r).clamp(box_w.min(160.0), box_w);
    }
    Some((css_w.floor(), css_h))
}

/// Device pixels of a canvas of `css_w` x `css_h` CSS pixels at `scale` (at least 1 x 1).
pub fn device_size(css_w: f64, css_h: f64, scale: f64) -> (u32, u32) {
    (
        (css_w * scale).round().max(1.0) as u32,
        (css_h * scale).round().max(1.0) as u32,
    )
}
