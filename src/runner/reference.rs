//! The reference of a scenario (eq. 10): the paper's figure-eight of eq. (51) for the first
//! two outputs and a sinusoid for each further one.

use nalgebra::SVector;
use pfaff_control::{Lissajous, Reference, ReferenceSample};

/// `y_r = [x_g + R sin 2ω_r t, y_g + R sin ω_r t, o₃ + a₃ sin w₃ t, …]`: the figure-eight of
/// eq. (51) on outputs 1 and 2 (only its first coordinate for a one-output robot), and
/// `o_i + a_i sin(w_i t)` on output `i ≥ 3` (e.g. the arm joints of a mobile manipulator).
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioReference<const K: usize> {
    /// The figure-eight of the first two outputs.
    pub plane: Lissajous,
    /// `(o_i, a_i, w_i)` for outputs 3…K, in order (`K − 2` of them).
    pub sinusoids: Vec<[f64; 3]>,
}

impl<const K: usize> Reference<K> for ScenarioReference<K> {
    #[inline]
    fn sample(&self, t: f64) -> ReferenceSample<K> {
        let b = self.plane.sample(t);
        let mut s = ReferenceSample {
            y: SVector::zeros(),
            y_dot: SVector::zeros(),
            y_ddot: SVector::zeros(),
        };
        for i in 0..K.min(2) {
            s.y[i] = b.y[i];
            s.y_dot[i] = b.y_dot[i];
            s.y_ddot[i] = b.y_ddot[i];
        }
        for (i, [o, a, w]) in self.sinusoids.iter().enumerate().take(K.saturating_sub(2)) {
            let (sn, cs) = (w * t).sin_cos();
            s.y[2 + i] = o + a * sn;
            s.y_dot[2 + i] = a * w * cs;
            s.y_ddot[2 + i] = -a * w * w * sn;
        }
        s
    }
}
