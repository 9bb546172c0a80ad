//! The expression graph: nodes, guards, opaque value reads, and a generic evaluator.

use crate::SymbolicError;

/// A node's index in its [`Graph`]. Children always have smaller ids than their parents, so
/// the node list is a topological order.
pub type NodeId = u32;

/// A one-argument function recorded by [`crate::Traced`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Fun {
    /// `−x`.
    Neg,
    /// `sin x`.
    Sin,
    /// `cos x`.
    Cos,
    /// `tan x`.
    Tan,
    /// `√x`.
    Sqrt,
    /// `eˣ`.
    Exp,
    /// `ln x`.
    Ln,
    /// `|x|`.
    Abs,
    /// `tanh x`.
    Tanh,
    /// `arcsin x`.
    Asin,
    /// `arccos x`.
    Acos,
    /// `arctan x`.
    Atan,
    /// `sinh x`.
    Sinh,
    /// `cosh x`.
    Cosh,
    /// `arsinh x`.
    Asinh,
    /// `arcosh x`.
    Acosh,
    /// `artanh x`.
    Atanh,
    /// The real cube root.
    Cbrt,
    /// `2ˣ`.
    Exp2,
    /// `eˣ − 1`.
    ExpM1,
    /// `log₂ x`.
    Log2,
    /// `log₁₀ x`.
    Log10,
    /// `ln(1 + x)`.
    Ln1p,
}

impl Fun {
    /// The function at `x` in `f64`, exactly as `f64`'s own method computes it.
    pub fn apply(self, x: f64) -> f64 {
        match self {
            Fun::Neg => -x,
            Fun::Sin => x.sin(),
            Fun::Cos => x.cos(),
            Fun::Tan => x.tan(),
            Fun::Sqrt => x.sqrt(),
            Fun::Exp => x.exp(),
            Fun::Ln => x.ln(),
            Fun::Abs => x.abs(),
            Fun::Tanh => x.tanh(),
            Fun::Asin => x.asin(),
            Fun::Acos => x.acos(),
            Fun::Atan => x.atan(),
            Fun::Sinh => x.sinh(),
            Fun::Cosh => x.cosh(),
            Fun::Asinh => x.asinh(),
            Fun::Acosh => x.acosh(),
            Fun::Atanh => x.atanh(),
            Fun::Cbrt => x.cbrt(),
            Fun::Exp2 => x.exp2(),
            Fun::ExpM1 => x.exp_m1(),
            Fun::Log2 => x.log2(),
            Fun::Log10 => x.log10(),
            Fun::Ln1p => x.ln_1p(),
        }
    }

    /// The Rust method name (`f64::sin` → `"sin"`).
    pub fn rust_name(self) -> &'static str {
        match self {
            Fun::Neg => "neg",
            Fun::Sin => "sin",
            Fun::Cos => "cos",
            Fun::Tan => "tan",
            Fun::Sqrt => "sqrt",
            Fun::Exp => "exp",
            Fun::Ln => "ln",
            Fun::Abs => "abs",
            Fun::Tanh => "tanh",
            Fun::Asin => "asin",
            Fun::Acos => "acos",
            Fun::Atan => "atan",
            Fun::Sinh => "sinh",
            Fun::Cosh => "cosh",
            Fun::Asinh => "asinh",
            Fun::Acosh => "acosh",
            Fun::Atanh => "atanh",
            Fun::Cbrt => "cbrt",
            Fun::Exp2 => "exp2",
            Fun::ExpM1 => "exp_m1",
            Fun::Log2 => "log2",
            Fun::Log10 => "log10",
            Fun::Ln1p => "ln_1p",
        }
    }
}

/// A two-argument operation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Bin {
    /// `a + b` (children stored in id order: commutative).
    Add,
    /// `a − b`.
    Sub,
    /// `a · b` (children stored in id order: commutative).
    Mul,
    /// `a / b`.
    Div,
    /// `atan2(a, b)` (`a` = y, `b` = x, as `f64::atan2`).
    Atan2,
    /// `min(a, b)`.
    Min,
    /// `max(a, b)`.
    Max,
}

impl Bin {
    /// The operation in `f64`.
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            Bin::Add => a + b,
            Bin::Sub => a - b,
            Bin::Mul => a * b,
            Bin::Div => a / b,
            Bin::Atan2 => a.atan2(b),
            Bin::Min => a.min(b),
            Bin::Max => a.max(b),
        }
    }
}

/// One node of the expression graph.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Op {
    /// A constant.
    Const(f64),
    /// Input number `k` (the `k`-th [`crate::Tracer::var`]).
    Var(u32),
    /// A function of one node.
    Unary(Fun, NodeId),
    /// An operation on two nodes.
    Binary(Bin, NodeId, NodeId),
    /// `x^n`, integer `n`.
    Powi(NodeId, i32),
    /// `x^p`, real `p`.
    Powf(NodeId, f64),
    /// A function the emitters cannot print (e.g. `sph_j0`); an export that needs it refuses.
    Unsupported(&'static str, NodeId),
}

impl Op {
    /// A hashable key: same op, same children, same constants ⇒ same key (constants by bits).
    pub(crate) fn key(&self) -> (u8, u64, u64) {
        match *self {
            Op::Const(c) => (0, c.to_bits(), 0),
            Op::Var(k) => (1, u64::from(k), 0),
            Op::Unary(f, a) => (2 + f as u8, u64::from(a), 0),
            Op::Binary(b, x, y) => (64 + b as u8, u64::from(x), u64::from(y)),
            Op::Powi(x, n) => (80, u64::from(x), u64::from(n as u32)),
            Op::Powf(x, p) => (81, u64::from(x), p.to_bits()),
            Op::Unsupported(name, x) => (82, u64::from(x), name.as_ptr() as u64),
        }
    }

    /// The children of this node.
    pub fn children(&self) -> impl Iterator<Item = NodeId> {
        let (a, b) = match *self {
            Op::Const(_) | Op::Var(_) => (None, None),
            Op::Unary(_, a) | Op::Powi(a, _) | Op::Powf(a, _) | Op::Unsupported(_, a) => {
                (Some(a), None)
            }
            Op::Binary(_, a, b) => (Some(a), Some(b)),
        };
        a.into_iter().chain(b)
    }

    /// This node with its children renamed by `f`.
    pub(crate) fn map_children(&self, f: impl Fn(NodeId) -> NodeId) -> Op {
        match *self {
            Op::Const(_) | Op::Var(_) => *self,
            Op::Unary(g, a) => Op::Unary(g, f(a)),
            Op::Binary(b, x, y) => Op::Binary(b, f(x), f(y)),
            Op::Powi(x, n) => Op::Powi(f(x), n),
            Op::Powf(x, p) => Op::Powf(f(x), p),
            Op::Unsupported(name, x) => Op::Unsupported(name, f(x)),
        }
    }

    /// Evaluates this node given its children's values.
    pub(crate) fn eval(&self, inputs: &[f64], vals: &[f64]) -> f64 {
        let v = |id: NodeId| vals[id as usize];
        match *self {
            Op::Const(c) => c,
            Op::Var(k) => inputs[k as usize],
            Op::Unary(f, a) => f.apply(v(a)),
            Op::Binary(b, x, y) => b.apply(v(x), v(y)),
            Op::Powi(x, n) => v(x).powi(n),
            Op::Powf(x, p) => v(x).powf(p),
            Op::Unsupported(_, _) => f64::NAN,
        }
    }
}

/// A comparison.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Rel {
    /// `<`.
    Lt,
    /// `≤`.
    Le,
    /// `>`.
    Gt,
    /// `≥`.
    Ge,
    /// `=`.
    Eq,
    /// `≠`.
    Ne,
}

impl Rel {
    /// The relation that holds when this one does not (ignoring NaN).
    pub fn negate(self) -> Rel {
        match self {
            Rel::Lt => Rel::Ge,
            Rel::Le => Rel::Gt,
            Rel::Gt => Rel::Le,
            Rel::Ge => Rel::Lt,
            Rel::Eq => Rel::Ne,
            Rel::Ne => Rel::Eq,
        }
    }

    /// `a rel b` in `f64`.
    pub fn holds(self, a: f64, b: f64) -> bool {
        match self {
            Rel::Lt => a < b,
            Rel::Le => a <= b,
            Rel::Gt => a > b,
            Rel::Ge => a >= b,
            Rel::Eq => a == b,
            Rel::Ne => a != b,
        }
    }

    /// The operator as Rust and Python spell it.
    pub fn symbol(self) -> &'static str {
        match self {
            Rel::Lt => "<",
            Rel::Le => "<=",
            Rel::Gt => ">",
            Rel::Ge => ">=",
            Rel::Eq => "==",
            Rel::Ne => "!=",
        }
    }
}

/// A branch the traced code took on a traced value: `lhs rel rhs` held at the sample point, so
/// the trace is valid (only) where it holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Guard {
    /// Left operand.
    pub lhs: NodeId,
    /// The relation that held.
    pub rel: Rel,
    /// Right operand.
    pub rhs: NodeId,
}

/// A traced value read as a plain `f64` (`DualStruct::re()` on a non-constant node): whatever
/// the code did with the number is invisible to the trace.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ValueRead {
    /// The node whose value was read.
    pub node: NodeId,
    /// Its value at the sample point.
    pub value: f64,
}

/// Everything one [`crate::Tracer`] recorded.
#[derive(Debug, Clone, PartialEq)]
pub struct Graph {
    pub(crate) ops: Vec<Op>,
    pub(crate) samples: Vec<f64>,
    pub(crate) var_names: Vec<String>,
    pub(crate) var_samples: Vec<f64>,
    pub(crate) guards: Vec<Guard>,
    pub(crate) reads: Vec<ValueRead>,
    pub(crate) recorded_ops: u64,
}

impl Graph {
    /// The nodes, children before parents.
    pub fn ops(&self) -> &[Op] {
        &self.ops
    }

    /// The inputs' names, in [`crate::Tracer::var`] order.
    pub fn var_names(&self) -> &[String] {
        &self.var_names
    }

    /// The inputs' values at the sample point.
    pub fn var_samples(&self) -> &[f64] {
        &self.var_samples
    }

    /// Each node's value at the sample point (as the traced code computed it).
    pub fn samples(&self) -> &[f64] {
        &self.samples
    }

    /// The recorded guards (deduplicated, in order of first occurrence).
    pub fn guards(&self) -> &[Guard] {
        &self.guards
    }

    /// The opaque value reads.
    pub fn value_reads(&self) -> &[ValueRead] {
        &self.reads
    }

    /// How many operations the traced code performed on traced values (before hash-consing,
    /// folding and simplification), constants and inputs not counted.
    pub fn recorded_ops(&self) -> u64 {
        self.recorded_ops
    }

    /// The value of every node at `inputs` (one per [`Graph::var_names`]).
    pub fn eval(&self, inputs: &[f64]) -> Result<Vec<f64>, SymbolicError> {
        if inputs.len() != self.var_names.len() {
            return Err(SymbolicError::InputLength {
                expected: self.var_names.len(),
                found: inputs.len(),
            });
        }
        let mut vals = Vec::with_capacity(self.ops.len());
        for op in &self.ops {
            let v = op.eval(inputs, &vals);
            vals.push(v);
        }
        Ok(vals)
    }
}
