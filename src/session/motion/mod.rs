//! Room for the page's motion feature (the next issue): a trajectory of poses for the edited
//! design, its panel's state and methods as a type owned here (as [`super::forces`] and
//! [`super::rigid`] own theirs), composed by [`super::Session`]. The per-pose maths it runs
//! belongs below the grid ([`crate::robot`], [`crate::forces`]), the command in `cdpr`'s
//! `src/cli/`, and its link version in [`crate::link`].
