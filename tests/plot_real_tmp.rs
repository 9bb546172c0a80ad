//! TEMPORARY visual check with the real simulation (deleted afterwards).
use pfaff::scenario::Scenario;
use pfaff::sim::{ControllerKind, scenario_params, simulate};
#[test]
fn real() {
    let out = std::path::Path::new("/tmp/plotview/real");
    for (name, s) in [("figure", Scenario::paper_figure()), ("text", Scenario::paper_text())] {
        let a = simulate(&s, ControllerKind::Afl).unwrap();
        let b = simulate(&s, ControllerKind::RobustAfl).unwrap();
        println!("{name}: afl {:?} {} rows; robust {:?} {} rows", a.failure, a.trajectory.len(), b.failure, b.trajectory.len());
        let th: [f64; 6] = scenario_params(&s).unwrap().theta().into();
        let runs = [("AFL (σ = 0)", &a.trajectory), ("robust AFL (σ = 0.1)", &b.trajectory)];
        let reference: Vec<[f64; 2]> = a.trajectory.yr.clone();
        pfaff::plot::plot_paths(&out.join(format!("{name}_paths")), &format!("Fig. 2 ({name} set-up): x–y paths"), &reference, &runs).unwrap();
        pfaff::plot::plot_errors(&out.join(format!("{name}_errors")), &format!("Fig. 3 ({name} set-up): tracking errors"), &runs).unwrap();
        pfaff::plot::plot_theta_hat(&out.join(format!("{name}_theta")), &format!("Parameter estimates ({name} set-up)"), &runs, &th).unwrap();
    }
}
