//! Recording rules: hash-consing, constant folding, the algebraic simplifications, dead-node
//! removal, and the exact LaTeX / Rust text of small expressions (written by hand).

use num_dual::DualNum;
use pfaff_symbolic::Export;
use pfaff_symbolic::{
    Bin, ExportOptions, Fun, Matrix, Op, SymbolicError, Traced, Tracer, emit_latex, emit_rust,
    emit_sympy,
};

#[test]
fn identities_are_removed_and_constants_folded() {
    let t = Tracer::begin().unwrap();
    let x = t.var("x", 0.7);
    let zero = Traced::from(0.0);
    let one = Traced::from(1.0);
    assert_eq!((x * one).node(), x.node(), "x·1 = x");
    assert_eq!((one * x).node(), x.node(), "1·x = x");
    assert_eq!((x + zero).node(), x.node(), "x+0 = x");
    assert_eq!((zero + x).node(), x.node(), "0+x = x");
    assert_eq!((x - zero).node(), x.node(), "x−0 = x");
    assert_eq!((x / one).node(), x.node(), "x/1 = x");
    assert_eq!((-(-x)).node(), x.node(), "−(−x) = x");
    assert_eq!((zero - x).node(), (-x).node(), "0−x = −x");
    let z = x * zero;
    let folded = Traced::from(2.0) * Traced::from(3.0) + Traced::from(1.0);
    let g = t.finish();
    assert_eq!(
        g.ops()[z.node().unwrap() as usize],
        Op::Const(0.0),
        "x·0 = 0"
    );
    assert_eq!(
        g.ops()[folded.node().unwrap() as usize],
        Op::Const(7.0),
        "2·3+1 = 7"
    );
    // Only x, the constants 0, 1, 2, 3, 6, 7 and −x exist.
    assert!(
        g.ops()
            .iter()
            .all(|op| matches!(op, Op::Const(_) | Op::Var(0) | Op::Unary(Fun::Neg, _)))
    );
}

#[test]
fn hash_consing_shares_common_subexpressions_and_orders_commutative_children() {
    let t = Tracer::begin().unwrap();
    let x = t.var("x", 0.3);
    let y = t.var("y", -1.2);
    let a = x * y;
    let b = y * x;
    assert_eq!(a.node(), b.node(), "x·y = y·x, one node");
    assert_eq!((x + y).node(), (y + x).node());
    assert_ne!(
        (x - y).node(),
        (y - x).node(),
        "subtraction is not commutative"
    );
    let s1 = x.sin();
    let s2 = x.sin();
    assert_eq!(s1.node(), s2.node());
    // (x y + sin x)·(x y + sin x): 3 operation nodes (·, sin, +) and one more product.
    let e = (a + s1) * (b + s2);
    let g = t.finish();
    let n_ops = g
        .ops()
        .iter()
        .filter(|op| !matches!(op, Op::Const(_) | Op::Var(_)))
        .count();
    let export = Export::new(g, vec![Matrix::column("e", &[e])]).unwrap();
    let st = export.stats();
    assert_eq!(st.op_nodes, 4, "x·y, sin x, their sum, its square");
    assert!(
        st.recorded_ops >= 9,
        "every operation was recorded: {}",
        st.recorded_ops
    );
    // Dead nodes (x − y, y − x, x + y) are in the trace but not in the export.
    assert_eq!(n_ops, 7);
    let v = export.eval(&[0.5, 2.0]).unwrap();
    let want = (0.5f64 * 2.0 + 0.5f64.sin()).powi(2);
    assert!((v[0][0] - want).abs() < 1e-15);
}

#[test]
fn a_second_tracer_on_the_same_thread_is_refused() {
    let t = Tracer::begin().unwrap();
    assert_eq!(Tracer::begin().unwrap_err(), SymbolicError::TracerActive);
    drop(t);
    assert!(
        Tracer::begin().is_ok(),
        "dropping the first one frees the thread"
    );
}

#[test]
fn latex_of_a_small_expression_is_exactly_as_written_by_hand() {
    let t = Tracer::begin().unwrap();
    let phi = t.var("phi", 0.3);
    let omega = t.var("omega", 2.0);
    let x0 = t.var("x0", 1.0);
    let c = phi.cos();
    // y = [x0 + 0.1 cos φ, ω cos φ / (1 + ω²)]
    let y0 = x0 + c * 0.1;
    let y1 = omega * c / (omega.powi(2) + 1.0);
    let e = Export::new(t.finish(), vec![Matrix::column("y", &[y0, y1])]).unwrap();
    let want = concat!(
        "\\begin{aligned}\n",
        "t_{3} &= \\cos\\left(\\varphi\\right) \\\\\n",
        "y &= \\begin{bmatrix} x_{0} + t_{3} \\, 0.1 \\\\ \\frac{\\omega \\, t_{3}}{\\omega^{2} + 1} \\end{bmatrix}\n",
        "\\end{aligned}\n",
    );
    assert_eq!(emit_latex(&e), want);
}

#[test]
fn rust_of_a_small_expression_is_exactly_as_written_by_hand() {
    let t = Tracer::begin().unwrap();
    let x = t.var("x", 0.3);
    let y = t.var("y", 2.0);
    let s = x.sin();
    let out = [s * y, s - 0.5];
    let e = Export::new(t.finish(), vec![Matrix::column("out", &out)]).unwrap();
    let text = emit_rust(&e, "small").unwrap();
    let body: Vec<&str> = text.lines().filter(|l| !l.starts_with("///")).collect();
    assert_eq!(
        body,
        [
            "#[inline]",
            "pub fn small(x: &[f64; 2], out: &mut [f64; 2]) {",
            "    let t2 = f64::sin(x[0]);",
            "    let t3 = x[1] * t2;",
            "    let t5 = t2 - 0.5;",
            "    out[0] = t3;",
            "    out[1] = t5;",
            "}",
        ]
    );
    assert_eq!(emit_rust(&e, "small").unwrap(), text, "deterministic");
    assert!(matches!(
        emit_rust(&e, "not an ident"),
        Err(SymbolicError::Name { .. })
    ));
}

#[test]
fn rust_pairs_sin_and_cos_of_the_same_argument_into_one_sin_cos() {
    let t = Tracer::begin().unwrap();
    let x = t.var("x", 0.3);
    let y = t.var("y", 2.0);
    // Recorded: cos x (t2), sin x (t3), sin y (t4), then the products: one sin_cos where
    // cos x is, sin y alone.
    let (c, s, sy) = (x.cos(), x.sin(), y.sin());
    let out = [c * y, s + sy];
    let e = Export::new(t.finish(), vec![Matrix::column("out", &out)]).unwrap();
    let text = emit_rust(&e, "pair").unwrap();
    let body: Vec<&str> = text.lines().filter(|l| !l.starts_with("///")).collect();
    assert_eq!(
        body,
        [
            "#[inline]",
            "pub fn pair(x: &[f64; 2], out: &mut [f64; 2]) {",
            "    let (t3, t2) = f64::sin_cos(x[0]);",
            "    let t4 = f64::sin(x[1]);",
            "    let t5 = x[1] * t2;",
            "    let t6 = t3 + t4;",
            "    out[0] = t5;",
            "    out[1] = t6;",
            "}",
        ]
    );
}

#[test]
fn sympy_defines_symbols_state_exprs_and_conditions() {
    let t = Tracer::begin().unwrap();
    let x = t.var("x0", 0.3);
    let y = if x > 0.0 { x * 2.0 } else { -x };
    let e = Export::new(t.finish(), vec![Matrix::column("y", &[y])]).unwrap();
    let py = emit_sympy(&e);
    assert!(py.contains("x0 = sympy.Symbol(\"x0\")\n"), "{py}");
    assert!(py.contains("state = [x0]\n"), "{py}");
    assert!(
        py.contains("\"y\": sympy.Matrix(1, 1, [x0*sympy.Integer(2)]),"),
        "{py}"
    );
    assert!(
        py.contains("conditions = [sympy.Gt(x0, sympy.Integer(0))]"),
        "{py}"
    );
}

#[test]
fn an_unsupported_function_is_refused_naming_it_and_the_output() {
    let t = Tracer::begin().unwrap();
    let x = t.var("x", 0.3);
    let j = x.sph_j0();
    let ok = x.sin();
    let g = t.finish();
    let err = Export::new(g.clone(), vec![Matrix::column("bessel", &[j])]).unwrap_err();
    assert_eq!(
        err,
        SymbolicError::Unsupported {
            output: "bessel".into(),
            function: "sph_j0"
        }
    );
    assert!(err.to_string().contains("sph_j0"));
    // An output that does not need it exports fine (dead-node removal).
    let e = Export::new(g, vec![Matrix::column("s", &[ok])]).unwrap();
    assert!(e.ops().iter().all(|op| !matches!(op, Op::Unsupported(..))));
}

#[test]
fn value_reads_are_refused_unless_allowed() {
    let t = Tracer::begin().unwrap();
    let x = t.var("x", 0.3);
    let y = if num_dual::DualStruct::re(&x) > 0.0 {
        x
    } else {
        -x
    };
    let g = t.finish();
    assert_eq!(g.value_reads().len(), 1);
    let err = Export::new(g.clone(), vec![Matrix::column("y", &[y])]).unwrap_err();
    assert!(
        matches!(
            err,
            SymbolicError::ValueReads {
                count: 1,
                first_node: 0,
                ..
            }
        ),
        "{err}"
    );
    assert!(err.to_string().contains("re()"), "{err}");
    let e = Export::with_options(
        g,
        vec![Matrix::column("y", &[y])],
        ExportOptions {
            allow_value_reads: true,
        },
    )
    .unwrap();
    assert_eq!(e.value_reads().len(), 1);
    assert!(e.guards().is_empty(), "the branch is invisible: no guard");
}

#[test]
fn min_max_atan2_and_powers_evaluate_like_f64() {
    let t = Tracer::begin().unwrap();
    let x = t.var("x", 0.3);
    let y = t.var("y", -1.7);
    let outs = [
        x.min(y),
        x.max(y),
        DualNum::atan2(&y, x),
        DualNum::powf(&(x * x + 1.0), 1.5),
        DualNum::powi(&y, -3),
        DualNum::tanh(&y),
        DualNum::sqrt(&(x * x)),
        num_traits::Signed::abs(&y),
    ];
    let e = Export::new(t.finish(), vec![Matrix::column("o", &outs)]).unwrap();
    for &(a, b) in &[(0.3, -1.7), (-2.0, 0.4), (1.5, 1.5)] {
        let v = &e.eval(&[a, b]).unwrap()[0];
        let want = [
            a.min(b),
            a.max(b),
            f64::atan2(b, a),
            (a * a + 1.0).powf(1.5),
            b.powi(-3),
            b.tanh(),
            (a * a).sqrt(),
            b.abs(),
        ];
        for (k, (g, w)) in v.iter().zip(want).enumerate() {
            assert!(
                (g - w).abs() <= 1e-15 * w.abs().max(1.0),
                "entry {k}: {g} vs {w}"
            );
        }
    }
    assert!(
        e.ops()
            .iter()
            .any(|op| matches!(op, Op::Binary(Bin::Atan2, ..)))
    );
}
