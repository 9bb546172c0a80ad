//! `pfaff eval`: the cross-check interface. For the paper's WMR one JSON object with the model,
//! Lie-derivative and control quantities at one state, keys and conventions exactly as in the
//! spec's reference file `tests/data/wmr_reference.json` (spec S-8; matrices as arrays of
//! rows); for every other robot the reduction and the Lie derivatives ([`eval_reduced`]).

use nalgebra::{SVector, Vector2, Vector5, Vector6};
use pfaff_control::Lissajous;
use pfaff_control::{ControlError, Reduced, invert_decoupling, lie_derivatives, reduced_matrices};
use pfaff_model::{Actuator, AtTheta, ControlAffine, OnConfiguration, OutputMap, PfaffianSystem};
use pfaff_robots::wmr::{LookAhead, Wmr, WmrTheta};
use serde::Serialize;

use crate::json::{rows, vector};

/// The model quantities of issue 2 (true `θ`) and the estimated ones (at `θ̂`).
#[derive(Debug, Clone, Serialize)]
#[expect(non_snake_case, reason = "keys are the reference file's symbols")]
pub struct ModelReport {
    /// `M₂` (eq. 7).
    pub M2: Vec<Vec<f64>>,
    /// `C₂` (eq. 7).
    pub C2: Vec<Vec<f64>>,
    /// `B₂` (eq. 7).
    pub B2: Vec<Vec<f64>>,
    /// `f(x)` (eq. 8).
    pub f_x: Vec<f64>,
    /// `g(x)` (eq. 8), 5 × 2.
    pub g_x: Vec<Vec<f64>>,
    /// `h(q)` (eq. 49).
    pub h: Vec<f64>,
    /// `L_f h` (eq. 11).
    pub Lf_h: Vec<f64>,
    /// `L_f²h` (eq. 11).
    pub Lf2_h: Vec<f64>,
    /// `D` (eq. 12).
    pub D: Vec<Vec<f64>>,
    /// `det D`.
    pub det_D: f64,
    /// `L_f²ĥ` at `θ̂` (eq. 15).
    pub Lf2_h_hat: Vec<f64>,
    /// `D̂` at `θ̂` (eq. 15).
    pub D_hat: Vec<Vec<f64>>,
    /// `det D̂`.
    pub det_D_hat: f64,
}

/// The paper's WMR's `θ̂` (eq. 50) as a user gives it to `eval` or `export`: six finite
/// entries with the signs every physical robot has. `θ₁ = 1/(m r)`, `θ₃ = b/(I r)`,
/// `θ₄ = 1/(m r²)`, `θ₅ = b²/(I r²)` are positive (a zero `θ̂₁` or `θ̂₃` makes `D̂` singular
/// everywhere), and `θ₂ = m_c d/m`, `θ₆ = m_c d/I` both have the sign of `d`, so they cannot
/// have opposite signs.
pub fn check_wmr_theta_hat(th: &[f64]) -> Result<(), crate::Error> {
    let bad = |reason: String| crate::Error::InvalidArgument {
        what: "theta_hat".into(),
        reason,
    };
    if th.len() != 6 {
        return Err(bad(format!(
            "expected 6 numbers (θ̂ of eq. 50), got {}",
            th.len()
        )));
    }
    if let Some((i, v)) = th.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(bad(format!("θ̂{} = {v} is not finite", i + 1)));
    }
    for (i, what) in [
        (0, "1/(m r)"),
        (2, "b/(I r)"),
        (3, "1/(m r²)"),
        (4, "b²/(I r²)"),
    ] {
        if th[i] <= 0.0 {
            return Err(bad(format!(
                "θ̂{} = {} estimates {what}, which is > 0 for every robot (m, I, r, b > 0)",
                i + 1,
                crate::scenario::num(th[i])
            )));
        }
    }
    if th[1] * th[5] < 0.0 {
        return Err(bad(format!(
            "θ̂₂ = {} and θ̂₆ = {} estimate m_c d/m and m_c d/I, which have the sign of d: they cannot differ in sign",
            crate::scenario::num(th[1]),
            crate::scenario::num(th[5])
        )));
    }
    Ok(())
}

/// Evaluates the model quantities of the WMR at `x` with the true `θ` of `wmr` and at `theta_hat`.
///
/// `M2`, `C2`, `B2`, `f_x`, `g_x`, `Lf2_h`, `D` come from the generic reduction of the
/// 3-coordinate model (eqs. 5–8, `Ṡ` by AD); the `_hat` values from the `θ`-parametrized model
/// at `θ̂` through the same Lie-derivative engine (eq. 15).
pub fn model_report(
    wmr: &Wmr,
    output: &LookAhead,
    x: &Vector5<f64>,
    theta_hat: &Vector6<f64>,
) -> Result<ModelReport, crate::Error> {
    pfaff_control::check_finite("theta_hat", theta_hat)?;
    let motor = wmr.params().motor()?;
    let reduced = Reduced::new(wmr, &motor);
    let q = x.fixed_rows::<3>(0).into_owned();
    let v: Vector2<f64> = x.fixed_rows::<2>(3).into_owned();
    let rm = reduced_matrices(wmr, &motor, &q, &v);
    let out = OnConfiguration(output);
    let lie = lie_derivatives(&reduced, &out, x)?;
    let f: SVector<f64, 5> = reduced.drift(x);
    let g = ControlAffine::<5, 2>::input_fields(&reduced, x);
    let model = WmrTheta::new(wmr.params());
    let at_hat = AtTheta::<_, 3, 6>::new(&model, *theta_hat);
    let lie_hat = lie_derivatives(&at_hat, &out, x)?;
    if !f.iter().chain(g.iter()).all(|v| v.is_finite()) {
        return Err(ControlError::NonFinite { what: "f(x), g(x)" }.into());
    }
    Ok(ModelReport {
        M2: rows(&rm.m2),
        C2: rows(&rm.c2),
        B2: rows(&rm.b2),
        f_x: vector(&f),
        g_x: rows(&g),
        h: vector(&lie.h),
        Lf_h: vector(&lie.lie_f_h),
        Lf2_h: vector(&lie.lie_f2_h),
        D: rows(&lie.decoupling),
        det_D: lie.decoupling.determinant(),
        Lf2_h_hat: vector(&lie_hat.lie_f2_h),
        D_hat: rows(&lie_hat.decoupling),
        det_D_hat: lie_hat.decoupling.determinant(),
    })
}

/// The control quantities of issue 3 at time `t` against a reference, gains of spec S-6.
#[derive(Debug, Clone, Serialize)]
#[expect(non_snake_case, reason = "keys are the reference file's symbols")]
pub struct ControlReport {
    /// `e = y − y_r`.
    pub e: Vec<f64>,
    /// `ė = ẏ − ẏ_r`.
    pub e_dot: Vec<f64>,
    /// `η` (eq. 20).
    pub eta: Vec<f64>,
    /// `ε = ė + α e` (eq. 22).
    pub eps: Vec<f64>,
    /// `u_cmd = D̂⁻¹ (η − L_f²ĥ)` (eq. 14).
    pub ua_cmd: Vec<f64>,
    /// `clip(u_cmd, ±24)`.
    pub ua_sat: Vec<f64>,
    /// `W(x, u_sat)` (eq. 19).
    pub W_at_ua_sat: Vec<Vec<f64>>,
    /// `W(x, u_cmd)`.
    pub W_at_ua_cmd: Vec<Vec<f64>>,
    /// `θ̂̇` with `σ = 0`.
    pub theta_hat_dot_sigma0: Vec<f64>,
    /// `θ̂̇` with `σ = 0.1`.
    pub theta_hat_dot_sigma: Vec<f64>,
    /// `u_cmd` with `θ̂ = θ`.
    pub ua_cmd_with_exact_theta: Vec<f64>,
    /// `u_cmd` of the P5 variant (`θ̂₁…θ̂₅`, `θ₆` known).
    pub ua_cmd_variant_P5_theta6_known: Vec<f64>,
}

/// Evaluates the control quantities (eqs. 13–22) at `x`, time `t`, estimate `theta_hat`.
///
/// Everything goes through the generic machinery: `D̂`, `L_f²ĥ` from the Lie-derivative
/// engine on the θ-parametrized model, `W` from the AD regressor.
pub fn control_report<R: pfaff_control::Reference<2>>(
    wmr: &Wmr,
    output: &LookAhead,
    x: &Vector5<f64>,
    theta_hat: &Vector6<f64>,
    t: f64,
    reference: &R,
) -> Result<ControlReport, crate::Error> {
    use pfaff_control::{AdaptationError, AdaptiveController, SparseAdRegressor};
    use pfaff_model::Regressor;
    use pfaff_robots::wmr::WmrThetaP5;
    if !t.is_finite() {
        return Err(crate::Error::InvalidArgument {
            what: "t".into(),
            reason: format!("{t} is not finite"),
        });
    }
    let p = wmr.params();
    let model = WmrTheta::new(p);
    let reg = SparseAdRegressor::<_, _, 3>::new(&model, output);
    let make = |sigma: f64, th: Vector6<f64>| {
        let cfg = crate::paper::controller_config(sigma, AdaptationError::Paper, false)?;
        AdaptiveController::<_, _, _, 3, 2, 6, 5>::new(&model, output, reg, cfg, th)
    };
    let s0 = make(0.0, *theta_hat)?.evaluate(t, x, reference)?;
    let s1 = make(crate::paper::SIGMA, *theta_hat)?.evaluate(t, x, reference)?;
    let exact = make(0.0, p.theta())?.evaluate(t, x, reference)?;
    let p5 = WmrThetaP5::new(p);
    let reg5 = pfaff_robots::wmr::WmrRegressorP5::new(p, output);
    let cfg5 = pfaff_control::ControllerConfig {
        law: pfaff_control::AdaptiveLaw::diagonal(
            SVector::<f64, 5>::from_column_slice(&crate::paper::GAMMA_DIAG[..5]),
            pfaff_control::Modification::None,
        )?,
        gains: pfaff_control::TrackingGains::paper(),
        u_max: Some(Vector2::repeat(crate::paper::U_MAX)),
        error: AdaptationError::Paper,
        max_condition: crate::paper::MAX_CONDITION,
    };
    let th5 = theta_hat.fixed_rows::<5>(0).into_owned();
    let s5 = AdaptiveController::<_, _, _, 3, 2, 5, 5>::new(&p5, output, reg5, cfg5, th5)?
        .evaluate(t, x, reference)?;
    Ok(ControlReport {
        e: vector(&s0.e),
        e_dot: vector(&s0.e_dot),
        eta: vector(&s0.eta),
        eps: vector(&s0.eps),
        ua_cmd: vector(&s0.ua_cmd),
        ua_sat: vector(&s0.ua_sat),
        W_at_ua_sat: rows(&s0.w),
        W_at_ua_cmd: rows(&reg.regressor(x, &s0.ua_cmd)),
        theta_hat_dot_sigma0: vector(&s0.theta_hat_dot),
        theta_hat_dot_sigma: vector(&s1.theta_hat_dot),
        ua_cmd_with_exact_theta: vector(&exact.ua_cmd),
        ua_cmd_variant_P5_theta6_known: vector(&s5.ua_cmd),
    })
}

/// The whole `pfaff eval` object: [`ModelReport`] and [`ControlReport`] keys side by side.
#[derive(Debug, Clone, Serialize)]
pub struct EvalReport {
    /// Model and Lie-derivative keys.
    #[serde(flatten)]
    pub model: ModelReport,
    /// Control keys.
    #[serde(flatten)]
    pub control: ControlReport,
}

/// One value of an [`EvalReport`]: a scalar, a vector or a matrix (rows).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Field<'a> {
    /// A number (`det_D`, `det_D_hat`).
    Scalar(f64),
    /// A vector.
    Vector(&'a [f64]),
    /// A matrix as its rows.
    Matrix(&'a [Vec<f64>]),
}

impl EvalReport {
    /// Every key with its value, in the order `pfaff eval` prints them (the keys of
    /// `wmr_reference.json`), for callers that want typed values rather than JSON (the Python
    /// module).
    pub fn fields(&self) -> Vec<(&'static str, Field<'_>)> {
        use Field::{Matrix as M, Scalar as S, Vector as V};
        let (m, c) = (&self.model, &self.control);
        vec![
            ("M2", M(&m.M2)),
            ("C2", M(&m.C2)),
            ("B2", M(&m.B2)),
            ("f_x", V(&m.f_x)),
            ("g_x", M(&m.g_x)),
            ("h", V(&m.h)),
            ("Lf_h", V(&m.Lf_h)),
            ("Lf2_h", V(&m.Lf2_h)),
            ("D", M(&m.D)),
            ("det_D", S(m.det_D)),
            ("Lf2_h_hat", V(&m.Lf2_h_hat)),
            ("D_hat", M(&m.D_hat)),
            ("det_D_hat", S(m.det_D_hat)),
            ("e", V(&c.e)),
            ("e_dot", V(&c.e_dot)),
            ("eta", V(&c.eta)),
            ("eps", V(&c.eps)),
            ("ua_cmd", V(&c.ua_cmd)),
            ("ua_sat", V(&c.ua_sat)),
            ("W_at_ua_sat", M(&c.W_at_ua_sat)),
            ("W_at_ua_cmd", M(&c.W_at_ua_cmd)),
            ("theta_hat_dot_sigma0", V(&c.theta_hat_dot_sigma0)),
            ("theta_hat_dot_sigma", V(&c.theta_hat_dot_sigma)),
            ("ua_cmd_with_exact_theta", V(&c.ua_cmd_with_exact_theta)),
            (
                "ua_cmd_variant_P5_theta6_known",
                V(&c.ua_cmd_variant_P5_theta6_known),
            ),
        ]
    }
}

/// Everything `pfaff eval` prints, for the WMR `wmr` at the state `x = [x₀, y₀, φ, v, ω]`, the
/// estimate `theta_hat` (default `θ̂(0)` of spec S-6), time `t` and the reference `reference`
/// (eq. 51), with the look-ahead output `output` (eq. 49; the paper's is
/// [`LookAhead::PAPER`]). The one function behind the CLI and the Python module.
pub fn eval_wmr(
    wmr: &Wmr,
    output: &LookAhead,
    x: &Vector5<f64>,
    theta_hat: Option<&Vector6<f64>>,
    t: f64,
    reference: &Lissajous,
) -> Result<EvalReport, crate::Error> {
    pfaff_control::check_finite("state", x)?;
    let theta_hat = theta_hat
        .copied()
        .unwrap_or_else(|| crate::paper::theta_hat0(wmr.params()));
    Ok(EvalReport {
        model: model_report(wmr, output, x, &theta_hat)?,
        control: control_report(wmr, output, x, &theta_hat, t, reference)?,
    })
}

impl EvalReport {
    /// The report as an [`Evaluation`] (the same keys, in order).
    pub fn evaluation(&self) -> Evaluation {
        Evaluation {
            fields: self
                .fields()
                .into_iter()
                .map(|(k, f)| {
                    let v = match f {
                        Field::Scalar(v) => EvalValue::Scalar(v),
                        Field::Vector(v) => EvalValue::Vector(v.to_vec()),
                        Field::Matrix(m) => EvalValue::Matrix(m.to_vec()),
                    };
                    (k.to_owned(), v)
                })
                .collect(),
        }
    }
}

/// One value of an [`Evaluation`].
#[derive(Debug, Clone, PartialEq)]
pub enum EvalValue {
    /// A number.
    Scalar(f64),
    /// A vector.
    Vector(Vec<f64>),
    /// A matrix as its rows.
    Matrix(Vec<Vec<f64>>),
    /// A text (the robot's name).
    Text(String),
    /// Names (of states, inputs, outputs).
    Names(Vec<String>),
}

/// What `pfaff eval` prints for a robot: named values in order (JSON: an object with these
/// keys, matrices as arrays of rows).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Evaluation {
    /// The keys and values, in order.
    pub fields: Vec<(String, EvalValue)>,
}

impl Evaluation {
    /// The value of `key`.
    pub fn get(&self, key: &str) -> Option<&EvalValue> {
        self.fields.iter().find(|(k, _)| k == key).map(|(_, v)| v)
    }

    pub(crate) fn push(&mut self, key: &str, v: EvalValue) {
        self.fields.push((key.to_owned(), v));
    }
}

impl Serialize for Evaluation {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(self.fields.len()))?;
        for (k, v) in &self.fields {
            match v {
                EvalValue::Scalar(x) => m.serialize_entry(k, x)?,
                EvalValue::Vector(x) => m.serialize_entry(k, x)?,
                EvalValue::Matrix(x) => m.serialize_entry(k, x)?,
                EvalValue::Text(x) => m.serialize_entry(k, x)?,
                EvalValue::Names(x) => m.serialize_entry(k, x)?,
            }
        }
        m.end()
    }
}

/// The options of `pfaff eval` beyond the state: the paper WMR's `θ̂`, time and reference.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct EvalRequest {
    /// `θ̂` (the paper's WMR: 6 entries; default `θ̂(0)` of spec S-6).
    pub theta_hat: Option<Vec<f64>>,
    /// Time `t` at which the reference is evaluated, s (default 0).
    pub t: Option<f64>,
    /// The reference (eq. 51; default the text's).
    pub reference: Option<Lissajous>,
}

impl EvalRequest {
    /// Refuses the options only the paper's WMR reads, naming them, for `robot`.
    pub fn refuse_wmr_options(&self, robot: &str) -> Result<(), crate::Error> {
        let refuse = |flag: &str| crate::Error::InvalidArgument {
            what: flag.into(),
            reason: format!(
                "not used by robot {robot} (its evaluation has no θ-parametrized model or reference)"
            ),
        };
        if self.theta_hat.is_some() {
            return Err(refuse("theta_hat"));
        }
        if self.t.is_some() {
            return Err(refuse("t"));
        }
        if self.reference.is_some() {
            return Err(refuse("reference"));
        }
        Ok(())
    }
}

/// The largest condition estimate of `D` an evaluation accepts (the controller's default
/// limit, one rule for every robot): beyond it the state is singular and `L_f²h`, `D⁻¹` are
/// meaningless.
pub use pfaff_control::MAX_CONDITION;

/// `pfaff eval` for any robot made of a [`PfaffianSystem`], an [`Actuator`] and an output
/// `h(q)`: `robot`, `state_names`, `input_names`, `output_names`, `look_ahead` (when given),
/// `h` (eq. 9), `Lf_h`, `Lf2_h` (eq. 11), `D` (eq. 12), `det_D`, `M2`, `C2`, `B2` (eq. 7),
/// `G2` (the reduced known forces), `f_x`, `g_x` (eq. 8), by the general engine on the
/// reduction (eqs. 5–8). A state of the wrong length or not finite, and a singular state
/// (`D`'s condition estimate above [`MAX_CONDITION`]), are typed errors.
pub fn eval_reduced<Sys, Act, H, const N: usize, const M: usize, const K: usize, const NX: usize>(
    robot: &str,
    system: &Sys,
    actuator: &Act,
    output: &H,
    names: &crate::runner::Names,
    look_ahead: Option<f64>,
    state: &[f64],
) -> Result<Evaluation, crate::Error>
where
    Sys: PfaffianSystem<N, M, K>,
    Act: Actuator<K>,
    H: OutputMap<N, K>,
{
    if state.len() != NX {
        return Err(crate::Error::InvalidArgument {
            what: "state".into(),
            reason: format!(
                "has {} entries, {robot} has {NX} ({})",
                state.len(),
                names.state.join(",")
            ),
        });
    }
    let x = SVector::<f64, NX>::from_column_slice(state);
    pfaff_control::check_finite("state x", &x)?;
    let reduced = Reduced::new(system, actuator);
    let (q, v) = pfaff_model::split_state::<f64, N, K, NX>(&x);
    let rm = reduced_matrices(system, actuator, &q, &v);
    let lie = lie_derivatives(&reduced, &OnConfiguration::<_, N>(output), &x)?;
    let f: SVector<f64, NX> = reduced.drift(&x);
    let g = ControlAffine::<NX, K>::input_fields(&reduced, &x);
    if !f.iter().chain(g.iter()).all(|v| v.is_finite()) {
        return Err(ControlError::NonFinite { what: "f(x), g(x)" }.into());
    }
    invert_decoupling(&lie.decoupling, "D", MAX_CONDITION)?;
    let mut e = Evaluation::default();
    e.push("robot", EvalValue::Text(robot.into()));
    e.push("state_names", EvalValue::Names(names.state.clone()));
    e.push("input_names", EvalValue::Names(names.input.clone()));
    e.push("output_names", EvalValue::Names(names.output.clone()));
    if let Some(l) = look_ahead {
        e.push("look_ahead", EvalValue::Scalar(l));
    }
    e.push("h", EvalValue::Vector(vector(&lie.h)));
    e.push("Lf_h", EvalValue::Vector(vector(&lie.lie_f_h)));
    e.push("Lf2_h", EvalValue::Vector(vector(&lie.lie_f2_h)));
    e.push("D", EvalValue::Matrix(rows(&lie.decoupling)));
    e.push(
        "det_D",
        EvalValue::Scalar(
            nalgebra::DMatrix::from_column_slice(K, K, lie.decoupling.as_slice()).determinant(),
        ),
    );
    e.push("M2", EvalValue::Matrix(rows(&rm.m2)));
    e.push("C2", EvalValue::Matrix(rows(&rm.c2)));
    e.push("B2", EvalValue::Matrix(rows(&rm.b2)));
    e.push("G2", EvalValue::Vector(vector(&rm.g2)));
    e.push("f_x", EvalValue::Vector(vector(&f)));
    e.push("g_x", EvalValue::Matrix(rows(&g)));
    Ok(e)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_are_the_json_keys_in_order() {
        let x = Vector5::new(2.5, 6.0, -0.5, 0.1, 0.0);
        let r = eval_wmr(
            &Wmr::paper(),
            &LookAhead::PAPER,
            &x,
            None,
            0.0,
            &Lissajous::TEXT,
        )
        .unwrap();
        let json = serde_json::to_value(&r).unwrap();
        let keys: Vec<&str> = json
            .as_object()
            .unwrap()
            .keys()
            .map(String::as_str)
            .collect();
        let names: Vec<&str> = r.fields().iter().map(|(k, _)| *k).collect();
        let mut sorted = names.clone();
        sorted.sort_unstable();
        let mut json_sorted = keys.clone();
        json_sorted.sort_unstable();
        assert_eq!(sorted, json_sorted);
        for (k, f) in r.fields() {
            let want = &json[k];
            match f {
                Field::Scalar(v) => assert_eq!(want.as_f64().unwrap(), v, "{k}"),
                Field::Vector(v) => assert_eq!(want, &serde_json::json!(v), "{k}"),
                Field::Matrix(v) => assert_eq!(want, &serde_json::json!(v), "{k}"),
            }
        }
        let bad = Vector5::new(f64::NAN, 6.0, -0.5, 0.1, 0.0);
        let msg = eval_wmr(
            &Wmr::paper(),
            &LookAhead::PAPER,
            &bad,
            None,
            0.0,
            &Lissajous::TEXT,
        )
        .unwrap_err()
        .to_string();
        assert!(msg.contains("state"), "{msg}");
    }
}
