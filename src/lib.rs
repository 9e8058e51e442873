//! Kinetostatic analysis of planar cable-driven parallel robots with a transmission matrix,
//! after Khodadadi, Hosseini, Khalilpour, Taghirad and Cardou, "Kinematic analysis of planar
//! cable-driven robots with parallelogram links" (CCToMM M3 2021).
//!
//! The modules in layers, each importing only from the layers above it in this list (no
//! import circles among them):
//!
//! 1. formats: [`error`], [`design`], [`lanes`];
//! 2. the maths at one pose: [`closure`], [`forces`], [`robot`], [`statics`];
//! 3. over many poses: [`motion`] (over time), [`grid`] (maps, global indices, the force maps in [`grid::forces`]),
//!    [`orientation`], [`explore`], [`interference`] (the test at a pose, and the sweep over
//!    a grid's rows);
//! 4. front ends: [`presets`], [`link`], `caspr` (an importer), [`report`], [`render`], [`session`], `cli`, `web`.
//!
//! - [`caspr`]: CASPR model files as a design ([`caspr::import`]).
//! - [`design`]: the design file ([`Design`]), its validation and caps.
//! - [`robot`]: a compiled design ([`Robot`]): indices and matrices at one pose.
//! - [`closure`]: exact wrench-closure tests.
//! - [`forces`]: tension bounds, capacity margin, wrench feasibility, tension distribution.
//! - [`statics`]: the force analysis at one pose ([`statics::pose_forces`]).
//! - [`grid`]: maps over the workspace grid (the force maps too) and the global indices.
//! - [`interference`]: cables touching each other or crossing the platform at a pose, and the
//!   interference-free map.
//! - [`motion`]: paths over time with dynamics: winch lengths and speeds, tensions, infeasible
//!   intervals ([`motion::Motion`]).
//! - [`orientation`]: orientation workspaces of a rigid platform over a range of phi.
//! - [`lanes`]: the lane type of the SIMD kernels and the kernel builds ([`lanes::Kernel`]).
//! - [`presets`]: the paper's designs and ours, and the paper's Table 1.
//! - [`session`]: the designer's state (edits, undo, compare, autosave, links) the page drives.
//! - [`report`]: the texts shown about a design (summary, hover readout, inspector, CSV).
#![warn(missing_docs)]

pub mod caspr;
#[cfg(not(target_arch = "wasm32"))]
pub mod cli;
pub mod closure;
pub mod design;
pub mod error;
pub mod explore;
pub mod forces;
pub mod grid;
pub mod interference;
pub mod lanes;
pub mod link;
pub mod motion;
pub mod orientation;
pub mod presets;
pub mod render;
pub mod report;
pub mod robot;
pub mod session;
pub mod statics;
pub mod synthesis;
#[cfg(target_arch = "wasm32")]
pub mod web;

pub use design::{AxialStiffness, Cable, Design, Platform, Workspace};
pub use error::{Error, Result};
pub use grid::{AverageOver, GlobalIndices, Grid, MapKind, Maps};
pub use robot::{LocalIndices, PoseAnalysis, Robot};
