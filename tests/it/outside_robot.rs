//! A robot written outside the library runs closed loop through the public runner in a few
//! lines: a unicycle (a disk rolling upright, `M = diag(m, m, I)`) as trait impls, then
//! `Scenario::new` and `runner::simulate_system`, with its constraint force checked against the
//! hand value `λ = −m v ω` (the lateral projection of eq. 1: `n · p̈ = v ω`, `n = Aᵀ`).

use nalgebra::{Matrix3, Matrix3x2, SMatrix, SVector, Vector2};
use pfaff::model::{DirectTorque, OutputMap, PfaffianSystem, Scalar};
use pfaff::runner::{Names, simulate_system, write_run};
use pfaff::scenario::{ControllerKind, Scenario};

const MASS: f64 = 2.0;

struct Unicycle;

impl PfaffianSystem<3, 1, 2> for Unicycle {
    fn inertia_matrix<T: Scalar>(&self, _q: &SVector<T, 3>) -> SMatrix<T, 3, 3> {
        Matrix3::from_diagonal(&SVector::<T, 3>::new(
            T::from(MASS),
            T::from(MASS),
            T::from(0.1),
        ))
    }
    fn coriolis_matrix<T: Scalar>(
        &self,
        _q: &SVector<T, 3>,
        _v: &SVector<T, 3>,
    ) -> SMatrix<T, 3, 3> {
        SMatrix::zeros()
    }
    fn input_matrix<T: Scalar>(&self, q: &SVector<T, 3>) -> SMatrix<T, 3, 2> {
        let (s, c) = q[2].sin_cos();
        Matrix3x2::new(c, T::zero(), s, T::zero(), T::zero(), T::one())
    }
    fn constraint_matrix<T: Scalar>(&self, q: &SVector<T, 3>) -> SMatrix<T, 1, 3> {
        let (s, c) = q[2].sin_cos();
        SMatrix::<T, 1, 3>::new(-s, c, T::zero())
    }
    fn null_space_basis<T: Scalar>(&self, q: &SVector<T, 3>) -> SMatrix<T, 3, 2> {
        self.input_matrix(q)
    }
}

struct Ahead(f64);

impl OutputMap<3, 2> for Ahead {
    fn output<T: Scalar>(&self, q: &SVector<T, 3>) -> SVector<T, 2> {
        let (s, c) = q[2].sin_cos();
        Vector2::new(q[0] + c * T::from(self.0), q[1] + s * T::from(self.0))
    }
}

#[test]
fn an_outside_robot_runs_closed_loop_in_a_few_lines() {
    let s = Scenario::new("unicycle", vec![0.2, -0.1, 0.0, 0.0, 0.0]);
    let run = simulate_system::<_, _, _, 3, 1, 2, 5>(
        &Unicycle,
        &DirectTorque,
        &Ahead(0.2),
        &Names::numbered(3, 2),
        None,
        &s,
        ControllerKind::RobustAfl,
    )
    .unwrap();
    let m = &run.summary;
    assert!(!m.diverged, "{:?}", run.failure);
    assert!(m.rms_e.iter().all(|e| *e < 1e-3), "{:?}", m.rms_e);
    assert_eq!(
        run.columns,
        [
            "t",
            "q1",
            "q2",
            "q3",
            "v1",
            "v2",
            "yr_y1",
            "yr_y2",
            "e_y1",
            "e_y2",
            "u1",
            "u2",
            "theta_hat1",
            "theta_hat2",
            "lambda1"
        ]
    );
    let (v, w, lam) = (
        run.column("v1").unwrap(),
        run.column("v2").unwrap(),
        run.column("lambda1").unwrap(),
    );
    for k in (0..run.len()).step_by(97) {
        let want = -MASS * v[k] * w[k];
        assert!(
            (lam[k] - want).abs() <= 1e-10 * (1.0 + want.abs()),
            "row {k}: {} vs {want}",
            lam[k]
        );
    }
    // And the same files as every registered robot.
    let dir = std::env::temp_dir().join(format!("pfaff-outside-{}", std::process::id()));
    write_run(&dir, &run).unwrap();
    assert!(dir.join("trajectory.csv").exists() && dir.join("path.png").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}
