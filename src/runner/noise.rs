//! Seeded Gaussian measurement noise (spec S-6).

use nalgebra::SVector;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// Independent `N(0, std²)` noise on each measured state sample, from a seeded ChaCha8
/// generator (reproducible across platforms and runs).
#[derive(Debug, Clone)]
pub struct MeasurementNoise<const NX: usize> {
    std: SVector<f64, NX>,
    rng: ChaCha8Rng,
}

impl<const NX: usize> MeasurementNoise<NX> {
    /// Noise with standard deviations `std` and seed `seed`.
    pub fn new(std: SVector<f64, NX>, seed: u64) -> Self {
        Self {
            std,
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }

    /// `x + n`, `n_i ~ N(0, std_i²)`.
    #[inline(always)]
    pub fn measure(&mut self, x: &SVector<f64, NX>) -> SVector<f64, NX> {
        let mut xm = *x;
        for i in 0..NX {
            let z: f64 = StandardNormal.sample(&mut self.rng);
            xm[i] += self.std[i] * z;
        }
        xm
    }
}
