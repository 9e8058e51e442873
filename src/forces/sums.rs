//! [`ForceSums`]: the sums of the force analysis over a set of poses (the grid's force maps,
//! the explorer's candidates), from which the WFW ratio and the mean capacity margin follow.

use super::wrench_feasible;

/// Sums of the force maps over a set of poses, mergeable across row bands. All zero for a
/// design without forces.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ForceSums {
    /// Poses evaluated with forces (0: the design has none).
    pub poses: usize,
    /// Wrench-feasible poses among them.
    pub feasible: usize,
    /// Sum of the capacity margin (N) over the wrench-feasible poses.
    pub margin_sum: f64,
}

impl ForceSums {
    /// Adds another band's sums.
    pub fn merge(&mut self, o: &ForceSums) {
        self.poses += o.poses;
        self.feasible += o.feasible;
        self.margin_sum += o.margin_sum;
    }

    /// Wrench-feasible poses / poses; `None` without forces.
    pub fn wfw(&self) -> Option<f64> {
        (self.poses > 0).then(|| self.feasible as f64 / self.poses as f64)
    }

    /// Mean capacity margin (N) over the wrench-feasible poses; `None` when there are none.
    pub fn capacity(&self) -> Option<f64> {
        (self.feasible > 0).then(|| self.margin_sum / self.feasible as f64)
    }

    /// Adds one pose of margin `margin` (`None`: undefined, not feasible).
    #[inline]
    pub(crate) fn add(&mut self, margin: Option<f64>) {
        self.poses += 1;
        if let Some(s) = margin.filter(|_| wrench_feasible(margin)) {
            self.feasible += 1;
            self.margin_sum += s;
        }
    }
}
