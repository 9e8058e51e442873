//! What the page shows of a rigid platform's cables at its pose: which cables interfere with
//! another one or cross the platform ([`crate::interference`]), for the robot view's warning.

use super::Session;
use crate::interference::{Interference, Report};

impl Session {
    /// Per cable of the last valid design: whether, at the platform's pose (x, y and the
    /// workspace's phi), it interferes with another cable or crosses the platform. All false
    /// when the design cannot be compiled for the test.
    pub fn cable_warnings(&self) -> Vec<bool> {
        let d = self.design();
        let k = d.cables.len();
        let Ok(i) = Interference::new(d) else {
            return vec![false; k];
        };
        let ((x, y), phi) = (self.pose(), d.workspace.phi);
        let mut r = Report::new();
        i.at(x, y, phi, &mut r);
        (0..k)
            .map(|j| r.crosses(j) || (0..k).any(|o| r.interferes(j, o)))
            .collect()
    }
}
