//! The design explorer: every transmission matrix C for a set of cables and m actuators,
//! evaluated on the workspace grid and ranked.
//!
//! Three parts, re-exported here:
//!
//! - [`enumerate`]: [`Enumeration`] (the candidates, with [`Enumeration::count`],
//!   [`Enumeration::unrank`] and [`Enumeration::rank`], and [`Enumeration::shard`] for
//!   slicing the work), [`canonical`], [`transmission_of`];
//! - [`evaluate`]: [`Explorer`] (evaluates candidates fast), [`Options`], the whole run
//!   [`explore`];
//! - [`select`](mod@select): [`Selection`], the one pipeline (distinct, filter, Pareto, rank,
//!   top) that `cdpr explore`, `cdpr merge` and the page call, and its parts [`Rank`],
//!   [`Filter`], [`pareto`], [`distinct`], [`merge_parts`].
//!
//! # The candidates
//!
//! Each cable is driven by exactly one actuator and every actuator drives at least one cable,
//! so a candidate is a partition of the k cables into m blocks, counted once up to relabelling
//! the actuators: S(k, m) candidates (Stirling numbers of the second kind; 966 for k = 8,
//! m = 3 and 1,701 for m = 4). A candidate is stored as a restricted growth string: `a[j]` is
//! the actuator of cable j, `a[0] = 0` and each `a[j]` is at most one more than the largest
//! before it, so actuator i is the one whose first cable comes i-th (the canonical row order
//! of C: rows ordered by their first cable). With `allow_unused`, a cable may also be left
//! out ([`UNUSED`]); then the count is the sum over the subsets of used cables of S(|subset|, m).
//! Candidates are numbered 0.. in lexicographic order of the string (actuators before
//! "unused"); [`Enumeration::unrank`] builds candidate `i` directly from a table of completion
//! counts, so a shard starts where it starts without generating the candidates before it.
//!
//! # Evaluation
//!
//! All candidates share the cables, so [`Explorer::new`] computes, once for the whole grid,
//! each distinct leg's unit vector and length at every pose; a candidate then only sums
//! columns of A = U C^T (eq. 8) and l_T = C l (eq. 10) and computes the indices with the
//! [`Robot`] kernel of that candidate, in the same order of operations as [`Robot`] pose by
//! pose, so the answers are those of [`Robot::indices_at`] summed over the grid to the bit
//! (and those of [`crate::grid::global_indices`], which sums in SIMD lanes, to rounding).
//!
//! # Forces
//!
//! For a design with a `forces` section, each candidate's [`Global`] also has the WFW ratio and
//! the mean capacity margin ([`Index::Wfw`], [`Index::Capacity`]), which [`Rank`], [`Filter`]
//! and the Pareto step use like the others; they are `None` for a design without forces (and
//! then absent from the JSON). The explorer computes them per candidate from the candidate's
//! columns (the capacity margin of [`crate::forces`] at each pose, summed pose by pose in grid
//! order: the bits of the per-pose path) into the grid's sums, whose [`GlobalIndices`] give
//! the candidate's [`Global`] (`Global::from`). The base design's tension bounds must fit candidates of m
//! actuators: one number for all, or a list of m ([`Explorer::new`] refuses other lists).
//!
//! With `allow_unused`, a pose where a left-out cable has zero length still counts (the cable
//! is not there); the zero-length threshold is that of the whole design, and a rigid
//! platform's characteristic length L is that of the whole design, written into each
//! candidate's design file so that it evaluates the same on its own.

pub mod enumerate;
pub mod evaluate;
pub mod select;

pub use enumerate::{Enumeration, MAX_CANDIDATES, UNUSED, canonical, transmission_of};
pub use evaluate::{Explorer, MAX_TABLE, Options, base_design, candidate_design, explore};
pub use select::{
    Candidate, Filter, Global, Index, Pareto, ParetoUse, Rank, Selected, Selection, distinct,
    legs_of, merge, merge_parts, pareto, pareto_front, physical_key, select,
};
