//! Fixed-step integrators for the plant under a zero-order-hold input.

use nalgebra::SVector;

use crate::runner::Plant;

/// The integration scheme.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Integrator {
    /// Explicit Euler (the paper, dt = 0.02 s).
    #[default]
    Euler,
    /// Classical 4th-order Runge–Kutta.
    Rk4,
}

impl Integrator {
    /// Advances `x` from `t` by one step `h` with the input `u` held constant.
    #[inline(always)]
    pub fn step<P: Plant<NX, NU>, const NX: usize, const NU: usize>(
        self,
        plant: &P,
        t: f64,
        x: &SVector<f64, NX>,
        u: &SVector<f64, NU>,
        h: f64,
    ) -> SVector<f64, NX> {
        match self {
            Self::Euler => x + plant.derivative(t, x, u) * h,
            Self::Rk4 => {
                let k1 = plant.derivative(t, x, u);
                let k2 = plant.derivative(t + 0.5 * h, &(x + k1 * (0.5 * h)), u);
                let k3 = plant.derivative(t + 0.5 * h, &(x + k2 * (0.5 * h)), u);
                let k4 = plant.derivative(t + h, &(x + k3 * h), u);
                x + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0)
            }
        }
    }

    /// Advances over one control period `dt` in `substeps` equal steps (input held: ZOH).
    #[inline(always)]
    pub fn advance<P: Plant<NX, NU>, const NX: usize, const NU: usize>(
        self,
        plant: &P,
        t: f64,
        x: &SVector<f64, NX>,
        u: &SVector<f64, NU>,
        dt: f64,
        substeps: usize,
    ) -> SVector<f64, NX> {
        let x_dot = plant.derivative(t, x, u);
        self.advance_from(plant, t, x, &x_dot, u, dt, substeps)
    }

    /// [`Self::advance`] when the caller already has `ẋ(t, x, u)` (the runner computes it for
    /// the constraint forces of the row): the first stage of the first step reuses it instead
    /// of evaluating the plant again. The same arithmetic as [`Self::advance`].
    #[inline(always)]
    #[expect(clippy::too_many_arguments, reason = "the integrator's inputs")]
    pub fn advance_from<P: Plant<NX, NU>, const NX: usize, const NU: usize>(
        self,
        plant: &P,
        t: f64,
        x: &SVector<f64, NX>,
        x_dot: &SVector<f64, NX>,
        u: &SVector<f64, NU>,
        dt: f64,
        substeps: usize,
    ) -> SVector<f64, NX> {
        let h = dt / substeps as f64;
        let mut x = self.step_from(plant, t, x, x_dot, u, h);
        for i in 1..substeps {
            x = self.step(plant, t + i as f64 * h, &x, u, h);
        }
        x
    }

    /// [`Self::step`] with `k₁ = ẋ(t, x, u)` given.
    #[inline(always)]
    fn step_from<P: Plant<NX, NU>, const NX: usize, const NU: usize>(
        self,
        plant: &P,
        t: f64,
        x: &SVector<f64, NX>,
        k1: &SVector<f64, NX>,
        u: &SVector<f64, NU>,
        h: f64,
    ) -> SVector<f64, NX> {
        match self {
            Self::Euler => x + k1 * h,
            Self::Rk4 => {
                let k2 = plant.derivative(t + 0.5 * h, &(x + k1 * (0.5 * h)), u);
                let k3 = plant.derivative(t + 0.5 * h, &(x + k2 * (0.5 * h)), u);
                let k4 = plant.derivative(t + h, &(x + k3 * h), u);
                x + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Vector1, Vector2};

    /// ẋ = −x + u: exact x(t) = u + (x0 − u) e^{−t}.
    struct Decay;
    impl Plant<1, 1> for Decay {
        fn derivative(&self, _t: f64, x: &Vector1<f64>, u: &Vector1<f64>) -> Vector1<f64> {
            u - x
        }
    }

    /// ẋ = [cos t, 0]: tests the time argument.
    struct Clock;
    impl Plant<2, 1> for Clock {
        fn derivative(&self, t: f64, _x: &Vector2<f64>, _u: &Vector1<f64>) -> Vector2<f64> {
            Vector2::new(t.cos(), 0.0)
        }
    }

    #[test]
    fn orders_of_accuracy() {
        let exact = 1.0 + (2.0 - 1.0) * (-1.0f64).exp();
        let run = |ig: Integrator, n: usize| {
            ig.advance(&Decay, 0.0, &Vector1::new(2.0), &Vector1::new(1.0), 1.0, n)[0]
        };
        let (e1, e2) = (
            (run(Integrator::Euler, 100) - exact).abs(),
            (run(Integrator::Euler, 200) - exact).abs(),
        );
        assert!(
            (e1 / e2 - 2.0).abs() < 0.05,
            "Euler first order: {}",
            e1 / e2
        );
        let (r1, r2) = (
            (run(Integrator::Rk4, 10) - exact).abs(),
            (run(Integrator::Rk4, 20) - exact).abs(),
        );
        assert!(
            (r1 / r2 - 16.0).abs() < 1.0,
            "RK4 fourth order: {}",
            r1 / r2
        );
        let sin1 =
            Integrator::Rk4.advance(&Clock, 0.0, &Vector2::zeros(), &Vector1::zeros(), 1.0, 50)[0];
        assert!((sin1 - 1.0f64.sin()).abs() < 1e-9);
    }
}
