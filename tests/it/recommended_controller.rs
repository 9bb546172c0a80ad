//! Issue 11, part 5: the `recommended` controller holds over 600 s with noise on both set-ups,
//! while `afl` and `robust-afl` stay exactly the paper's laws (eq. 13 with σ = 0 and σ = 0.1).

use std::process::Command;

use nalgebra::{Vector6, vector};
use pfaff::paper;
use pfaff::scenario::{ControllerKind, PerEntry, Scenario, ScenarioError};
use pfaff_control::{AdaptationError, ControllerConfig, Modification};

use crate::common::{robot, scenario, scenario_from_toml};

/// The controller settings of a paper-wmr scenario for `kind`.
fn controller_config(
    s: &Scenario,
    kind: ControllerKind,
) -> Result<ControllerConfig<2, 6>, ScenarioError> {
    Ok(s.resolve::<2, 6, 5>(kind, &theta_by_hand())?.config)
}

/// The requirement of issue 11: rms ‖e‖ over the last 40 s of a 600-s run.
const LIMIT: f64 = 0.10;

/// θ of eq. (50) for the robot of eq. (52), by hand: m = m_C + 2 m_w = 38 kg,
/// I = I_C + m_C d² + 2 m_w b² + 2 I_m = 15.625 + 3.24 + 1.125 + 0.005 = 19.995 kg m².
fn theta_by_hand() -> Vector6<f64> {
    let (m, i, r, b, mcd) = (38.0, 19.995, 0.15, 0.75, 36.0 * 0.3);
    vector![
        1.0 / (m * r),
        mcd / m,
        b / (i * r),
        1.0 / (m * r * r),
        b * b / (i * r * r),
        mcd / i
    ]
}

/// 600 s with friction, disturbance and noise on both set-ups: seed 1 and the worst seed of
/// the 1000-seed sweep in docs/paper-results.md (578 on paper-text, 507 on paper-figure).
#[test]
fn recommended_holds_600_s_with_noise_on_both_setups() {
    let wmr = robot("paper-wmr");
    for (base, seeds) in [
        (scenario("paper-wmr", "paper-text"), [1, 578]),
        (scenario("paper-wmr", "paper-figure"), [1, 507]),
    ] {
        for seed in seeds {
            let mut s = Scenario {
                t_end: 600.0,
                ..base.clone()
            };
            s.noise.seed = seed;
            assert!(s.noise.enabled);
            let r = wmr.simulate(&s, ControllerKind::Recommended).unwrap();
            let m = &r.summary;
            eprintln!(
                "{} seed {seed}: rms_e_last40 = {:.4} m, |theta_hat| = {:.3}, saturated {:.1} %",
                s.name,
                m.rms_e_last40,
                m.theta_hat_norm_final,
                100.0 * m.saturation_fraction
            );
            assert!(!m.diverged, "{} seed {seed}: {:?}", s.name, r.failure);
            assert_eq!(r.len(), 30001);
            assert!(
                m.rms_e_last40 <= LIMIT,
                "{} seed {seed}: rms_e_last40 = {} m > {LIMIT} m",
                s.name,
                m.rms_e_last40
            );
            // The floors hold: θ̂₁, θ̂₃, θ̂₄, θ̂₅ never below 0.01.
            for i in [0, 2, 3, 4] {
                let th = r.column(&format!("theta_hat{}", i + 1)).unwrap();
                let low = th.iter().copied().fold(f64::INFINITY, f64::min);
                assert!(
                    low >= 0.01,
                    "{} seed {seed}: min theta_hat{} = {low}",
                    s.name,
                    i + 1
                );
            }
        }
    }
}

/// `afl` and `robust-afl` build exactly the configuration of the paper's laws (σ = 0: no
/// modification; σ = 0.1: `Σ = σ I` centred at 0) with the S-7.1 floors on θ̂₁, θ̂₃ only;
/// `recommended` differs from `robust-afl` only in the centre of the leakage (θ̂(0)) and the
/// two extra floors.
#[test]
fn afl_and_robust_afl_stay_the_papers_laws() {
    let s = scenario("paper-wmr", "paper-text");
    let afl = controller_config(&s, ControllerKind::Afl).unwrap();
    let robust = controller_config(&s, ControllerKind::RobustAfl).unwrap();
    let rec = controller_config(&s, ControllerKind::Recommended).unwrap();
    let sat = AdaptationError::SaturationAware;
    assert_eq!(afl, paper::controller_config(0.0, sat, true).unwrap());
    assert_eq!(robust, paper::controller_config(0.1, sat, true).unwrap());
    assert_eq!(*afl.law.modification(), Modification::None);
    assert_eq!(
        *robust.law.modification(),
        Modification::Sigma(Vector6::repeat(0.1))
    );
    let inf = f64::INFINITY;
    let floors13 = vector![0.01, -inf, 0.01, -inf, -inf, -inf];
    for c in [&afl, &robust] {
        assert_eq!(*c.law.projection().unwrap().lower(), floors13);
    }
    // recommended: θ₀ = [0.1, 0.05, 0.3, 2, 2, 0.05] ∘ θ (spec S-6), σ = 0.1.
    let Modification::LeakageToPrior { sigma, prior } = *rec.law.modification() else {
        panic!("recommended: {:?}", rec.law.modification());
    };
    assert_eq!(sigma, Vector6::repeat(0.1));
    let want = theta_by_hand().component_mul(&vector![0.1, 0.05, 0.3, 2.0, 2.0, 0.05]);
    assert!((prior - want).amax() <= 1e-12, "{prior} vs {want}");
    assert_eq!(
        *rec.law.projection().unwrap().lower(),
        vector![0.01, -inf, 0.01, 0.01, 0.01, -inf]
    );
    assert_eq!(
        (rec.gains, rec.u_max, rec.error, rec.law.gamma()),
        (robust.gains, robust.u_max, robust.error, robust.law.gamma())
    );
}

/// The paper's two laws over 140 s still give the values recorded in docs/paper-results.md
/// ("Results with the safeguards", seed 1) before the `recommended` controller was added.
#[test]
fn afl_and_robust_afl_reproduce_the_recorded_140_s_table() {
    // (scenario, controller, rms e₁, rms e₂, max e₁, max e₂, rms ‖e‖ last 40 s, ‖θ̂‖)
    let table = [
        (
            "paper-text",
            ControllerKind::Afl,
            [0.1776, 0.0908, 0.8686, 0.9690, 0.0589, 3.357],
        ),
        (
            "paper-text",
            ControllerKind::RobustAfl,
            [0.0734, 0.0407, 0.2284, 0.1311, 0.0607, 3.445],
        ),
        (
            "paper-figure",
            ControllerKind::Afl,
            [0.0506, 0.0304, 0.1246, 0.0995, 0.0461, 2.383],
        ),
        (
            "paper-figure",
            ControllerKind::RobustAfl,
            [0.0468, 0.0283, 0.1119, 0.0881, 0.0410, 1.237],
        ),
    ];
    let wmr = robot("paper-wmr");
    for (name, kind, want) in table {
        let s = scenario("paper-wmr", name);
        let m = wmr.simulate(&s, kind).unwrap().summary;
        let got = [
            m.rms_e[0],
            m.rms_e[1],
            m.max_e[0],
            m.max_e[1],
            m.rms_e_last40,
            m.theta_hat_norm_final,
        ];
        for (i, (g, w)) in got.iter().zip(want).enumerate() {
            // The table prints 4 decimals (3 for ‖θ̂‖, whose paper-figure/afl entry 2.383 is
            // 2.3825 rounded up once more than it should be: allow one unit in the last place).
            let tol = if i == 5 { 1e-3 } else { 5e-5 };
            assert!(
                (g - w).abs() <= tol,
                "{} {kind:?} [{i}]: {g} vs {w}",
                s.name
            );
        }
    }
}

#[test]
fn recommended_scenario_keys_are_read_validated_and_named() {
    let (_, s) = scenario_from_toml(
        "[controller]\nprior_sigma = 0.05\nrecommended_theta_min = [0.01, -inf, 0.01, 0.02, 0.03, -inf]\n",
    )
    .unwrap();
    let c = controller_config(&s, ControllerKind::Recommended).unwrap();
    let Modification::LeakageToPrior { sigma, .. } = *c.law.modification() else {
        panic!("{:?}", c.law.modification());
    };
    assert_eq!(sigma, Vector6::repeat(0.05));
    let lower = *c.law.projection().unwrap().lower();
    assert_eq!((lower[3], lower[4]), (0.02, 0.03));
    // robust-afl does not read them.
    assert_eq!(
        controller_config(&s, ControllerKind::RobustAfl).unwrap(),
        paper::controller_config(0.1, AdaptationError::SaturationAware, true).unwrap()
    );
    // --no-projection turns off every floor of recommended too.
    let mut free = s.clone();
    free.controller.projection = false;
    let c = controller_config(&free, ControllerKind::Recommended).unwrap();
    assert!(c.law.projection().is_none());
    for (text, field) in [
        (
            "[controller]\nprior_sigma = -0.1\n",
            "controller.prior_sigma",
        ),
        (
            "[controller]\nrecommended_theta_min = [0.0, nan, 0.0, 0.0, 0.0, 0.0]\n",
            "controller.recommended_theta_min[1]",
        ),
    ] {
        match scenario_from_toml(text) {
            Err(pfaff::Error::Scenario(ScenarioError::Invalid { field: f, .. })) => {
                assert_eq!(f, field)
            }
            Err(other) => panic!("{text:?}: {other}"),
            Ok(_) => panic!("{text:?} accepted"),
        }
    }
    let err = scenario_from_toml("[controller]\nprior_sigmaa = 0.1\n")
        .err()
        .unwrap()
        .to_string();
    assert!(
        err.contains("prior_sigmaa") && err.contains("test.toml:2"),
        "{err}"
    );
    // An array of the wrong length for the six parameters is refused by name.
    let (_, s) =
        scenario_from_toml("[controller]\nrecommended_theta_min = [0.01, 0.01]\n").unwrap();
    let err = controller_config(&s, ControllerKind::Recommended).unwrap_err();
    assert!(
        err.to_string().contains("controller.recommended_theta_min")
            && err.to_string().contains("2 entries"),
        "{err}"
    );
    // A θ̂(0) below a floor is refused by name, not silently projected.
    let mut low = scenario("paper-wmr", "paper-text");
    let mut f = vec![0.1, 0.05, 0.3, 2.0, 2.0, 0.05];
    f[3] = 1e-3;
    low.controller.theta_hat0_factors = Some(PerEntry::Each(f));
    let err = robot("paper-wmr")
        .simulate(&low, ControllerKind::Recommended)
        .unwrap_err();
    assert!(err.to_string().contains("theta_hat0"), "{err}");
}

#[test]
fn cli_sweep_and_simulate_accept_recommended() {
    let dir = std::env::temp_dir().join(format!("pfaff-test-{}-rec", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let st = Command::new(env!("CARGO_BIN_EXE_pfaff"))
        .args([
            "sweep",
            "--scenario",
            "paper-figure",
            "--controller",
            "recommended",
            "--t-end",
            "25",
            "--seed-start",
            "1",
            "--seed-count",
            "2",
            "--out",
            dir.join("sweep").to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&st.stdout);
    assert!(
        st.status.success() && out.contains("paper-figure / recommended: 2 seeds"),
        "{out}{}",
        String::from_utf8_lossy(&st.stderr)
    );
    assert!(dir.join("sweep/seeds_1_2.csv").exists());
    // Every robot has the recommended law (leakage to its θ̂(0)): the mobile manipulator too.
    let st = Command::new(env!("CARGO_BIN_EXE_pfaff"))
        .args([
            "simulate",
            "--robot",
            "mobile-manipulator",
            "--controller",
            "recommended",
            "--t-end",
            "1",
            "--out",
            dir.join("mm").to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&st.stdout);
    assert!(
        st.status.success() && out.contains("mobile-manipulator / recommended"),
        "{out}{}",
        String::from_utf8_lossy(&st.stderr)
    );
    let _ = std::fs::remove_dir_all(dir);
}
