//! The benchmark report (issue 6): every speed goal measured in one run as ratios.
//!
//! `cargo run --release --example bench_report [-- --json] [-- --quick]`
//!
//! Prints a table (ns per call, ratios); the last two lines are
//! `ratio_control_step_generated_over_closed=<x.xx>` (the generated step of
//! `pfaff::generated`) and `ratio_control_step_ad_over_closed=<x.xx>`. With `--json` the last line is one JSON object
//! instead (read by bench/peers/run_all.py). The control step timed is the spec's case C state
//! (`C_near_reference_unsaturated`), σ = 0.1, like the peers.

use std::hint::black_box;

use nalgebra::{SVector, Vector5, Vector6};
use pfaff::bench::{ns_per_call, paired, wmr_timing_case};
use pfaff::control::{
    AdaptationError, AdaptiveController, Lissajous, Reference, SparseAdRegressor,
    lie_derivatives_generic, lie_derivatives_mechanical,
};
use pfaff::generated::GeneratedWmrController;
use pfaff::model::{AtTheta, ControlAffine, DirectTorque, OnConfiguration, join_state};
use pfaff::registry::{Registry, RobotTable};
use pfaff::robots::mobile_manipulator::{
    BaseAndJoints, InputGainRegressor, MobileManipulator4, MobileManipulatorOptions,
};
use pfaff::robots::wmr::closed_form::ClosedForm;
use pfaff::robots::wmr::{LookAhead, WmrParams, WmrRegressor, WmrTheta};
use pfaff::scenario::ControllerKind;

/// The mobile manipulator's Lie derivatives as generated code (regenerated and checked by
/// tests/export.rs). Release builds only: in the dev profile's full debug info LLVM's DWARF
/// writer overflows rustc's stack on its ~7700 nested `let` scopes (seen in CI), and the
/// report is meant to run with `--release`.
#[cfg(not(debug_assertions))]
#[expect(
    unreachable_pub,
    reason = "the generated function is pub for the crate it goes into"
)]
mod mm_lie_gen {
    include!("generated/mm_lie.rs");
}

#[path = "support/growth.rs"]
mod growth;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    // `--growth-plots DIR`: also draw the growth figure (DIR/growth_cost_vs_size.{png,svg}).
    let growth_plots = args
        .iter()
        .position(|a| a == "--growth-plots")
        .map(|i| {
            args.get(i + 1)
                .cloned()
                .ok_or("--growth-plots needs a directory")
        })
        .transpose()?;
    let json = args.iter().any(|a| a == "--json");
    let quick = args.iter().any(|a| a == "--quick");
    let (pairs, ms) = if quick { (5, 10.0) } else { (15, 40.0) };

    let p = WmrParams::PAPER;
    let out = LookAhead::PAPER;
    let model = WmrTheta::new(&p);
    let closed = ClosedForm {
        k1: p.k1,
        k2: p.k2,
        l: out.l,
    };
    let theta = p.theta();
    // Case C of the spec's reference file.
    let (x, t, th_hat) = wmr_timing_case();

    // Model evaluation f, g.
    let sys = AtTheta::<_, 3, 6>::new(&model, theta);
    let (fg_ad, fg_cf, fg_ratio) = paired(
        || {
            let f: Vector5<f64> = sys.drift(black_box(&x));
            let g = ControlAffine::<5, 2>::input_fields(&sys, black_box(&x));
            black_box((f, g));
        },
        || {
            black_box((
                closed.drift(black_box(&theta), black_box(&x)),
                closed.input_fields(black_box(&theta)),
            ));
        },
        pairs,
        ms,
    );
    // L_f h + L_f²h + D.
    let o = OnConfiguration(&out);
    let (lie_ad, lie_cf, lie_ratio) = paired(
        || {
            let s = AtTheta::<_, 3, 6>::new(&model, *black_box(&theta));
            black_box(lie_derivatives_generic(&s, &o, black_box(&x)));
        },
        || {
            black_box(closed.lie(black_box(&theta), black_box(&x)));
        },
        pairs,
        ms,
    );
    let (lie_mech, _, lie_mech_ratio) = paired(
        || {
            let q = x.fixed_rows::<3>(0).into_owned();
            let v = x.fixed_rows::<2>(3).into_owned();
            black_box(lie_derivatives_mechanical::<f64, _, _, 3, 2, 6, 2>(
                &model,
                black_box(&theta),
                &out,
                &q,
                &v,
            ));
        },
        || {
            black_box(closed.lie(black_box(&theta), black_box(&x)));
        },
        pairs,
        ms,
    );
    // The full control step (measurement → ua, W, θ̂ update).
    let cfg = pfaff::paper::controller_config(0.1, AdaptationError::Paper, true)?;
    let mut ctl = AdaptiveController::<_, _, _, 3, 2, 6, 5>::new(
        &model,
        &out,
        SparseAdRegressor::<_, _, 3>::new(&model, &out),
        cfg,
        th_hat,
    )?;
    let mut ctl_hw = AdaptiveController::<_, _, _, 3, 2, 6, 5>::new(
        &model,
        &out,
        WmrRegressor::new(&p, &out),
        cfg,
        th_hat,
    )?;
    let settings = pfaff::paper::closed_form_settings(pfaff::paper::SIGMA, 0.02);
    let reference = Lissajous::TEXT;
    // The closed-form step, carrying its θ̂ from call to call like the controllers do. The
    // whole result is observed (`black_box`), as each controller's step is: otherwise the
    // optimizer may drop closed-form work whose result is unused.
    let closed_step = |th_cf: &mut Vector6<f64>| {
        let r = reference.sample(black_box(t));
        *th_cf = black_box(closed.control_step(
            black_box(&x),
            &[r.y, r.y_dot, r.y_ddot],
            th_cf,
            &settings,
        ))
        .theta_hat_next;
    };
    let mut th_cf = th_hat;
    let (step_ad, step_cf, step_ratio) = paired(
        || {
            let s = ctl.step(black_box(t), black_box(&x), &reference, 0.02);
            black_box(&s);
        },
        || closed_step(&mut th_cf),
        pairs,
        ms,
    );
    let (step_hw, _, step_hw_ratio) = paired(
        || {
            black_box(&ctl_hw.step(black_box(t), black_box(&x), &reference, 0.02));
        },
        || closed_step(&mut th_cf),
        pairs,
        ms,
    );
    // The generated step (src/generated/wmr_control_step.rs), the same settings as the AD step
    // and the closed form (σ = 0.1, ε = ė + α e, projection), through its controller's checks;
    // and the saturation-aware variant, which also runs the ζ filter (more work than the
    // closed form does).
    let mut ctl_gen = GeneratedWmrController::new(AdaptationError::Paper, th_hat)?;
    let mut ctl_gen_sat = GeneratedWmrController::new(AdaptationError::SaturationAware, th_hat)?;
    let (step_gen, _, step_gen_ratio) = paired(
        || {
            let s = ctl_gen.step(black_box(t), black_box(&x), &reference, 0.02);
            black_box(&s);
        },
        || closed_step(&mut th_cf),
        pairs,
        ms,
    );
    let (step_gen_sat, _, step_gen_sat_ratio) = paired(
        || {
            black_box(&ctl_gen_sat.step(black_box(t), black_box(&x), &reference, 0.02));
        },
        || closed_step(&mut th_cf),
        pairs,
        ms,
    );
    // One 140-s paper run (7000 Euler steps, noise, friction, saturation), no file output.
    let registry = Registry::builtin();
    let paper = registry.build("paper-wmr", &RobotTable::new())?;
    let scenario = paper.scenario(Some("paper-text"))?;
    let run_ns = ns_per_call(
        || {
            black_box(
                paper
                    .simulate(black_box(&scenario), ControllerKind::RobustAfl)
                    .map(|r| r.summary.rms_e_last40)
                    .ok(),
            );
        },
        pairs.min(9),
        ms * 5.0,
    );
    let steps = (scenario.t_end / scenario.dt).round();
    // Growth: cost against size (N-trailer chain, arm chain on a mobile base, differential
    // drive with k castors). The fit first recovers an exact power law `3 n²`, so a wrong fit
    // cannot print a plausible exponent.
    let (p_exact, c_exact) =
        growth::Family::fit(&[(2, 12.0), (5, 75.0), (11, 363.0), (30, 2700.0)]);
    if (p_exact - 2.0).abs() > 1e-12 || (c_exact - 3f64.ln()).abs() > 1e-12 {
        return Err(
            format!("growth fit of 3 n^2 gave slope {p_exact}, intercept {c_exact}").into(),
        );
    }
    let families = [
        growth::trailers(pairs.min(7), ms),
        growth::arm_chain(pairs.min(7), ms),
        growth::castors(pairs.min(7), ms)?,
    ];

    // The mobile manipulator (TurtleBot3 Waffle Pi + OpenMANIPULATOR-X, N = 7, K = 6):
    // L_f h + L_f^2 h + D by the mechanical engine, and the full control step.
    let mm = MobileManipulator4::from_urdf_str(
        pfaff::registry::TURTLEBOT3_MANIPULATION_URDF,
        &MobileManipulatorOptions::default(),
    )?;
    let mm_out = BaseAndJoints::default();
    let mq = SVector::<f64, 7>::from_column_slice(&[0.5, -0.3, 0.4, 0.2, -0.4, 0.3, 0.5]);
    let mv = SVector::<f64, 6>::from_column_slice(&[0.15, 0.2, 0.1, -0.2, 0.15, 0.05]);
    let mx: SVector<f64, 13> = join_state(&mq, &mv);
    let ones = SVector::<f64, 6>::from_element(1.0);
    let mm_lie_ad = || {
        black_box(lie_derivatives_mechanical::<f64, _, _, 7, 6, 6, 6>(
            &mm,
            black_box(&ones),
            &mm_out,
            black_box(&mq),
            black_box(&mv),
        ));
    };
    let mm_lie = ns_per_call(mm_lie_ad, pairs, ms);
    // The same quantities from the generated code (examples/generated/mm_lie.rs: the export
    // of `pfaff export --robot mobile-manipulator --what lie --format rust`, which also
    // computes f(x) and g(x)), beside the AD engine, in one paired measurement; the values
    // are compared first.
    #[cfg(not(debug_assertions))]
    let mm_gen: Option<(f64, f64, f64, f64)> = {
        let mxa: [f64; 13] = mx.as_slice().try_into()?;
        let mut gen_out = [0.0; 145];
        let gen_valid = mm_lie_gen::mobile_manipulator_lie(&mxa, &mut gen_out);
        let ad = lie_derivatives_mechanical::<f64, _, _, 7, 6, 6, 6>(&mm, &ones, &mm_out, &mq, &mv);
        let mut gen_diff = 0.0_f64;
        for i in 0..6 {
            let rel = |a: f64, b: f64| (a - b).abs() / b.abs().max(1.0);
            gen_diff = gen_diff.max(rel(gen_out[91 + i], ad.lie.h[i]));
            gen_diff = gen_diff.max(rel(gen_out[97 + i], ad.lie.lie_f_h[i]));
            gen_diff = gen_diff.max(rel(gen_out[103 + i], ad.lie.lie_f2_h[i]));
            for j in 0..6 {
                gen_diff = gen_diff.max(rel(gen_out[109 + 6 * i + j], ad.lie.decoupling[(i, j)]));
            }
        }
        if !gen_valid || gen_diff > 1e-9 {
            return Err(format!(
                "generated mobile-manipulator Lie derivatives: valid = {gen_valid}, max relative difference {gen_diff:e}"
            )
            .into());
        }
        let (g, a, r) = paired(
            || {
                let mut o = [0.0; 145];
                black_box(mm_lie_gen::mobile_manipulator_lie(black_box(&mxa), &mut o));
                black_box(&o);
            },
            mm_lie_ad,
            pairs,
            ms,
        );
        Some((g, a, r, gen_diff))
    };
    #[cfg(debug_assertions)]
    let mm_gen: Option<(f64, f64, f64, f64)> = None;
    // The same robot read as a wheeled URDF (docs/wheels.md: wheel angles kept, S by
    // elimination, C by Christoffel symbols of the tree's M; gripper locked as
    // MobileManipulator locks it), the same engine and quantities, at the same physical state,
    // paired with MobileManipulator's: the ratio of issue 19 (target <= 1.5).
    let wm_doc = pfaff::robots::urdf::UrdfDocument::parse(
        pfaff::registry::TURTLEBOT3_MANIPULATION_URDF,
        "turtlebot3_manipulation.urdf",
    )?;
    let wm = pfaff::robots::wheeled::WheeledModel::from_document(
        &wm_doc,
        &pfaff::robots::wheeled::WheelOptions {
            locked: mm.locked_joints().to_vec(),
            ..Default::default()
        },
    )?;
    let wm_sys = wm.sized::<9, 3, 6>()?;
    let wm_out =
        pfaff::robots::wheeled::WheeledOutput::<9, 6>::new(&wm_sys, wm.default_output(0.1)?)?;
    let wm_model = pfaff::control::UnknownInputGains::<_, _, 9, 3, 6>::new(&wm_sys, &DirectTorque);
    let (wq, wv) = {
        let qf_dot = mm.full_null_space(&mq) * mv;
        let qf = mm.full_configuration(&mq);
        let tree = mm.tree_model();
        let names = wm.coordinate_names().to_vec();
        let at = |x: &SVector<f64, 9>, n: &str| x[tree.coordinate_index(n).unwrap_or(0)];
        let ind = wm.independent().unwrap_or(&[]).to_vec();
        (
            SVector::<f64, 9>::from_fn(|i, _| at(&qf, &names[i])),
            SVector::<f64, 6>::from_fn(|i, _| at(&qf_dot, &names[ind[i]])),
        )
    };
    let (wm_ns, mm_ns2, wm_ratio) = paired(
        || {
            black_box(lie_derivatives_mechanical::<f64, _, _, 9, 6, 6, 6>(
                &wm_model,
                black_box(&ones),
                &wm_out,
                black_box(&wq),
                black_box(&wv),
            ));
        },
        mm_lie_ad,
        pairs,
        ms,
    );
    // The registry's mobile-manipulator scenario, resolved for the 4-joint arm.
    let mm_scenario = registry
        .build("mobile-manipulator", &RobotTable::new())?
        .scenario(None)?
        .resolve::<6, 6, 13>(ControllerKind::RobustAfl, &ones)?;
    let mut mm_ctl = AdaptiveController::<_, _, _, 7, 6, 6, 13>::new(
        &mm,
        &mm_out,
        InputGainRegressor {
            robot: &mm,
            output: &mm_out,
        },
        mm_scenario.config,
        ones,
    )?;
    let mm_ref = mm_scenario.reference;
    let mm_step = ns_per_call(
        || {
            black_box(&mm_ctl.step(black_box(3.0), black_box(&mx), &mm_ref, 0.01));
        },
        pairs,
        ms,
    );
    // The same controller with its Lie derivatives from generated code (GeneratedMmLie:
    // src/generated/mm_controller_lie.rs), paired with the AD one; one step's values first.
    let mm_ctl_ad = mm_ctl.clone();
    let mm_ctl_gen = mm_ctl_ad
        .clone()
        .with_lie_source(pfaff::generated::GeneratedMmLie::new(&mm, &mm_out)?);
    {
        let a = mm_ctl_ad.evaluate(3.0, &mx, &mm_ref)?;
        let g = mm_ctl_gen.evaluate(3.0, &mx, &mm_ref)?;
        let diff = (a.ua_cmd - g.ua_cmd).abs().max() / a.ua_cmd.abs().max().max(1.0);
        if diff > 1e-9 {
            return Err(format!(
                "mobile-manipulator step on generated Lie derivatives differs by {diff:e}"
            )
            .into());
        }
    }
    let (mm_step_gen, mm_step_ad, mm_step_gen_ratio) = paired(
        || {
            black_box(&mm_ctl_gen.evaluate(black_box(3.0), black_box(&mx), &mm_ref));
        },
        || {
            black_box(&mm_ctl_ad.evaluate(black_box(3.0), black_box(&mx), &mm_ref));
        },
        pairs,
        ms,
    );

    println!("pfaff benchmark report (medians of {pairs} interleaved batches; ratios per pair)");
    println!(
        "{:<46} {:>12} {:>12} {:>8}",
        "quantity", "AD [ns]", "closed [ns]", "ratio"
    );
    println!(
        "{:<46} {:>12.1} {:>12.1} {:>8.2}",
        "model f(x), g(x) (WMR)", fg_ad, fg_cf, fg_ratio
    );
    println!(
        "{:<46} {:>12.1} {:>12.1} {:>8.2}",
        "L_f h + L_f^2 h + D, general engine (WMR)", lie_ad, lie_cf, lie_ratio
    );
    println!(
        "{:<46} {:>12.1} {:>12.1} {:>8.2}",
        "L_f h + L_f^2 h + D, mechanical engine (WMR)", lie_mech, lie_cf, lie_mech_ratio
    );
    println!(
        "{:<46} {:>12.1} {:>12.1} {:>8.2}",
        "control step, AD regressor (WMR)", step_ad, step_cf, step_ratio
    );
    println!(
        "{:<46} {:>12.1} {:>12} {:>8.2}",
        "control step, hand-written W (WMR)", step_hw, "", step_hw_ratio
    );
    println!(
        "{:<46} {:>12.1} {:>12} {:>8.2}",
        "control step, generated code (WMR)", step_gen, "", step_gen_ratio
    );
    println!(
        "{:<46} {:>12.1} {:>12} {:>8.2}",
        "  generated, saturation-aware (+ zeta filter)", step_gen_sat, "", step_gen_sat_ratio
    );
    println!(
        "{:<46} {:>12.1} {:>12} {:>8}",
        format!("one 140-s paper run ({steps} steps) [us]"),
        run_ns / 1e3,
        "",
        ""
    );
    println!(
        "{:<46} {:>12.1} {:>12} {:>8}",
        "  per simulated step (all included)",
        run_ns / steps,
        "",
        ""
    );
    println!(
        "{:<46} {:>12.1} {:>12} {:>8}",
        "L_f h + L_f^2 h + D, mobile manipulator [ns]", mm_lie, "<= 10000", ""
    );
    println!(
        "{:<46} {:>12.1} {:>12} {:>8}",
        "control step, mobile manipulator [ns]", mm_step, "<= 5000", ""
    );
    println!(
        "{:<46} {:>12.1} {:>12.1} {:>8.2}",
        "  generated Lie derivatives vs AD [ns]", mm_step_gen, mm_step_ad, mm_step_gen_ratio
    );
    println!(
        "{:<46} {:>12.1} {:>12.1} {:>8.2}",
        "  read as a wheeled URDF vs MobileManipulator", wm_ns, mm_ns2, wm_ratio
    );
    match mm_gen {
        Some((g, a, r, diff)) => {
            println!(
                "{:<46} {:>12.1} {:>12.1} {:>8.2}",
                "  generated code (+ f, g) vs AD [ns]", g, a, r
            );
            println!("    (generated vs AD: max relative difference {diff:.1e})");
        }
        None => println!("  generated code (+ f, g) vs AD: release builds only"),
    }
    for fam in &families {
        println!("growth: {}", fam.caption);
        let first = fam.points[0].1;
        for (n, ns) in &fam.points {
            println!(
                "  n = {n:>2}: {ns:>10.1} ns  ({:.2} x n = {})",
                ns / first,
                fam.points[0].0
            );
        }
        println!(
            "  fitted exponent {:.2} over n = {} .. {} (upper half of the sizes: {:.2})",
            fam.exponent(),
            fam.points[0].0,
            fam.points[fam.points.len() - 1].0,
            fam.tail_exponent()
        );
    }
    let trailers_n10 = families[0].at(10).unwrap_or(f64::NAN);
    println!("  N-trailer chain at n = 10: {trailers_n10:.1} ns (target <= 10000)");
    if let Some(dir) = &growth_plots {
        plot_growth(std::path::Path::new(dir), &families)?;
    }
    let mm_lie_gen_ns = mm_gen.map_or("null".to_owned(), |m| format!("{:.1}", m.0));
    if json {
        println!(
            "{{\"control_step_ad_ns\": {step_ad:.3}, \"control_step_closed_ns\": {step_cf:.3}, \"control_step_hand_w_ns\": {step_hw:.3}, \"lie_ad_ns\": {lie_ad:.3}, \"lie_closed_ns\": {lie_cf:.3}, \"lie_mechanical_ns\": {lie_mech:.3}, \"paper_run_ns\": {run_ns:.1}, \"mm_lie_ns\": {mm_lie:.1}, \"mm_control_step_ns\": {mm_step:.1}, \"mm_control_step_generated_ns\": {mm_step_gen:.1}, \"mm_lie_generated_ns\": {mm_lie_gen_ns}, \"control_step_generated_ns\": {step_gen:.3}, \"ratio_control_step_generated_over_closed\": {step_gen_ratio:.4}, \"ratio_control_step_ad_over_closed\": {step_ratio:.4}, \"ratio_lie_ad_over_closed\": {lie_ratio:.4}, \"trailers_n10_ns\": {trailers_n10:.1}, \"growth_exponent_trailers\": {:.4}, \"growth_exponent_arm_chain\": {:.4}, \"growth_exponent_castors\": {:.4}}}",
            families[0].exponent(),
            families[1].exponent(),
            families[2].exponent()
        );
    } else {
        println!("ratio_control_step_generated_over_closed={step_gen_ratio:.2}");
        println!("ratio_control_step_ad_over_closed={step_ratio:.2}");
        println!("ratio_wheeled_urdf_mm_lie_over_mobile_manipulator={wm_ratio:.2}");
        println!("ratio_mm_control_step_generated_over_ad={mm_step_gen_ratio:.2}");
        println!("trailers_n10_ns={trailers_n10:.0}");
        for fam in &families {
            println!("growth_exponent_{}={:.2}", fam.name, fam.exponent());
        }
    }
    Ok(())
}

/// The growth figure: one log–log panel per family, the measured points and the fitted line
/// `ln ns = p ln n + c` with its slope `p` in the legend.
fn plot_growth(
    dir: &std::path::Path,
    families: &[growth::Family],
) -> Result<(), Box<dyn std::error::Error>> {
    use pfaff::plot::{Panel, Series, plot_panels};
    std::fs::create_dir_all(dir)?;
    let panels: Vec<Panel> = families
        .iter()
        .map(|fam| {
            let (p, c) = growth::Family::fit(&fam.points);
            let ln = |&(n, t): &(usize, f64)| ((n as f64).log10(), t.log10());
            let (lo, hi) = (
                fam.points[0].0 as f64,
                fam.points[fam.points.len() - 1].0 as f64,
            );
            let line = [lo, hi]
                .iter()
                .map(|&n| (n.log10(), (p * n.ln() + c) / std::f64::consts::LN_10))
                .collect();
            Panel {
                caption: fam.caption.to_owned(),
                x_label: "log10 n (coordinates)".to_owned(),
                y_label: "log10 cost [ns]".to_owned(),
                series: vec![
                    Series {
                        name: "measured".to_owned(),
                        points: fam.points.iter().map(ln).collect(),
                        reference: false,
                    },
                    Series {
                        name: format!("fit: slope {p:.2}"),
                        points: line,
                        reference: true,
                    },
                ],
                equal_aspect: false,
            }
        })
        .collect();
    plot_panels(
        &dir.join("growth_cost_vs_size"),
        "Cost of L_f h, L_f^2 h, D against size",
        &panels,
    )?;
    Ok(())
}
