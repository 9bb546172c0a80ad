//! A robot that is not in the library, added in one file: the Chaplygin sleigh on an incline
//! (a rigid body on a knife edge, pushed along its edge and turned about the vertical, with
//! gravity pulling it downhill through `generalized_forces`).
//!
//! What it takes: the trait impls of the robot (`PfaffianSystem`, `OutputMap`), its part of the
//! robot interface (`pfaff::registry::Robot`: the parts, the names, a built-in scenario) and
//! one registry line. Then the robot gets everything the built-in robots get:
//!
//! (a) the closed loop through the same runner, written as the same files;
//! (b) a 100-seed sweep;
//! (c) the SymPy export;
//! (d) the whole command line: `cargo run --release --example custom_robot -- simulate --robot
//!     sleigh` (or `robots`, `eval --robot sleigh --state …`, `export --robot sleigh …`).
//!
//! Without arguments it runs (a)–(d) and ends in assertions (tracking error, the sweep's
//! aggregate against single runs, the exported `G₂` against the hand formula).

use std::process::ExitCode;

use nalgebra::{Matrix2x3, Matrix3, Matrix3x2, SMatrix, SVector, Vector2, Vector3};
use pfaff::export::{ExportFormat, ExportWhat};
use pfaff::model::{DirectTorque, OutputMap, PfaffianSystem, Scalar, christoffel_coriolis};
use pfaff::registry::{Registry, Robot, RobotTable, check_table_keys, table_value};
use pfaff::runner::{Integrator, Names, write_run};
use pfaff::scenario::{
    ControllerKind, ControllerSpec, ErrorKind, NoiseSpec, ReferenceSpec, RegressorKind, Scenario,
    SlipSpec,
};

// ---------------------------------------------------------------------------------------
// The robot as trait impls (eqs. 1–4, 9).

/// The Chaplygin sleigh: `q = [x, y, φ]`, the knife edge at `(x, y)` heading `φ`, the centre of
/// mass `a` ahead of it on the edge's line; on a plane tilted by `β` about the world `y` axis
/// (downhill = −x). Inputs: a thrust `F` along the edge, a torque `τ` about the vertical.
#[derive(Debug, Clone, Copy)]
struct Sleigh {
    /// Mass `m`, kg.
    m: f64,
    /// Yaw inertia about the centre of mass `I_c`, kg m².
    i_c: f64,
    /// Distance of the centre of mass ahead of the edge `a`, m.
    a: f64,
    /// `m g sin β`, the downhill weight, N.
    downhill: f64,
}

impl PfaffianSystem<3, 1, 2> for Sleigh {
    /// `T = ½ m |ṗ_c|² + ½ I_c φ̇²`, `p_c = (x + a cos φ, y + a sin φ)`.
    fn inertia_matrix<T: Scalar>(&self, q: &SVector<T, 3>) -> SMatrix<T, 3, 3> {
        let (s, c) = q[2].sin_cos();
        let (m, a) = (T::from(self.m), T::from(self.a));
        Matrix3::new(
            m,
            T::zero(),
            -m * a * s,
            T::zero(),
            m,
            m * a * c,
            -m * a * s,
            m * a * c,
            T::from(self.i_c + self.m * self.a * self.a),
        )
    }
    fn coriolis_matrix<T: Scalar>(
        &self,
        q: &SVector<T, 3>,
        q_dot: &SVector<T, 3>,
    ) -> SMatrix<T, 3, 3> {
        christoffel_coriolis(|q| self.inertia_matrix(q), q, q_dot)
    }
    /// `δW = F (cos φ δx + sin φ δy) + τ δφ`.
    fn input_matrix<T: Scalar>(&self, q: &SVector<T, 3>) -> SMatrix<T, 3, 2> {
        let (s, c) = q[2].sin_cos();
        Matrix3x2::new(c, T::zero(), s, T::zero(), T::zero(), T::one())
    }
    /// The knife edge does not move sideways: `−sin φ ẋ + cos φ ẏ = 0`.
    fn constraint_matrix<T: Scalar>(&self, q: &SVector<T, 3>) -> SMatrix<T, 1, 3> {
        let (s, c) = q[2].sin_cos();
        SMatrix::<T, 1, 3>::new(-s, c, T::zero())
    }
    /// `v = [u, ω]`: the speed along the edge and the turn rate.
    fn null_space_basis<T: Scalar>(&self, q: &SVector<T, 3>) -> SMatrix<T, 3, 2> {
        self.input_matrix(q)
    }
    /// Gravity `∂V/∂q`, `V = m g sin β x_c`: `[m g sin β, 0, −m g sin β a sin φ]`.
    fn generalized_forces<T: Scalar>(
        &self,
        q: &SVector<T, 3>,
        _q_dot: &SVector<T, 3>,
    ) -> SVector<T, 3> {
        let w = T::from(self.downhill);
        Vector3::new(w, T::zero(), -w * T::from(self.a) * q[2].sin())
    }
}

/// The tracked point `L` ahead of the edge: `h = (x + L cos φ, y + L sin φ)`.
#[derive(Debug, Clone, Copy)]
struct Point {
    l: f64,
}

impl OutputMap<3, 2> for Point {
    fn output<T: Scalar>(&self, q: &SVector<T, 3>) -> SVector<T, 2> {
        let (s, c) = q[2].sin_cos();
        let l = T::from(self.l);
        Vector2::new(q[0] + l * c, q[1] + l * s)
    }
}

// ---------------------------------------------------------------------------------------
// Its part of the robot interface.

/// The registered robot: the sleigh of a `[robot]` table (`slope` in degrees, `look_ahead` in
/// m), with direct thrust and torque.
struct SleighRobot {
    sleigh: Sleigh,
    output: Point,
}

impl SleighRobot {
    fn from_table(table: &RobotTable) -> Result<Self, pfaff::Error> {
        check_table_keys("sleigh", table, &["slope", "look_ahead"])?;
        let slope: f64 = table_value(table, "slope", 5.0)?;
        let l: f64 = table_value(table, "look_ahead", 0.3)?;
        if !(l.is_finite() && l > 0.0 && slope.is_finite() && slope.abs() < 45.0) {
            return Err(pfaff::Error::InvalidArgument {
                what: "robot".into(),
                reason: format!("sleigh: look_ahead {l} must be > 0, slope {slope}° within ±45°"),
            });
        }
        let m = 5.0;
        Ok(Self {
            sleigh: Sleigh {
                m,
                i_c: 0.2,
                a: 0.2,
                downhill: m * 9.81 * slope.to_radians().sin(),
            },
            output: Point { l },
        })
    }
}

impl Robot<3, 1, 2, 5> for SleighRobot {
    type System = Sleigh;
    type Actuator = DirectTorque;
    type Output = Point;

    fn name(&self) -> String {
        "sleigh".into()
    }
    fn description(&self) -> String {
        "the Chaplygin sleigh on an incline (examples/custom_robot.rs)".into()
    }
    fn system(&self) -> &Sleigh {
        &self.sleigh
    }
    fn actuator(&self) -> &DirectTorque {
        &DirectTorque
    }
    fn output(&self) -> &Point {
        &self.output
    }
    fn look_ahead(&self) -> Option<f64> {
        Some(self.output.l)
    }
    fn options(&self) -> Vec<pfaff::registry::OptionInfo> {
        use pfaff::registry::OptionInfo;
        vec![
            OptionInfo::new("slope", 5.0.into(), "the incline's slope beta, degrees"),
            OptionInfo::new("look_ahead", 0.3.into(), "look-ahead distance L, m"),
        ]
    }
    fn names(&self) -> Names {
        let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect();
        Names {
            state: s(&["x", "y", "phi", "u", "omega"]),
            input: s(&["F", "tau"]),
            output: s(&["px", "py"]),
        }
    }
    fn scenarios(&self) -> Vec<Scenario> {
        vec![Scenario {
            name: "sleigh".into(),
            t_end: 60.0,
            dt: 0.01,
            substeps: 1,
            integrator: Integrator::Rk4,
            initial_state: vec![-0.5, 0.2, 0.3, 0.0, 0.0],
            reference: ReferenceSpec::figure_eight(0.0, 0.0, 2.0, 0.15),
            controller: ControllerSpec {
                beta1: 4.0.into(),
                beta2: 4.0.into(),
                alpha: 2.0.into(),
                gamma: [2.0, 2.0].into(),
                sigma: 0.001,
                prior_sigma: 0.001,
                u_max: [60.0, 10.0].into(),
                theta_hat0: Some([0.5, 0.5].into()),
                theta_hat0_factors: None,
                projection: true,
                theta_min: 0.1.into(),
                theta_max: f64::INFINITY.into(),
                recommended_theta_min: 0.1.into(),
                error: ErrorKind::SatAware,
                adaptation: true,
                regressor: RegressorKind::Ad,
                max_condition: 1e10,
            },
            noise: NoiseSpec {
                enabled: true,
                seed: 1,
                std: [0.005, 0.005, 0.003, 0.01, 0.01].into(),
            },
            slip: SlipSpec::default(),
        }]
    }
}

/// The built-in robots and the sleigh: the one registry line.
fn registry() -> Registry {
    let mut r = Registry::builtin();
    r.register("sleigh", vec!["sleigh".into()], SleighRobot::from_table);
    r
}

fn main() -> ExitCode {
    // (d) With arguments: the whole `pfaff` command line, the sleigh among its robots.
    if std::env::args_os().len() > 1 {
        return pfaff::cli::main_with(registry());
    }
    match demo() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("custom_robot: error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn demo() -> Result<(), Box<dyn std::error::Error>> {
    let reg = registry();
    let robot = reg.build("sleigh", &RobotTable::new())?;
    let out = std::env::temp_dir().join(format!("pfaff-custom-robot-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);

    // (a) The closed loop: the paper's controller with the two input gains unknown (θ = 1,
    // θ̂(0) = 0.5), on the reduced model with gravity, RK4, noise, saturation, λ per row.
    let s = robot.scenario(None)?;
    let run = robot.simulate(&s, ControllerKind::RobustAfl)?;
    let dir = out.join("run");
    write_run(&dir, &run)?;
    let m = &run.summary;
    println!(
        "(a) sleigh / robust-afl: rms_e = ({:.4}, {:.4}) m over t >= 20 s, max |lambda| = {:.2} N, theta_hat = {:?}",
        m.rms_e[0], m.rms_e[1], m.max_abs_lambda, m.theta_hat_final
    );
    assert!(!m.diverged, "{:?}", run.failure);
    assert!(
        m.rms_e.iter().all(|e| *e < 0.02) && m.max_e.iter().all(|e| *e < 0.05),
        "tracking: rms {:?}, max {:?}",
        m.rms_e,
        m.max_e
    );
    assert!(
        m.max_abs_lambda > 0.0,
        "the knife edge carries a lateral force"
    );
    for f in [
        "trajectory.csv",
        "summary.json",
        "path.png",
        "errors.svg",
        "lambda.png",
    ] {
        assert!(dir.join(f).exists(), "{f}");
    }
    assert_eq!(
        run.columns[..6],
        ["t", "x", "y", "phi", "u", "omega"].map(String::from)
    );

    // (b) A 100-seed sweep (30 s each); its aggregate is the single runs'.
    let mut short = s.clone();
    short.t_end = 30.0;
    let sweep = pfaff::sweep::sweep(&*robot, &short, ControllerKind::RobustAfl, 0, 100, false)?;
    let j = sweep
        .names
        .iter()
        .position(|n| n == "rms_e_px")
        .ok_or("no rms_e_px")?;
    for seed in [0_u64, 57, 99] {
        let mut one = short.clone();
        one.noise.seed = seed;
        let single = robot
            .simulate(&one, ControllerKind::RobustAfl)?
            .summary
            .rms_e[0];
        assert_eq!(sweep.values[seed as usize][j], single, "seed {seed}");
    }
    let agg = &sweep.aggregate[j];
    let mean = sweep.values.iter().map(|r| r[j]).sum::<f64>() / 100.0;
    assert_eq!(agg.count, 100);
    assert!(
        (agg.mean - mean).abs() <= 1e-15 * mean,
        "{} vs {mean}",
        agg.mean
    );
    println!(
        "(b) 100 seeds: rms_e_px mean {:.5} m, std {:.5}, max {:.5}",
        agg.mean, agg.std, agg.max
    );
    assert!(agg.max < 0.05, "every seed tracks: {}", agg.max);

    // (c) The SymPy export, traced from the impls above; its G₂ = Sᵀ G (gravity reduced)
    // against the hand formula [m g sin β cos φ, −m g sin β a sin φ] at the trace's state.
    let py = robot.export_text(ExportWhat::All, None, ExportFormat::Sympy)?;
    assert!(py.contains("state = [x, y, phi, u, omega]"), "{py}");
    let trace = robot.trace(ExportWhat::Model, None)?;
    let g2 = trace
        .export
        .outputs()
        .iter()
        .position(|o| o.name == "G2")
        .ok_or("gravity must give a G2")?;
    let values = trace.export.eval(&trace.sample)?;
    let phi = trace.sample[2];
    let sl = SleighRobot::from_table(&RobotTable::new())?.sleigh;
    let want = [sl.downhill * phi.cos(), -sl.downhill * sl.a * phi.sin()];
    for (g, w) in values[g2].iter().zip(want) {
        assert!((g - w).abs() < 1e-12 * w.abs().max(1.0), "G2 {g} vs {w}");
    }
    println!(
        "(c) SymPy export: {} lines, G2 = {:?}",
        py.lines().count(),
        values[g2]
    );
    // The hand check of J S (det = L, eq. 12's invertibility) on the export's D at the sample.
    let js = Matrix2x3::new(1.0, 0.0, -0.3 * phi.sin(), 0.0, 1.0, 0.3 * phi.cos())
        * sl.null_space_basis(&Vector3::new(0.0, 0.0, phi));
    assert!((js.determinant() - 0.3).abs() < 1e-12);

    // (d) The whole command line on this registry, in-process.
    let cli_out = out.join("cli");
    let code = pfaff::cli::main_from(
        registry(),
        [
            "pfaff",
            "simulate",
            "--robot",
            "sleigh",
            "--t-end",
            "25",
            "--out",
            cli_out.to_str().ok_or("path")?,
        ],
    );
    assert_eq!(code, ExitCode::SUCCESS);
    assert!(cli_out.join("summary.json").exists());
    let code = pfaff::cli::main_from(registry(), ["pfaff", "robots"]);
    assert_eq!(code, ExitCode::SUCCESS);
    std::fs::remove_dir_all(&out)?;
    println!("ok");
    Ok(())
}
