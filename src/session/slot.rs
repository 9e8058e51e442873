//! One design of a [`super::Session`]: its last valid design, compiled robot, maps and global
//! indices.

use crate::design::Design;
use crate::error::Result;
use crate::grid::{self, AverageOver, GlobalIndices, MapKind, Maps};
use crate::robot::Robot;

/// A clock in milliseconds (the page's `performance.now`, `Instant` natively).
pub type Clock = fn() -> f64;

/// One design, evaluated on its grid.
#[derive(Debug, Clone)]
pub struct Slot {
    /// The last valid design (what the maps show).
    pub design: Design,
    /// The design, compiled.
    pub robot: Robot,
    /// The four maps over the design's grid.
    pub maps: Maps,
    /// Sums over the grid and over its wrench-closure poses, so the averaging set can change
    /// without recomputing.
    acc: grid::Accumulator,
    /// The set GDI, GSI and GSM average over.
    over: AverageOver,
    /// Global indices over `over`.
    pub global: GlobalIndices,
    /// The dashed boundary of the wrench-closure workspace.
    pub segments: Vec<[[f64; 2]; 2]>,
    /// The dashed boundary of the wrench-feasible workspace (empty without forces).
    pub wfw_segments: Vec<[[f64; 2]; 2]>,
    /// The interference-free map, the usable workspace and the orientation workspaces, on
    /// the maps' grid (computed here, on this thread, also when the maps come from workers).
    pub rigid: super::RigidMaps,
    /// The global figures of `rigid` on the last full grid (a preview leaves them).
    pub rigid_global: super::RigidGlobal,
    /// The largest M over the map.
    pub m_max: f64,
    /// Identifies the maps' values (unique within a session), so that a panel refills its
    /// pixels only for new maps.
    pub generation: u64,
    /// Milliseconds the last evaluation took.
    pub compute_ms: f64,
    /// The generation of `design` while its maps are computed elsewhere ([`Slot::deferred`]);
    /// `maps` show an earlier design meanwhile.
    pub pending: Option<u64>,
    /// Whether [`Slot::set_design`] leaves the maps to the page's workers ([`super::workers`]).
    pub deferred: bool,
    /// Whether `maps` are a preview: the design's grid sampled to what the plots show
    /// ([`Grid::sampled`], during a drag or a key-move), while `global` stays that of the
    /// last full grid until [`Slot::set_design`] computes it again.
    pub preview: bool,
}

impl Slot {
    /// Evaluates `design`, averaging over `over`.
    pub fn new(design: Design, over: AverageOver, generation: u64, clock: Clock) -> Result<Slot> {
        let t0 = clock();
        let robot = Robot::new(&design)?;
        let g = grid::Grid::of(&robot);
        let (maps, acc) = grid::evaluate(&robot, &g);
        let mut s = Slot {
            design,
            robot,
            acc,
            over,
            global: acc.global(over),
            segments: Vec::new(),
            wfw_segments: Vec::new(),
            rigid: super::RigidMaps::default(),
            rigid_global: super::RigidGlobal::default(),
            m_max: 0.0,
            maps,
            generation,
            compute_ms: 0.0,
            pending: None,
            deferred: false,
            preview: false,
        };
        s.finish();
        s.compute_ms = clock() - t0;
        Ok(s)
    }

    /// Averages GDI, GSI and GSM over `over` from now on.
    pub fn set_over(&mut self, over: AverageOver) {
        self.over = over;
        self.global = self.acc.global(over);
    }

    fn finish(&mut self) {
        self.finish_index_maps();
        self.rigid = super::RigidMaps::of(&self.robot, &self.maps);
        if !self.preview {
            self.rigid_global = super::RigidGlobal::of(&self.rigid, &self.maps.grid);
        }
    }

    fn finish_index_maps(&mut self) {
        self.segments =
            crate::render::contour::wcw_boundary(&self.maps.wrench_closure, &self.maps.grid);
        self.m_max = self.maps.max(MapKind::StiffnessMagnitude);
        self.wfw_segments = crate::render::forces::wfw_boundary(&self.maps);
    }

    /// Recomputes for a new design; reuses the map buffers when the grid size is unchanged.
    pub fn set_design(&mut self, design: Design, generation: u64, clock: Clock) -> Result<()> {
        self.set_design_on(design, generation, clock, None)
    }

    /// As [`Slot::set_design`], on the design's grid sampled to at most `cells` (w, h)
    /// ([`Grid::sampled`]) when given: every cell computed has the full grid's bits at that
    /// cell, but only the maps are new (`preview`; the global indices stay those of the last
    /// full grid). Never deferred to the workers. A grid no finer than `cells` is computed
    /// whole, as [`Slot::set_design`] does.
    pub fn set_design_on(
        &mut self,
        design: Design,
        generation: u64,
        clock: Clock,
        cells: Option<(usize, usize)>,
    ) -> Result<()> {
        let t0 = clock();
        let robot = Robot::new(&design)?;
        let full = grid::Grid::of(&robot);
        let g = cells.map_or(full, |(w, h)| full.sampled(w, h));
        let preview = g.sample_of.is_some();
        if self.deferred && !preview {
            (self.design, self.robot, self.pending) = (design, robot, Some(generation));
            return Ok(());
        }
        let acc = if g.nx == self.maps.grid.nx && g.ny == self.maps.grid.ny {
            self.maps.grid = g;
            let m = &mut self.maps;
            (m.wrench_feasible, m.capacity_margin) = crate::grid::forces::new_maps(&robot, &g);
            grid::evaluate_rows(&robot, &g, 0..g.ny, Some(m.rows_mut()))
        } else {
            let (maps, acc) = grid::evaluate(&robot, &g);
            self.maps = maps;
            acc
        };
        if !preview {
            self.acc = acc;
            self.global = acc.global(self.over);
        }
        self.preview = preview;
        self.design = design;
        self.robot = robot;
        self.finish();
        self.generation = generation;
        self.compute_ms = clock() - t0;
        self.pending = None;
        Ok(())
    }

    /// Shows maps computed elsewhere for the design of `generation` (see [`super::workers`]);
    /// `design` stays pending if it has changed since.
    pub(super) fn install(&mut self, generation: u64, maps: Maps, acc: grid::Accumulator, ms: f64) {
        (self.maps, self.acc, self.global) = (maps, acc, acc.global(self.over));
        self.preview = false;
        if self.pending == Some(generation) {
            self.pending = None;
        }
        if self.pending.is_none() {
            self.finish();
        } else {
            // `robot` is a newer design than these maps: keep the issue-10 maps of the last
            // one computed until its own maps come back.
            let rigid = std::mem::take(&mut self.rigid);
            self.finish_index_maps();
            self.rigid = rigid;
        }
        self.generation = generation;
        self.compute_ms = ms;
    }

    /// The centre of the design's workspace.
    pub fn centre(&self) -> (f64, f64) {
        let w = &self.design.workspace;
        (0.5 * (w.x[0] + w.x[1]), 0.5 * (w.y[0] + w.y[1]))
    }
}
