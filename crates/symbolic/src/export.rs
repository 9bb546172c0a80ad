//! An [`Export`]: named output matrices over a [`Graph`], dead nodes removed.

use nalgebra::SMatrix;

use crate::SymbolicError;
use crate::graph::{Graph, Guard, NodeId, Op, ValueRead};
use crate::trace::Traced;

/// A named matrix of traced values to export (entries row-major).
#[derive(Debug, Clone)]
pub struct Matrix {
    /// The name (a key of the SymPy `exprs` dict, a LaTeX block, a Rust doc line).
    pub name: String,
    /// Rows.
    pub rows: usize,
    /// Columns.
    pub cols: usize,
    /// Entries, row-major.
    pub entries: Vec<Traced>,
}

impl Matrix {
    /// A `rows × cols` matrix from row-major entries.
    pub fn new(
        name: &str,
        rows: usize,
        cols: usize,
        entries: Vec<Traced>,
    ) -> Result<Matrix, SymbolicError> {
        if entries.len() != rows * cols {
            return Err(SymbolicError::Shape {
                name: name.into(),
                rows,
                cols,
                found: entries.len(),
            });
        }
        Ok(Matrix {
            name: name.into(),
            rows,
            cols,
            entries,
        })
    }

    /// A column vector.
    pub fn column(name: &str, v: &[Traced]) -> Matrix {
        Matrix {
            name: name.into(),
            rows: v.len(),
            cols: 1,
            entries: v.to_vec(),
        }
    }

    /// A nalgebra matrix (any shape; a vector is a column).
    pub fn from_smatrix<const R: usize, const C: usize>(
        name: &str,
        m: &SMatrix<Traced, R, C>,
    ) -> Matrix {
        let entries = (0..R)
            .flat_map(|i| (0..C).map(move |j| (i, j)))
            .map(|(i, j)| m[(i, j)])
            .collect();
        Matrix {
            name: name.into(),
            rows: R,
            cols: C,
            entries,
        }
    }
}

/// An exported matrix: its entries as nodes of the [`Export`]'s compacted graph.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputMatrix {
    /// The name.
    pub name: String,
    /// Rows.
    pub rows: usize,
    /// Columns.
    pub cols: usize,
    /// Entry nodes, row-major.
    pub entries: Vec<NodeId>,
}

/// Options of [`Export::with_options`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ExportOptions {
    /// Export even if the traced code read traced values as plain numbers (`re()`). The
    /// export is then only known to be right near the sample point.
    pub allow_value_reads: bool,
}

/// Size of an export.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ExportStats {
    /// Operations the traced code performed on traced values (before hash-consing, folding,
    /// simplification and dead-node removal).
    pub recorded_ops: u64,
    /// Nodes in the whole trace (after hash-consing and folding, before dead-node removal).
    pub trace_nodes: usize,
    /// Operation nodes the outputs and guards need (not counting inputs and constants): the
    /// size after common-subexpression elimination.
    pub op_nodes: usize,
    /// All nodes kept (operations, inputs, constants).
    pub nodes: usize,
}

/// Output matrices over a compacted graph (only the nodes the outputs and guards need, in
/// topological order), ready for the emitters and for evaluation.
#[derive(Debug, Clone, PartialEq)]
pub struct Export {
    pub(crate) ops: Vec<Op>,
    pub(crate) var_names: Vec<String>,
    pub(crate) guards: Vec<Guard>,
    pub(crate) outputs: Vec<OutputMatrix>,
    pub(crate) reads: Vec<ValueRead>,
    pub(crate) stats: ExportStats,
}

impl Export {
    /// [`Export::with_options`] with the defaults (refuse opaque value reads).
    pub fn new(graph: Graph, outputs: Vec<Matrix>) -> Result<Export, SymbolicError> {
        Export::with_options(graph, outputs, ExportOptions::default())
    }

    /// Exports `outputs` of `graph`. Errors: opaque value reads in the trace (unless
    /// allowed), an output that needs an unsupported function, duplicate or empty names.
    pub fn with_options(
        graph: Graph,
        outputs: Vec<Matrix>,
        options: ExportOptions,
    ) -> Result<Export, SymbolicError> {
        if !graph.reads.is_empty() && !options.allow_value_reads {
            return Err(SymbolicError::ValueReads {
                count: graph.reads.len(),
                first_node: graph.reads[0].node,
                first_value: graph.reads[0].value,
            });
        }
        let mut seen = std::collections::HashSet::new();
        for m in &outputs {
            if m.name.is_empty() || !seen.insert(m.name.as_str()) {
                return Err(SymbolicError::Name {
                    name: m.name.clone(),
                    reason: "output names must be non-empty and distinct".into(),
                });
            }
            if m.entries.len() != m.rows * m.cols {
                return Err(SymbolicError::Shape {
                    name: m.name.clone(),
                    rows: m.rows,
                    cols: m.cols,
                    found: m.entries.len(),
                });
            }
        }
        let mut ops = graph.ops;
        // Output entries that are not nodes of this trace (untracked constants) become constants.
        let mut index: std::collections::HashMap<u64, NodeId> = ops
            .iter()
            .enumerate()
            .filter_map(|(i, op)| match op {
                Op::Const(c) => Some((c.to_bits(), i as NodeId)),
                _ => None,
            })
            .collect();
        let mut node_of = |t: &Traced, ops: &mut Vec<Op>| -> NodeId {
            let i = t.id as usize;
            let same = |s: f64| s == t.value || (s.is_nan() && t.value.is_nan());
            if i < ops.len() && same(graph.samples[i]) {
                t.id
            } else {
                *index.entry(t.value.to_bits()).or_insert_with(|| {
                    ops.push(Op::Const(t.value));
                    (ops.len() - 1) as NodeId
                })
            }
        };
        let mut out_nodes = Vec::with_capacity(outputs.len());
        for m in &outputs {
            let entries: Vec<NodeId> = m.entries.iter().map(|t| node_of(t, &mut ops)).collect();
            out_nodes.push(entries);
        }
        let trace_nodes = ops.len();
        let mut live = vec![false; ops.len()];
        // Which output first needs each node, for error messages.
        let mut owner = vec![usize::MAX; ops.len()];
        for (k, entries) in out_nodes.iter().enumerate() {
            for &e in entries {
                live[e as usize] = true;
                owner[e as usize] = owner[e as usize].min(k);
            }
        }
        for g in &graph.guards {
            live[g.lhs as usize] = true;
            live[g.rhs as usize] = true;
        }
        for i in (0..ops.len()).rev() {
            if live[i] {
                let o = owner[i];
                for c in ops[i].children() {
                    live[c as usize] = true;
                    owner[c as usize] = owner[c as usize].min(o);
                }
            }
        }
        for (i, op) in ops.iter().enumerate() {
            if live[i]
                && let Op::Unsupported(function, _) = op
            {
                let output = outputs
                    .get(owner[i])
                    .map_or_else(|| "(a guard)".to_owned(), |m| m.name.clone());
                return Err(SymbolicError::Unsupported { output, function });
            }
        }
        let mut new_id = vec![NodeId::MAX; ops.len()];
        let mut kept = Vec::new();
        for (i, op) in ops.iter().enumerate() {
            if live[i] {
                new_id[i] = kept.len() as NodeId;
                kept.push(op.map_children(|c| new_id[c as usize]));
            }
        }
        let op_nodes = kept
            .iter()
            .filter(|op| !matches!(op, Op::Const(_) | Op::Var(_)))
            .count();
        let guards = graph
            .guards
            .iter()
            .map(|g| Guard {
                lhs: new_id[g.lhs as usize],
                rel: g.rel,
                rhs: new_id[g.rhs as usize],
            })
            .collect();
        let outputs = outputs
            .into_iter()
            .zip(out_nodes)
            .map(|(m, e)| OutputMatrix {
                name: m.name,
                rows: m.rows,
                cols: m.cols,
                entries: e.into_iter().map(|n| new_id[n as usize]).collect(),
            })
            .collect();
        Ok(Export {
            stats: ExportStats {
                recorded_ops: graph.recorded_ops,
                trace_nodes,
                op_nodes,
                nodes: kept.len(),
            },
            ops: kept,
            var_names: graph.var_names,
            guards,
            outputs,
            reads: graph.reads,
        })
    }

    /// The nodes (children first).
    pub fn ops(&self) -> &[Op] {
        &self.ops
    }

    /// Input names, in order.
    pub fn var_names(&self) -> &[String] {
        &self.var_names
    }

    /// The output matrices.
    pub fn outputs(&self) -> &[OutputMatrix] {
        &self.outputs
    }

    /// The guards: the export is valid where all of them hold.
    pub fn guards(&self) -> &[Guard] {
        &self.guards
    }

    /// Opaque value reads of the trace (empty unless allowed by [`ExportOptions`]).
    pub fn value_reads(&self) -> &[ValueRead] {
        &self.reads
    }

    /// Size before and after simplification and CSE.
    pub fn stats(&self) -> ExportStats {
        self.stats
    }

    /// The value of every kept node at `inputs`.
    pub fn eval_nodes(&self, inputs: &[f64]) -> Result<Vec<f64>, SymbolicError> {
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

    /// Each output's entries (row-major) at `inputs`.
    pub fn eval(&self, inputs: &[f64]) -> Result<Vec<Vec<f64>>, SymbolicError> {
        let vals = self.eval_nodes(inputs)?;
        Ok(self
            .outputs
            .iter()
            .map(|m| m.entries.iter().map(|&e| vals[e as usize]).collect())
            .collect())
    }

    /// Whether every guard holds at `inputs` (the export is valid there).
    pub fn guards_hold(&self, inputs: &[f64]) -> Result<bool, SymbolicError> {
        let vals = self.eval_nodes(inputs)?;
        Ok(self
            .guards
            .iter()
            .all(|g| g.rel.holds(vals[g.lhs as usize], vals[g.rhs as usize])))
    }
}
