//! The thread-local arena, [`Tracer`] and the recording core of [`Traced`].

use std::cell::RefCell;
use std::collections::{HashMap, HashSet};

use crate::SymbolicError;
use crate::graph::{Bin, Fun, Graph, Guard, NodeId, Op, Rel, ValueRead};

/// Id of a value computed while no tracer was active (or read from another trace): it is
/// entered as a constant the first time it meets an active trace.
pub(crate) const UNTRACKED: NodeId = NodeId::MAX;

/// A scalar that records what is done with it: its value at the sample point and its node in
/// the expression arena of the active [`Tracer`] on this thread.
///
/// Implements everything [`pfaff_model::Scalar`] needs, so model, reduction and Lie-derivative
/// code written once for `f64` and dual numbers runs unchanged with `T = Traced` and
/// `T = Dual<Traced>`. Arithmetic is done on the sample values too, so `value()` is what the
/// `f64` code would have computed. Comparisons follow the sample and record a [`Guard`];
/// `re()` on a non-constant value records a [`ValueRead`].
///
/// Values made while no tracer is active carry only their number; mixing values of two
/// different traces is a logic error (the second trace sees the first one's values as
/// constants only if they were untracked).
#[derive(Clone, Copy)]
pub struct Traced {
    pub(crate) value: f64,
    pub(crate) id: NodeId,
}

impl Traced {
    /// The value at the sample point (no value read is recorded: for diagnostics and tests;
    /// code being traced should use arithmetic and comparisons instead).
    pub fn value(&self) -> f64 {
        self.value
    }

    /// The node id in the active trace (`None` for an untracked value).
    pub fn node(&self) -> Option<NodeId> {
        (self.id != UNTRACKED).then_some(self.id)
    }

    /// A constant (interned in the active trace, if any).
    pub fn constant(c: f64) -> Traced {
        with_arena(|a| match a {
            Some(a) => Traced {
                value: c,
                id: a.intern_const(c),
            },
            None => Traced {
                value: c,
                id: UNTRACKED,
            },
        })
    }

    pub(crate) fn unary(self, f: Fun) -> Traced {
        let value = f.apply(self.value);
        record(value, |a| {
            let x = a.resolve(self);
            if let Some(c) = a.const_value(x) {
                return a.intern_const(f.apply(c));
            }
            if f == Fun::Neg
                && let Op::Unary(Fun::Neg, inner) = a.ops[x as usize]
            {
                return inner;
            }
            a.intern(Op::Unary(f, x), value)
        })
    }

    pub(crate) fn binary(self, b: Bin, other: Traced) -> Traced {
        let value = b.apply(self.value, other.value);
        record(value, |a| {
            let (x, y) = (a.resolve(self), a.resolve(other));
            let (cx, cy) = (a.const_value(x), a.const_value(y));
            if let (Some(p), Some(q)) = (cx, cy) {
                return a.intern_const(b.apply(p, q));
            }
            let is = |c: Option<f64>, v: f64| c == Some(v);
            match b {
                Bin::Add => {
                    if is(cx, 0.0) {
                        return y;
                    }
                    if is(cy, 0.0) {
                        return x;
                    }
                }
                Bin::Sub => {
                    if is(cy, 0.0) {
                        return x;
                    }
                    if is(cx, 0.0) {
                        return a.neg(y, -other.value);
                    }
                }
                Bin::Mul => {
                    if is(cx, 0.0) || is(cy, 0.0) {
                        return a.intern_const(0.0);
                    }
                    if is(cx, 1.0) {
                        return y;
                    }
                    if is(cy, 1.0) {
                        return x;
                    }
                    if is(cx, -1.0) {
                        return a.neg(y, value);
                    }
                    if is(cy, -1.0) {
                        return a.neg(x, value);
                    }
                }
                Bin::Div => {
                    if is(cy, 1.0) {
                        return x;
                    }
                    if is(cy, -1.0) {
                        return a.neg(x, value);
                    }
                    if is(cx, 0.0) {
                        return a.intern_const(0.0);
                    }
                }
                Bin::Min | Bin::Max if x == y => return x,
                Bin::Atan2 | Bin::Min | Bin::Max => {}
            }
            if x == y {
                // x − x = 0 (assumes x finite, like x·0 = 0); x / x = 1 where x ≠ 0, recorded.
                if b == Bin::Sub {
                    return a.intern_const(0.0);
                }
                if b == Bin::Div && self.value != 0.0 && self.value.is_finite() {
                    let zero = a.intern_const(0.0);
                    a.guard(Guard {
                        lhs: x,
                        rel: Rel::Ne,
                        rhs: zero,
                    });
                    return a.intern_const(1.0);
                }
            }
            let (x, y) = if matches!(b, Bin::Add | Bin::Mul) && y < x {
                (y, x)
            } else {
                (x, y)
            };
            a.intern(Op::Binary(b, x, y), value)
        })
    }

    pub(crate) fn powi(self, n: i32) -> Traced {
        let value = self.value.powi(n);
        record(value, |a| {
            let x = a.resolve(self);
            if let Some(c) = a.const_value(x) {
                return a.intern_const(c.powi(n));
            }
            match n {
                1 => x,
                0 => a.intern_const(1.0),
                _ => a.intern(Op::Powi(x, n), value),
            }
        })
    }

    pub(crate) fn powf(self, p: f64) -> Traced {
        let value = self.value.powf(p);
        record(value, |a| {
            let x = a.resolve(self);
            if let Some(c) = a.const_value(x) {
                return a.intern_const(c.powf(p));
            }
            if p == 1.0 {
                return x;
            }
            a.intern(Op::Powf(x, p), value)
        })
    }

    pub(crate) fn unsupported(self, name: &'static str, value: f64) -> Traced {
        record(value, |a| {
            let x = a.resolve(self);
            if let Some(c) = a.const_value(x) {
                let _ = c;
                return a.intern_const(value);
            }
            a.intern(Op::Unsupported(name, x), value)
        })
    }

    /// `self rel other` at the sample point, recorded as a guard unless both are constants.
    pub(crate) fn compare(self, rel: Rel, other: Traced) -> bool {
        let holds = rel.holds(self.value, other.value);
        self.assume(if holds { rel } else { rel.negate() }, other);
        holds
    }

    /// Records the guard `self rel other` (the caller's branch assumes it), unless both are
    /// constants.
    pub(crate) fn assume(self, rel: Rel, other: Traced) {
        with_arena(|a| {
            if let Some(a) = a {
                let (x, y) = (a.resolve(self), a.resolve(other));
                if x != y && (a.const_value(x).is_none() || a.const_value(y).is_none()) {
                    a.guard(Guard {
                        lhs: x,
                        rel,
                        rhs: y,
                    });
                }
            }
        });
    }

    /// The value as a plain number, recorded as an opaque read unless it is a constant.
    pub(crate) fn read(self) -> f64 {
        with_arena(|a| {
            if let Some(a) = a {
                let x = a.resolve(self);
                if a.const_value(x).is_none() {
                    a.reads.push(ValueRead {
                        node: x,
                        value: self.value,
                    });
                }
            }
        });
        self.value
    }
}

pub(crate) struct Arena {
    pub(crate) ops: Vec<Op>,
    samples: Vec<f64>,
    index: HashMap<(u8, u64, u64), NodeId>,
    var_names: Vec<String>,
    var_samples: Vec<f64>,
    guards: Vec<Guard>,
    guard_set: HashSet<Guard>,
    reads: Vec<ValueRead>,
    recorded: u64,
}

impl Arena {
    fn new() -> Self {
        Arena {
            ops: Vec::new(),
            samples: Vec::new(),
            index: HashMap::new(),
            var_names: Vec::new(),
            var_samples: Vec::new(),
            guards: Vec::new(),
            guard_set: HashSet::new(),
            reads: Vec::new(),
            recorded: 0,
        }
    }

    fn intern(&mut self, op: Op, value: f64) -> NodeId {
        let key = op.key();
        if let Some(&id) = self.index.get(&key) {
            return id;
        }
        let id = NodeId::try_from(self.ops.len()).unwrap_or(UNTRACKED - 1);
        self.ops.push(op);
        self.samples.push(value);
        self.index.insert(key, id);
        id
    }

    fn intern_const(&mut self, c: f64) -> NodeId {
        self.intern(Op::Const(c), c)
    }

    fn neg(&mut self, x: NodeId, value: f64) -> NodeId {
        match self.ops[x as usize] {
            Op::Unary(Fun::Neg, inner) => inner,
            Op::Const(c) => self.intern_const(-c),
            _ => self.intern(Op::Unary(Fun::Neg, x), value),
        }
    }

    /// The node of `t` in this arena (an untracked or foreign value becomes a constant).
    fn resolve(&mut self, t: Traced) -> NodeId {
        let same = |s: f64| s == t.value || (s.is_nan() && t.value.is_nan());
        if (t.id as usize) < self.ops.len() && same(self.samples[t.id as usize]) {
            t.id
        } else {
            self.intern_const(t.value)
        }
    }

    fn const_value(&self, id: NodeId) -> Option<f64> {
        match self.ops[id as usize] {
            Op::Const(c) => Some(c),
            _ => None,
        }
    }

    fn guard(&mut self, g: Guard) {
        if self.guard_set.insert(g) {
            self.guards.push(g);
        }
    }
}

thread_local! {
    static ARENA: RefCell<Option<Arena>> = const { RefCell::new(None) };
}

fn with_arena<R>(f: impl FnOnce(&mut Option<Arena>) -> R) -> R {
    ARENA.with_borrow_mut(f)
}

fn record(value: f64, f: impl FnOnce(&mut Arena) -> NodeId) -> Traced {
    with_arena(|a| match a {
        Some(a) => {
            a.recorded += 1;
            Traced { value, id: f(a) }
        }
        None => Traced {
            value,
            id: UNTRACKED,
        },
    })
}

/// The recording session on this thread: while it lives, every operation on [`Traced`] values
/// is entered into its expression arena. [`Tracer::finish`] hands the [`Graph`] over; dropping
/// the tracer without finishing discards it.
#[derive(Debug)]
pub struct Tracer {
    _not_send: std::marker::PhantomData<*const ()>,
}

impl Tracer {
    /// Starts a fresh arena on this thread. Errors if a tracer is already active here.
    pub fn begin() -> Result<Tracer, SymbolicError> {
        with_arena(|a| {
            if a.is_some() {
                return Err(SymbolicError::TracerActive);
            }
            *a = Some(Arena::new());
            Ok(Tracer {
                _not_send: std::marker::PhantomData,
            })
        })
    }

    /// A new input named `name` with the sample value `value`.
    pub fn var(&self, name: &str, value: f64) -> Traced {
        with_arena(|a| {
            let a = a
                .as_mut()
                .unwrap_or_else(|| unreachable!("a Tracer owns the arena"));
            let k = u32::try_from(a.var_names.len()).unwrap_or(u32::MAX);
            a.var_names.push(name.to_owned());
            a.var_samples.push(value);
            let id = a.intern(Op::Var(k), value);
            Traced { value, id }
        })
    }

    /// Ends the trace and returns what it recorded.
    pub fn finish(self) -> Graph {
        let arena = with_arena(|a| a.take()).unwrap_or_else(Arena::new);
        std::mem::forget(self);
        Graph {
            ops: arena.ops,
            samples: arena.samples,
            var_names: arena.var_names,
            var_samples: arena.var_samples,
            guards: arena.guards,
            reads: arena.reads,
            recorded_ops: arena.recorded,
        }
    }
}

impl Drop for Tracer {
    fn drop(&mut self) {
        with_arena(|a| *a = None);
    }
}
