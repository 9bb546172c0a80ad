//! ns per call of the multibody algorithms on the real TurtleBot3 manipulator (fixed root,
//! 7 coordinates), beside Pinocchio's `crba` row from
//! `bench/peers/pinocchio_dynamics.py --time`. Run with `--release`.

use std::hint::black_box;
use std::time::Instant;

use nalgebra::SVector;
use pfaff_robots::multibody::{MultibodyModel, MultibodyOptions};

fn ns_per_call(mut f: impl FnMut()) -> f64 {
    let n = 200_000;
    for _ in 0..n / 10 {
        f();
    }
    let t = Instant::now();
    for _ in 0..n {
        f();
    }
    t.elapsed().as_nanos() as f64 / f64::from(n)
}

fn main() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/data/urdf/turtlebot3_manipulation.urdf"
    );
    let model = MultibodyModel::from_urdf_file(path.as_ref(), &MultibodyOptions::default())
        .expect("the shipped URDF loads");
    let mb = model.with_dof::<7>().expect("7 coordinates");
    let q = SVector::<f64, 7>::from_fn(|i, _| 0.3 * i as f64 - 0.8);
    let v = SVector::<f64, 7>::from_fn(|i, _| 0.5 - 0.2 * i as f64);
    let m = mb.mass_matrix(&q);
    assert_eq!(m, m.transpose());
    let rows = [
        (
            "pfaff mass_matrix (CRBA)",
            ns_per_call(|| {
                black_box(mb.mass_matrix(black_box(&q)));
            }),
        ),
        (
            "pfaff gravity (RNEA)",
            ns_per_call(|| {
                black_box(mb.gravity(black_box(&q)));
            }),
        ),
        (
            "pfaff coriolis (RNEA)",
            ns_per_call(|| {
                black_box(mb.coriolis(black_box(&q), black_box(&v)));
            }),
        ),
    ];
    for (name, ns) in rows {
        println!("{name:<32} {ns:10.1} ns/call  nv={}", model.nv());
    }
}
