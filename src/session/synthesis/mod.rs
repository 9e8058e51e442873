//! Room for the page's synthesis feature (the issue after motion): searching anchors and
//! transmissions for a goal, its panel's state and methods as a type owned here, composed by
//! [`super::Session`] beside the explorer ([`super::explore`], whose enumeration and ranking
//! it can reuse through [`crate::explore`]). Its search over designs belongs in the kernel's
//! layer over many poses, its command in `src/cli/`, and its link version in [`crate::link`].
