//! `pfaff export` (issue 10, part 6): trace-then-evaluate equals pfaff's direct `f64`
//! evaluation for every robot and key; the committed SymPy values
//! (`tests/data/export_sympy_values.json`, written by `scripts/check_export.py`) equal pfaff's
//! numbers; the committed generated Rust (`tests/generated/wmr_lie.rs`) is what the emitter
//! prints today and evaluates equal to pfaff; typed errors name the flag.

use pfaff::export::{DirectValue, ExportFormat, ExportWhat, RobotTrace};
use pfaff::registry::{Registry, RobotInstance, table_of};

/// What to export: a robot of the registry by name, with its options.
#[derive(Debug, Clone)]
struct ExportRequest {
    robot: String,
    what: ExportWhat,
    theta_hat: Option<Vec<f64>>,
    urdf: Option<std::path::PathBuf>,
    look_ahead: Option<f64>,
}

impl ExportRequest {
    fn new(robot: &str) -> Self {
        Self {
            robot: robot.into(),
            what: ExportWhat::All,
            theta_hat: None,
            urdf: None,
            look_ahead: None,
        }
    }
    fn instance(&self) -> Result<Box<dyn RobotInstance>, pfaff::Error> {
        Registry::builtin().build(&self.robot, &table_of(self.urdf.as_ref(), self.look_ahead))
    }
}

fn trace_robot(req: &ExportRequest) -> Result<RobotTrace, pfaff::Error> {
    req.instance()?.trace(req.what, req.theta_hat.as_deref())
}

fn direct_values(req: &ExportRequest, x: &[f64]) -> Result<Vec<DirectValue>, pfaff::Error> {
    req.instance()?
        .direct_values(req.what, req.theta_hat.as_deref(), x)
}

fn text(req: &ExportRequest, format: ExportFormat) -> Result<String, pfaff::Error> {
    req.instance()?
        .export_text(req.what, req.theta_hat.as_deref(), format)
}

#[expect(
    unreachable_pub,
    reason = "the generated function is pub for the crate it goes into"
)]
mod generated {
    include!("../generated/wmr_lie.rs");
}

const TOL: f64 = 1e-12;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= TOL * b.abs().max(1.0)
}

/// SplitMix64, uniform in [lo, hi).
struct Rng(u64);
impl Rng {
    fn next(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        lo + (hi - lo) * (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn random_state(robot: &str, names: &[String], rng: &mut Rng) -> Vec<f64> {
    names
        .iter()
        .map(|n| {
            if robot == "car" && n == "phi" {
                rng.next(-1.0, 1.0)
            } else if n == "v" || n == "omega" || n == "v_r" || n.ends_with("_dot") {
                rng.next(-2.0, 2.0)
            } else {
                rng.next(-std::f64::consts::PI, std::f64::consts::PI)
            }
        })
        .collect()
}

fn robots() -> Vec<String> {
    let mut r = vec!["paper-wmr".to_string(), "car".into()];
    r.extend((1..=10).map(|n| format!("trailers-{n}")));
    r.push("mobile-manipulator".into());
    r
}

fn compare(what: &str, got: &[Vec<f64>], names: &[&str], want: &[DirectValue]) {
    for (k, name) in names.iter().enumerate() {
        let w = want
            .iter()
            .find(|d| d.name == *name)
            .unwrap_or_else(|| panic!("{what}: no direct value for {name}"));
        assert_eq!(got[k].len(), w.values.len(), "{what} {name}");
        for (i, (a, b)) in got[k].iter().zip(&w.values).enumerate() {
            assert!(
                close(*a, *b),
                "{what} {name}[{i}]: traced {a} vs direct {b}"
            );
        }
    }
}

#[test]
fn trace_then_evaluate_equals_direct_evaluation_for_every_robot_and_key() {
    for robot in robots() {
        let mut req = ExportRequest::new(&robot);
        if robot == "paper-wmr" {
            req.theta_hat = Some(vec![0.5, 0.01, 0.2, 0.9, 0.3, 0.02]);
        }
        let t = trace_robot(&req).unwrap();
        assert_eq!(
            t.state_names,
            req.instance().unwrap().info().state_names,
            "{robot:?}"
        );
        let names: Vec<&str> = t.export.outputs().iter().map(|m| m.name.as_str()).collect();
        for key in ["M2", "C2", "B2", "f_x", "g_x", "h", "Lf_h", "Lf2_h", "D"] {
            assert!(
                names.contains(&key),
                "{robot:?}: {key} missing from {names:?}"
            );
        }
        let mut rng = Rng(42);
        for _ in 0..20 {
            let x = random_state(&robot, &t.state_names, &mut rng);
            let got = t.export.eval(&x).unwrap();
            let want = direct_values(&req, &x).unwrap();
            compare(&format!("{robot:?} at {x:?}"), &got, &names, &want);
        }
    }
}

#[test]
fn the_paper_wmr_export_has_exactly_the_contract_keys() {
    let t = trace_robot(&ExportRequest::new("paper-wmr")).unwrap();
    let names: Vec<&str> = t.export.outputs().iter().map(|m| m.name.as_str()).collect();
    assert_eq!(
        names,
        ["M2", "C2", "B2", "f_x", "g_x", "h", "Lf_h", "Lf2_h", "D"]
    );
    assert_eq!(t.state_names, ["x0", "y0", "phi", "v", "omega"]);
    assert!(t.export.value_reads().is_empty());
    let py = text(&ExportRequest::new("paper-wmr"), ExportFormat::Sympy).unwrap();
    assert!(py.contains("state = [x0, y0, phi, v, omega]\n"));
    let mut req = ExportRequest::new("paper-wmr");
    req.what = ExportWhat::Model;
    let t = trace_robot(&req).unwrap();
    let names: Vec<&str> = t.export.outputs().iter().map(|m| m.name.as_str()).collect();
    assert_eq!(
        names,
        ["M2", "C2", "B2"],
        "G2 = 0 for the paper's WMR is left out"
    );
}

#[test]
fn committed_sympy_values_equal_pfaffs_numbers() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/export_sympy_values.json"
    );
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    assert_eq!(doc["provenance"]["script"], "scripts/check_export.py");
    let robots = doc["robots"].as_object().unwrap();
    assert_eq!(
        robots.len(),
        14,
        "paper-wmr, car, trailers-1..10, mobile-manipulator, paper-wmr-control"
    );
    for (name, r) in robots {
        let robot = name.strip_suffix("-control").unwrap_or(name);
        let mut req = ExportRequest::new(robot);
        if name.ends_with("-control") {
            req.what = ExportWhat::Control;
        }
        let args: Vec<&str> = r["args"]
            .as_array()
            .unwrap()
            .iter()
            .map(|a| a.as_str().unwrap())
            .collect();
        if let Some(i) = args.iter().position(|a| *a == "--theta-hat") {
            req.theta_hat = Some(args[i + 1].split(',').map(|v| v.parse().unwrap()).collect());
        }
        let names: Vec<String> = r["state_names"]
            .as_array()
            .unwrap()
            .iter()
            .map(|n| n.as_str().unwrap().to_owned())
            .collect();
        assert_eq!(names, trace_robot(&req).unwrap().state_names, "{name}");
        let values = r["values"].as_object().unwrap();
        let mut worst = 0.0f64;
        // The mobile manipulator's M₂ is ill-conditioned (light gripper links next to a
        // 1.6 kg base): pfaff's f64 rounding there reaches ~1e-12 of the largest entry (measured
        // 1.04e-12 for Lf2_h), so its bound is 1e-11; every other robot is held to 1e-12.
        let tol = if robot == "mobile-manipulator" {
            1e-11
        } else {
            TOL
        };
        for (i, x) in r["states"].as_array().unwrap().iter().enumerate() {
            let x: Vec<f64> = x
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect();
            let want = direct_values(&req, &x).unwrap();
            for (key, per_state) in values {
                let got: Vec<f64> = per_state[i]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|v| v.as_f64().unwrap())
                    .collect();
                let w = want.iter().find(|d| d.name == *key).unwrap();
                assert_eq!(got.len(), w.values.len(), "{name} {key}");
                // Normwise: |a − b| ≤ 1e-12 · max(1, max |entry of this matrix|). SymPy
                // evaluated in 30 digits, pfaff in f64: the difference is pfaff's own rounding
                // error, which scales with the matrix rather than with each entry.
                let scale = w.values.iter().fold(1.0f64, |m, v| m.max(v.abs()));
                for (a, b) in got.iter().zip(&w.values) {
                    let err = (a - b).abs() / scale;
                    worst = worst.max(err);
                    assert!(
                        err <= tol,
                        "{name} {key} state {i}: sympy {a} vs pfaff {b} ({err:e} of the largest entry)"
                    );
                }
            }
        }
        println!("{name}: largest |sympy - pfaff| / max(1, max |entry|) = {worst:e}");
    }
}

#[test]
fn committed_generated_rust_is_current_and_evaluates_like_pfaff() {
    let mut req = ExportRequest::new("paper-wmr");
    req.what = ExportWhat::Lie;
    let now = text(&req, ExportFormat::Rust).unwrap();
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/generated/wmr_lie.rs");
    let committed = std::fs::read_to_string(path).unwrap();
    assert!(
        committed == now,
        "tests/generated/wmr_lie.rs is stale: regenerate with \
         `pfaff export --robot paper-wmr --what lie --format rust --out tests/generated/wmr_lie.rs`"
    );
    let names = ["f_x", "g_x", "h", "Lf_h", "Lf2_h", "D"];
    let mut rng = Rng(3);
    let state = trace_robot(&req).unwrap().state_names;
    for _ in 0..20 {
        let x = random_state("paper-wmr", &state, &mut rng);
        let mut out = [0.0; 25];
        let valid = generated::paper_wmr_lie(&x.clone().try_into().unwrap(), &mut out);
        assert!(valid, "the WMR's pivot conditions hold everywhere");
        let want = direct_values(&req, &x).unwrap();
        let mut got = Vec::new();
        let mut off = 0;
        for n in names {
            let len = want.iter().find(|d| d.name == n).unwrap().values.len();
            got.push(out[off..off + len].to_vec());
            off += len;
        }
        assert_eq!(off, 25);
        compare("generated paper_wmr_lie", &got, &names, &want);
    }
}

#[test]
fn bad_requests_are_typed_errors_naming_the_flag() {
    let msg = |e: pfaff::Error| e.to_string();
    assert!(msg(ExportRequest::new("tank").instance().err().unwrap()).contains("robot"));
    for bad in ["trailers-0", "trailers-11", "trailers-x"] {
        let m = msg(ExportRequest::new(bad).instance().err().unwrap());
        assert!(m.contains("robot") && m.contains(bad), "{m}");
    }
    let m = msg(ExportRequest::new("trailers-N").instance().err().unwrap());
    assert!(m.contains("family") && m.contains("trailers-10"), "{m}");
    let mut req = ExportRequest::new("paper-wmr");
    req.theta_hat = Some(vec![1.0, 2.0]);
    let m = msg(trace_robot(&req).unwrap_err());
    assert!(m.contains("theta_hat") && m.contains("6"), "{m}");
    let mut req = ExportRequest::new("car");
    req.theta_hat = Some(vec![1.0; 6]);
    assert!(msg(trace_robot(&req).unwrap_err()).contains("theta_hat"));
    let mut req = ExportRequest::new("car");
    req.what = ExportWhat::Control;
    let m = msg(text(&req, ExportFormat::Sympy).unwrap_err());
    assert!(m.contains("what") && m.contains("paper-wmr"), "{m}");
    let mut req = ExportRequest::new("paper-wmr");
    req.what = ExportWhat::Control;
    req.theta_hat = Some(vec![1.0; 6]);
    assert!(msg(trace_robot(&req).unwrap_err()).contains("theta_hat"));
    let mut req = ExportRequest::new("trailers-2");
    req.urdf = Some("robot.urdf".into());
    let m = msg(trace_robot(&req).unwrap_err());
    assert!(m.contains("urdf") && m.contains("trailers-2"), "{m}");
    let mut req = ExportRequest::new("car");
    req.look_ahead = Some(-1.0);
    assert!(msg(trace_robot(&req).unwrap_err()).contains("look_ahead"));
}

#[test]
fn committed_generated_mobile_manipulator_lie_is_current() {
    // The bench report times it against the AD engine (and checks its values there first).
    let mut req = ExportRequest::new("mobile-manipulator");
    req.what = ExportWhat::Lie;
    let now = text(&req, ExportFormat::Rust).unwrap();
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/generated/mm_lie.rs");
    let committed = std::fs::read_to_string(path).unwrap();
    assert!(
        committed == now,
        "examples/generated/mm_lie.rs is stale: regenerate with `pfaff export --robot \
         mobile-manipulator --what lie --format rust --out examples/generated/mm_lie.rs`"
    );
}

#[test]
fn control_step_export_is_the_committed_step_and_evaluates_like_the_generic_step() {
    let mut req = ExportRequest::new("paper-wmr");
    req.what = ExportWhat::Control;
    // The Rust export is the saturation-aware function of src/generated/wmr_control_step.rs.
    let rust = text(&req, ExportFormat::Rust).unwrap();
    assert!(rust.contains("pub fn paper_wmr_control_step(x: &[f64; 22], out: &mut [f64; 20])"));
    let module = include_str!("../../src/generated/wmr_control_step.rs");
    assert!(
        module.contains(&rust),
        "the export differs from the committed module"
    );
    // SymPy and LaTeX exports name the step's inputs and outputs.
    let py = text(&req, ExportFormat::Sympy).unwrap();
    for key in [
        "theta_hat_next",
        "zeta_dot_next",
        "ua_sat",
        "sympy.Max",
        "sympy.Min",
    ] {
        assert!(py.contains(key), "no {key} in the SymPy export");
    }
    assert!(text(&req, ExportFormat::Latex).unwrap().contains(r"\max"));
    // Trace-then-evaluate equals the generic step evaluated in f64, at random inputs.
    let t = trace_robot(&req).unwrap();
    let names = t.state_names.clone();
    assert_eq!(names.len(), 22);
    let mut rng = Rng(17);
    let keys = [
        "ua_cmd",
        "ua_sat",
        "theta_hat_dot",
        "theta_hat_next",
        "zeta_next",
        "zeta_dot_next",
    ];
    for _ in 0..50 {
        let mut x = t.sample.clone();
        for v in &mut x {
            *v *= rng.next(0.5, 1.5);
        }
        let got = t.export.eval(&x).unwrap();
        let want = direct_values(&req, &x).unwrap();
        compare("control step trace", &got, &keys, &want);
    }
}
