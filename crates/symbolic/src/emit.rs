//! The emitters: SymPy (Python source), LaTeX and straight-line Rust.

use std::fmt::Write as _;

use crate::SymbolicError;
use crate::export::Export;
use crate::graph::{Bin, Fun, NodeId, Op, Rel};

/// How deep a single-use subexpression may nest inline before it gets a temporary (keeps
/// Python's parser and LaTeX readers happy).
const MAX_INLINE_DEPTH: usize = 16;

/// Reference counts and the set of nodes that get a temporary (used twice or more, or nested
/// too deep), for the inlining emitters (SymPy, LaTeX).
fn temporaries(e: &Export) -> Vec<bool> {
    let n = e.ops.len();
    let mut uses = vec![0usize; n];
    for op in &e.ops {
        for c in op.children() {
            uses[c as usize] += 1;
        }
    }
    for m in &e.outputs {
        for &x in &m.entries {
            uses[x as usize] += 1;
        }
    }
    for g in &e.guards {
        uses[g.lhs as usize] += 1;
        uses[g.rhs as usize] += 1;
    }
    let mut temp = vec![false; n];
    let mut depth = vec![0usize; n];
    for (i, op) in e.ops.iter().enumerate() {
        if matches!(op, Op::Const(_) | Op::Var(_)) {
            continue;
        }
        let d = 1 + op.children().map(|c| depth[c as usize]).max().unwrap_or(0);
        if uses[i] > 1 || d > MAX_INLINE_DEPTH {
            temp[i] = true;
        } else {
            depth[i] = d;
        }
    }
    temp
}

/// Nodes reachable from `roots` (including them).
fn reachable(e: &Export, roots: impl IntoIterator<Item = NodeId>) -> Vec<bool> {
    let mut live = vec![false; e.ops.len()];
    for r in roots {
        live[r as usize] = true;
    }
    for i in (0..e.ops.len()).rev() {
        if live[i] {
            for c in e.ops[i].children() {
                live[c as usize] = true;
            }
        }
    }
    live
}

// Precedence levels shared by the Python and LaTeX printers.
const ADD: u8 = 1;
const MUL: u8 = 2;
const NEG: u8 = 2;
const POW: u8 = 4;
const ATOM: u8 = 5;

/// A printed subexpression and its precedence.
struct P(String, u8);

impl P {
    fn at(&self, min: u8, open: &str, close: &str) -> String {
        if self.1 >= min {
            self.0.clone()
        } else {
            format!("{open}{}{close}", self.0)
        }
    }
}

/// The syntax of an inlining printer.
trait Syntax {
    fn constant(&self, c: f64) -> P;
    fn var(&self, k: u32) -> String;
    fn temp(&self, id: usize) -> String;
    fn unary(&self, f: Fun, a: &P) -> P;
    fn binary(&self, b: Bin, x: &P, y: &P, y_op: &Op) -> P;
    fn powi(&self, a: &P, n: i32) -> P;
    fn powf(&self, a: &P, p: f64) -> P;
}

/// Prints node `id`, inlining single-use nodes.
fn print<S: Syntax>(s: &S, e: &Export, temp: &[bool], id: NodeId, top: bool) -> P {
    let i = id as usize;
    if temp[i] && !top {
        return P(s.temp(i), ATOM);
    }
    let sub = |c: NodeId| print(s, e, temp, c, false);
    match e.ops[i] {
        Op::Const(c) => s.constant(c),
        Op::Var(k) => P(s.var(k), ATOM),
        Op::Unary(f, a) => s.unary(f, &sub(a)),
        Op::Binary(b, x, y) => s.binary(b, &sub(x), &sub(y), &e.ops[y as usize]),
        Op::Powi(a, n) => s.powi(&sub(a), n),
        Op::Powf(a, p) => s.powf(&sub(a), p),
        // Refused by Export::with_options; kept printable for completeness.
        Op::Unsupported(name, a) => P(format!("{name}({})", sub(a).0), ATOM),
    }
}

/// Shortest round-trip decimal of `c` (`{:?}`), e.g. `0.1`, `2.0`, `1e-5`.
fn decimal(c: f64) -> String {
    format!("{c:?}")
}

fn is_valid_identifier(s: &str) -> bool {
    let mut ch = s.chars();
    matches!(ch.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && ch.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// Python identifiers for the inputs: the name if it is a valid, unreserved identifier,
/// otherwise a sanitized one; distinct.
fn python_names(names: &[String]) -> Vec<String> {
    const RESERVED: &[&str] = &[
        "sympy",
        "state",
        "exprs",
        "conditions",
        "False",
        "None",
        "True",
        "and",
        "as",
        "assert",
        "async",
        "await",
        "break",
        "class",
        "continue",
        "def",
        "del",
        "elif",
        "else",
        "except",
        "finally",
        "for",
        "from",
        "global",
        "if",
        "import",
        "in",
        "is",
        "lambda",
        "nonlocal",
        "not",
        "or",
        "pass",
        "raise",
        "return",
        "try",
        "while",
        "with",
        "yield",
    ];
    let mut out: Vec<String> = Vec::with_capacity(names.len());
    for n in names {
        let mut s: String = n
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || c == '_' {
                    c
                } else {
                    '_'
                }
            })
            .collect();
        if !is_valid_identifier(&s) || RESERVED.contains(&s.as_str()) || s.starts_with("_t") {
            s = format!("s_{s}");
        }
        while out.contains(&s) {
            s.push('_');
        }
        out.push(s);
    }
    out
}

struct Py {
    names: Vec<String>,
}

impl Syntax for Py {
    fn constant(&self, c: f64) -> P {
        if c.is_nan() {
            return P("sympy.nan".into(), ATOM);
        }
        if c.is_infinite() {
            return if c > 0.0 {
                P("sympy.oo".into(), ATOM)
            } else {
                P("-sympy.oo".into(), NEG)
            };
        }
        let prec = if c.is_sign_negative() { NEG } else { ATOM };
        if c.fract() == 0.0 && c.abs() < 1e15 {
            return P(format!("sympy.Integer({})", c as i64), prec);
        }
        P(format!("sympy.Rational(\"{}\")", decimal(c)), prec)
    }
    fn var(&self, k: u32) -> String {
        self.names[k as usize].clone()
    }
    fn temp(&self, id: usize) -> String {
        format!("_t{id}")
    }
    fn unary(&self, f: Fun, a: &P) -> P {
        let call = |name: &str| P(format!("sympy.{name}({})", a.0), ATOM);
        match f {
            Fun::Neg => P(format!("-{}", a.at(NEG, "(", ")")), NEG),
            Fun::Sin => call("sin"),
            Fun::Cos => call("cos"),
            Fun::Tan => call("tan"),
            Fun::Sqrt => call("sqrt"),
            Fun::Exp => call("exp"),
            Fun::Ln => call("log"),
            Fun::Abs => call("Abs"),
            Fun::Tanh => call("tanh"),
            Fun::Asin => call("asin"),
            Fun::Acos => call("acos"),
            Fun::Atan => call("atan"),
            Fun::Sinh => call("sinh"),
            Fun::Cosh => call("cosh"),
            Fun::Asinh => call("asinh"),
            Fun::Acosh => call("acosh"),
            Fun::Atanh => call("atanh"),
            Fun::Cbrt => P(format!("sympy.real_root({}, 3)", a.0), ATOM),
            Fun::Exp2 => P(format!("sympy.Integer(2)**{}", a.at(ATOM, "(", ")")), POW),
            Fun::ExpM1 => P(format!("sympy.exp({}) - 1", a.0), ADD),
            Fun::Log2 => P(format!("sympy.log({}, 2)", a.0), ATOM),
            Fun::Log10 => P(format!("sympy.log({}, 10)", a.0), ATOM),
            Fun::Ln1p => P(format!("sympy.log(1 + {})", a.0), ATOM),
        }
    }
    fn binary(&self, b: Bin, x: &P, y: &P, y_op: &Op) -> P {
        match b {
            Bin::Add => {
                if let (Op::Unary(Fun::Neg, _), Some(rest)) = (y_op, y.0.strip_prefix('-')) {
                    P(format!("{} - {rest}", x.at(ADD, "(", ")")), ADD)
                } else {
                    P(
                        format!("{} + {}", x.at(ADD, "(", ")"), y.at(ADD, "(", ")")),
                        ADD,
                    )
                }
            }
            Bin::Sub => P(
                format!("{} - {}", x.at(ADD, "(", ")"), y.at(MUL, "(", ")")),
                ADD,
            ),
            Bin::Mul => P(
                format!("{}*{}", x.at(MUL, "(", ")"), y.at(MUL + 1, "(", ")")),
                MUL,
            ),
            Bin::Div => P(
                format!("{}/{}", x.at(MUL, "(", ")"), y.at(MUL + 1, "(", ")")),
                MUL,
            ),
            Bin::Atan2 => P(format!("sympy.atan2({}, {})", x.0, y.0), ATOM),
            Bin::Min => P(format!("sympy.Min({}, {})", x.0, y.0), ATOM),
            Bin::Max => P(format!("sympy.Max({}, {})", x.0, y.0), ATOM),
        }
    }
    fn powi(&self, a: &P, n: i32) -> P {
        P(format!("{}**({n})", a.at(ATOM, "(", ")")), POW)
    }
    fn powf(&self, a: &P, p: f64) -> P {
        let e = self.constant(p);
        P(format!("{}**({})", a.at(ATOM, "(", ")"), e.0), POW)
    }
}

fn py_rel(r: Rel) -> &'static str {
    match r {
        Rel::Lt => "sympy.Lt",
        Rel::Le => "sympy.Le",
        Rel::Gt => "sympy.Gt",
        Rel::Ge => "sympy.Ge",
        Rel::Eq => "sympy.Eq",
        Rel::Ne => "sympy.Ne",
    }
}

/// A Python module that imports SymPy and defines the input symbols (plain
/// `sympy.Symbol`s, no assumptions, one variable each), `state` (their list, in input order),
/// `exprs` (output name → `sympy.Matrix`) and `conditions` (sympy relationals that held at the
/// sample point: the expressions are the traced code's wherever all of them hold; empty if
/// the code never branched on a traced value). Common subexpressions are Python variables
/// `_t<k>`. Constants are exact `sympy.Rational`s of their shortest round-trip decimals
/// (integers as `sympy.Integer`), so `0.1` prints as `1/10`. Run on its own
/// (`python FILE.py`) it prints each output's shape and free symbols.
pub fn emit_sympy(e: &Export) -> String {
    let names = python_names(&e.var_names);
    let py = Py {
        names: names.clone(),
    };
    let temp = temporaries(e);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# Generated by pfaff-symbolic: import it, or run it to list what it defines."
    );
    let _ = writeln!(
        s,
        "# {} operations traced, {} after hash-consing, simplification and dead-node removal.",
        e.stats.recorded_ops, e.stats.op_nodes
    );
    let _ = writeln!(s, "import sympy");
    let _ = writeln!(s);
    for (py_name, name) in names.iter().zip(&e.var_names) {
        let _ = writeln!(s, "{py_name} = sympy.Symbol({name:?})");
    }
    let _ = writeln!(s, "state = [{}]", names.join(", "));
    for (i, &t) in temp.iter().enumerate() {
        if t {
            let p = print(&py, e, &temp, i as NodeId, true);
            let _ = writeln!(s, "_t{i} = {}", p.0);
        }
    }
    let _ = writeln!(s, "exprs = {{");
    for m in &e.outputs {
        let entries: Vec<String> = m
            .entries
            .iter()
            .map(|&x| print(&py, e, &temp, x, false).0)
            .collect();
        let _ = writeln!(
            s,
            "    {:?}: sympy.Matrix({}, {}, [{}]),",
            m.name,
            m.rows,
            m.cols,
            entries.join(", ")
        );
    }
    let _ = writeln!(s, "}}");
    let conds: Vec<String> = e
        .guards
        .iter()
        .map(|g| {
            format!(
                "{}({}, {})",
                py_rel(g.rel),
                print(&py, e, &temp, g.lhs, false).0,
                print(&py, e, &temp, g.rhs, false).0
            )
        })
        .collect();
    let _ = writeln!(s, "conditions = [{}]", conds.join(", "));
    let _ = writeln!(s);
    let _ = writeln!(s, "if __name__ == \"__main__\":");
    let _ = writeln!(s, "    for _name, _m in exprs.items():");
    let _ = writeln!(
        s,
        "        print(f\"{{_name}}: {{_m.rows}} x {{_m.cols}}, symbols {{sorted(map(str, _m.free_symbols))}}\")"
    );
    let _ = writeln!(s, "    print(f\"{{len(conditions)}} conditions\")");
    s
}

/// The LaTeX name of an input or output: Greek letters by name (`phi` → `\varphi`, `omega` →
/// `\omega`), trailing digits and `_x` suffixes as subscripts (`x0` → `x_{0}`), `_dot` as a dot,
/// `_hat` as a hat, other multi-letter words upright.
pub fn latex_name(name: &str) -> String {
    if let Some(base) = name.strip_suffix("_dot") {
        return format!(r"\dot{{{}}}", latex_name(base));
    }
    if let Some(base) = name.strip_suffix("_hat") {
        return format!(r"\hat{{{}}}", latex_name(base));
    }
    if let Some((base, sub)) = name.split_once('_')
        && !base.is_empty()
        && !sub.is_empty()
    {
        return format!("{}_{{{}}}", latex_name(base), latex_name(sub));
    }
    let digits = name.len() - name.trim_end_matches(|c: char| c.is_ascii_digit()).len();
    if digits > 0 && digits < name.len() {
        let (base, sub) = name.split_at(name.len() - digits);
        return format!("{}_{{{sub}}}", latex_name(base));
    }
    const GREEK: &[(&str, &str)] = &[
        ("alpha", r"\alpha"),
        ("beta", r"\beta"),
        ("gamma", r"\gamma"),
        ("delta", r"\delta"),
        ("epsilon", r"\varepsilon"),
        ("eta", r"\eta"),
        ("theta", r"\theta"),
        ("kappa", r"\kappa"),
        ("lambda", r"\lambda"),
        ("mu", r"\mu"),
        ("nu", r"\nu"),
        ("xi", r"\xi"),
        ("pi", r"\pi"),
        ("rho", r"\rho"),
        ("sigma", r"\sigma"),
        ("tau", r"\tau"),
        ("phi", r"\varphi"),
        ("psi", r"\psi"),
        ("omega", r"\omega"),
        ("zeta", r"\zeta"),
        ("chi", r"\chi"),
    ];
    if let Some((_, g)) = GREEK.iter().find(|(n, _)| *n == name) {
        return (*g).to_owned();
    }
    if name.chars().count() <= 1 || name.chars().all(|c| c.is_ascii_digit()) {
        return name.to_owned();
    }
    format!(r"\mathrm{{{name}}}")
}

/// The LaTeX of an output name: the paper's symbols for the export keys (`Lf2_h` →
/// `L_f^2 h`, `D_hat` → `\hat{D}`, `f_x` → `f(x)`), [`latex_name`] otherwise.
fn latex_output_name(name: &str) -> String {
    match name {
        "f_x" => "f(x)".into(),
        "g_x" => "g(x)".into(),
        "Lf_h" => "L_f h".into(),
        "Lf2_h" => "L_f^2 h".into(),
        "Lf2_h_hat" => r"L_f^2 \hat{h}".into(),
        _ => latex_name(name),
    }
}

struct Tex {
    names: Vec<String>,
}

fn tex_decimal(c: f64) -> String {
    let d = decimal(c.abs());
    let body = match d.split_once('e') {
        Some((m, e)) => format!(r"{m} \times 10^{{{e}}}"),
        None => d.strip_suffix(".0").unwrap_or(&d).to_owned(),
    };
    if c.is_sign_negative() {
        format!("-{body}")
    } else {
        body
    }
}

impl Syntax for Tex {
    fn constant(&self, c: f64) -> P {
        if c.is_nan() {
            return P(r"\mathrm{NaN}".into(), ATOM);
        }
        if c.is_infinite() {
            return if c > 0.0 {
                P(r"\infty".into(), ATOM)
            } else {
                P(r"-\infty".into(), NEG)
            };
        }
        let prec = if c.is_sign_negative() { NEG } else { ATOM };
        P(tex_decimal(c), prec)
    }
    fn var(&self, k: u32) -> String {
        self.names[k as usize].clone()
    }
    fn temp(&self, id: usize) -> String {
        format!("t_{{{id}}}")
    }
    fn unary(&self, f: Fun, a: &P) -> P {
        let paren = |op: &str| P(format!(r"{op}\left({}\right)", a.0), ATOM);
        match f {
            Fun::Neg => P(format!("-{}", a.at(NEG, r"\left(", r"\right)")), NEG),
            Fun::Sin => paren(r"\sin"),
            Fun::Cos => paren(r"\cos"),
            Fun::Tan => paren(r"\tan"),
            Fun::Sqrt => P(format!(r"\sqrt{{{}}}", a.0), ATOM),
            Fun::Exp => paren(r"\exp"),
            Fun::Ln => paren(r"\ln"),
            Fun::Abs => P(format!(r"\left|{}\right|", a.0), ATOM),
            Fun::Tanh => paren(r"\tanh"),
            Fun::Asin => paren(r"\arcsin"),
            Fun::Acos => paren(r"\arccos"),
            Fun::Atan => paren(r"\arctan"),
            Fun::Sinh => paren(r"\sinh"),
            Fun::Cosh => paren(r"\cosh"),
            Fun::Asinh => paren(r"\operatorname{arsinh}"),
            Fun::Acosh => paren(r"\operatorname{arcosh}"),
            Fun::Atanh => paren(r"\operatorname{artanh}"),
            Fun::Cbrt => P(format!(r"\sqrt[3]{{{}}}", a.0), ATOM),
            Fun::Exp2 => P(format!("2^{{{}}}", a.0), POW),
            Fun::ExpM1 => P(format!(r"\exp\left({}\right) - 1", a.0), ADD),
            Fun::Log2 => paren(r"\log_{2}"),
            Fun::Log10 => paren(r"\log_{10}"),
            Fun::Ln1p => P(format!(r"\ln\left(1 + {}\right)", a.0), ATOM),
        }
    }
    fn binary(&self, b: Bin, x: &P, y: &P, y_op: &Op) -> P {
        let (l, r) = (r"\left(", r"\right)");
        match b {
            Bin::Add => {
                if let (Op::Unary(Fun::Neg, _), Some(rest)) = (y_op, y.0.strip_prefix('-')) {
                    P(format!("{} - {rest}", x.at(ADD, l, r)), ADD)
                } else {
                    P(format!("{} + {}", x.at(ADD, l, r), y.at(ADD, l, r)), ADD)
                }
            }
            Bin::Sub => P(format!("{} - {}", x.at(ADD, l, r), y.at(MUL, l, r)), ADD),
            Bin::Mul => P(
                format!(r"{} \, {}", x.at(MUL, l, r), y.at(MUL + 1, l, r)),
                MUL,
            ),
            Bin::Div => P(format!(r"\frac{{{}}}{{{}}}", x.0, y.0), ATOM),
            Bin::Atan2 => P(
                format!(r"\operatorname{{atan2}}\left({}, {}\right)", x.0, y.0),
                ATOM,
            ),
            Bin::Min => P(format!(r"\min\left({}, {}\right)", x.0, y.0), ATOM),
            Bin::Max => P(format!(r"\max\left({}, {}\right)", x.0, y.0), ATOM),
        }
    }
    fn powi(&self, a: &P, n: i32) -> P {
        P(
            format!("{}^{{{n}}}", a.at(ATOM, r"\left(", r"\right)")),
            POW,
        )
    }
    fn powf(&self, a: &P, p: f64) -> P {
        P(
            format!(
                "{}^{{{}}}",
                a.at(ATOM, r"\left(", r"\right)"),
                tex_decimal(p)
            ),
            POW,
        )
    }
}

fn tex_rel(r: Rel) -> &'static str {
    match r {
        Rel::Lt => "<",
        Rel::Le => r"\le",
        Rel::Gt => ">",
        Rel::Ge => r"\ge",
        Rel::Eq => "=",
        Rel::Ne => r"\ne",
    }
}

/// LaTeX: one `\begin{aligned} … \end{aligned}` block per output, each with the temporaries
/// `t_{k}` it needs (numbered by node, so the same `t_{k}` means the same expression in every
/// block) followed by the output (a `bmatrix` unless 1 × 1), and, if the trace branched, a last
/// line "valid where …" listing the guards.
pub fn emit_latex(e: &Export) -> String {
    let tex = Tex {
        names: e.var_names.iter().map(|n| latex_name(n)).collect(),
    };
    let temp = temporaries(e);
    let mut s = String::new();
    for m in &e.outputs {
        let live = reachable(e, m.entries.iter().copied());
        let _ = writeln!(s, r"\begin{{aligned}}");
        for (i, &t) in temp.iter().enumerate() {
            if t && live[i] {
                let p = print(&tex, e, &temp, i as NodeId, true);
                let _ = writeln!(s, r"t_{{{i}}} &= {} \\", p.0);
            }
        }
        let entry = |k: usize| print(&tex, e, &temp, m.entries[k], false).0;
        let body = if m.rows * m.cols == 1 {
            entry(0)
        } else {
            let rows: Vec<String> = (0..m.rows)
                .map(|r| {
                    (0..m.cols)
                        .map(|c| entry(r * m.cols + c))
                        .collect::<Vec<_>>()
                        .join(" & ")
                })
                .collect();
            format!(r"\begin{{bmatrix}} {} \end{{bmatrix}}", rows.join(r" \\ "))
        };
        let _ = writeln!(s, "{} &= {body}", latex_output_name(&m.name));
        let _ = writeln!(s, r"\end{{aligned}}");
    }
    if !e.guards.is_empty() {
        let conds: Vec<String> = e
            .guards
            .iter()
            .map(|g| {
                format!(
                    "{} {} {}",
                    print(&tex, e, &temp, g.lhs, false).0,
                    tex_rel(g.rel),
                    print(&tex, e, &temp, g.rhs, false).0
                )
            })
            .collect();
        let _ = writeln!(s, r"\text{{valid where }} {}", conds.join(r",\ "));
    }
    s
}

/// A Rust `f64` literal or constant path for `c` (named constants of `std::f64::consts` by
/// their bits, so clippy's `approx_constant` has nothing to flag).
fn rust_const(c: f64) -> String {
    use std::f64::consts as k;
    let named: &[(f64, &str)] = &[
        (k::PI, "PI"),
        (k::TAU, "TAU"),
        (k::FRAC_PI_2, "FRAC_PI_2"),
        (k::FRAC_PI_3, "FRAC_PI_3"),
        (k::FRAC_PI_4, "FRAC_PI_4"),
        (k::FRAC_PI_6, "FRAC_PI_6"),
        (k::FRAC_PI_8, "FRAC_PI_8"),
        (k::FRAC_1_PI, "FRAC_1_PI"),
        (k::FRAC_2_PI, "FRAC_2_PI"),
        (k::FRAC_2_SQRT_PI, "FRAC_2_SQRT_PI"),
        (k::SQRT_2, "SQRT_2"),
        (k::FRAC_1_SQRT_2, "FRAC_1_SQRT_2"),
        (k::E, "E"),
        (k::LN_2, "LN_2"),
        (k::LN_10, "LN_10"),
        (k::LOG2_E, "LOG2_E"),
        (k::LOG10_E, "LOG10_E"),
        (k::LOG2_10, "LOG2_10"),
        (k::LOG10_2, "LOG10_2"),
    ];
    if c.is_nan() {
        return "f64::NAN".into();
    }
    if c.is_infinite() {
        return if c > 0.0 {
            "f64::INFINITY"
        } else {
            "f64::NEG_INFINITY"
        }
        .into();
    }
    for (v, n) in named {
        if v.to_bits() == c.abs().to_bits() {
            let sign = if c < 0.0 { "-" } else { "" };
            return format!("{sign}std::f64::consts::{n}");
        }
    }
    decimal(c)
}

/// Rust source of one function `pub fn NAME(x: &[f64; NX], out: &mut [f64; NOUT])` (with
/// `-> bool` when the trace branched: `false` where a recorded guard fails), `#[inline]`,
/// straight-line: one `let` per operation node, no allocation, no branches. The outputs are
/// written concatenated, each row-major, in order; the doc comment gives each one's offset
/// and shape. Deterministic (same export, same
/// bytes); formatted as `rustfmt` leaves it; clippy-clean with the default lints.
pub fn emit_rust(e: &Export, fn_name: &str) -> Result<String, SymbolicError> {
    if !is_valid_identifier(fn_name) {
        return Err(SymbolicError::Name {
            name: fn_name.into(),
            reason: "not a Rust identifier".into(),
        });
    }
    let nx = e.var_names.len();
    let nout: usize = e.outputs.iter().map(|m| m.entries.len()).sum();
    let operand = |id: NodeId| -> String {
        match e.ops[id as usize] {
            Op::Const(c) => rust_const(c),
            Op::Var(k) => format!("x[{k}]"),
            _ => format!("t{id}"),
        }
    };
    let mut s = String::new();
    let _ = writeln!(
        s,
        "/// Generated by pfaff-symbolic ({} traced operations, {} after CSE): straight-line code.",
        e.stats.recorded_ops, e.stats.op_nodes
    );
    let _ = writeln!(s, "///");
    let inputs: Vec<String> = e
        .var_names
        .iter()
        .enumerate()
        .map(|(k, n)| format!("`x[{k}]` = {n}"))
        .collect();
    let _ = writeln!(s, "/// Inputs: {}.", inputs.join(", "));
    let _ = writeln!(s, "///");
    let _ = writeln!(s, "/// Outputs, row-major:");
    let mut off = 0;
    for m in &e.outputs {
        let _ = writeln!(
            s,
            "/// - `{}`: {} × {} at `[{}..{}]`",
            m.name,
            m.rows,
            m.cols,
            off,
            off + m.entries.len()
        );
        off += m.entries.len();
    }
    let guarded = !e.guards.is_empty();
    if guarded {
        let _ = writeln!(s, "///");
        let _ = writeln!(
            s,
            "/// Returns `false` where a branch the traced code took at its sample point would go the other way (the outputs are then not the traced code's)."
        );
    }
    let ret = if guarded { " -> bool" } else { "" };
    let _ = writeln!(s, "#[inline]");
    let _ = writeln!(
        s,
        "pub fn {fn_name}(x: &[f64; {nx}], out: &mut [f64; {nout}]){ret} {{"
    );
    if !e.ops.iter().any(|op| matches!(op, Op::Var(_))) {
        let _ = writeln!(s, "    let _ = x;");
    }
    // `sin a` and `cos a` of the same `a` as one `f64::sin_cos` (one libm call for both),
    // emitted where the first of the two is.
    let mut sin_of = std::collections::HashMap::new();
    let mut cos_of = std::collections::HashMap::new();
    for (i, op) in e.ops.iter().enumerate() {
        match *op {
            Op::Unary(Fun::Sin, a) => {
                sin_of.insert(a, i);
            }
            Op::Unary(Fun::Cos, a) => {
                cos_of.insert(a, i);
            }
            _ => {}
        }
    }
    for (i, op) in e.ops.iter().enumerate() {
        if let Op::Unary(f @ (Fun::Sin | Fun::Cos), a) = *op
            && let (Some(&si), Some(&ci)) = (sin_of.get(&a), cos_of.get(&a))
        {
            if f == Fun::Sin && si < ci || f == Fun::Cos && ci < si {
                let _ = writeln!(s, "    let (t{si}, t{ci}) = f64::sin_cos({});", operand(a));
            }
            continue;
        }
        let rhs = match *op {
            Op::Const(_) | Op::Var(_) | Op::Unsupported(..) => continue,
            Op::Unary(Fun::Neg, a) => format!("-{}", operand(a)),
            Op::Unary(f, a) => format!("f64::{}({})", f.rust_name(), operand(a)),
            Op::Binary(b, x, y) => {
                let (x, y) = (operand(x), operand(y));
                match b {
                    Bin::Add => format!("{x} + {y}"),
                    Bin::Sub => format!("{x} - {y}"),
                    Bin::Mul => format!("{x} * {y}"),
                    Bin::Div => format!("{x} / {y}"),
                    Bin::Atan2 => format!("f64::atan2({x}, {y})"),
                    Bin::Min => format!("f64::min({x}, {y})"),
                    Bin::Max => format!("f64::max({x}, {y})"),
                }
            }
            Op::Powi(a, n) => format!("f64::powi({}, {n})", operand(a)),
            Op::Powf(a, p) => format!("f64::powf({}, {})", operand(a), rust_const(p)),
        };
        let _ = writeln!(s, "    let t{i} = {rhs};");
    }
    let mut k = 0;
    for m in &e.outputs {
        for &id in &m.entries {
            let _ = writeln!(s, "    out[{k}] = {};", operand(id));
            k += 1;
        }
    }
    if nout == 0 {
        let _ = writeln!(s, "    let _ = out;");
    }
    if guarded {
        let _ = writeln!(s, "    let mut valid = true;");
        for g in &e.guards {
            let _ = writeln!(
                s,
                "    valid &= {} {} {};",
                operand(g.lhs),
                g.rel.symbol(),
                operand(g.rhs)
            );
        }
        let _ = writeln!(s, "    valid");
    }
    let _ = writeln!(s, "}}");
    Ok(s)
}
