//! Errors of tracing and export.

/// What went wrong while tracing or exporting.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SymbolicError {
    /// [`crate::Tracer::begin`] while another tracer is active on this thread.
    #[error("a Tracer is already active on this thread (finish or drop it first)")]
    TracerActive,
    /// The traced code read `count` traced values as plain numbers (`re()`), so it may have
    /// branched in ways the trace cannot see.
    #[error(
        "the trace is not exportable: the code read {count} traced value(s) as plain numbers \
         (re()), first at node {first_node} (value {first_value}); what it did with them is \
         invisible to the trace (pass allow_value_reads to export anyway, valid only near the sample point)"
    )]
    ValueReads {
        /// How many reads.
        count: usize,
        /// The first read node.
        first_node: u32,
        /// Its value at the sample point.
        first_value: f64,
    },
    /// An output needs a function the emitters cannot print.
    #[error("output {output} needs the unsupported function {function}: it cannot be exported")]
    Unsupported {
        /// The output matrix.
        output: String,
        /// The function (`sph_j0`, `rem (%)`, …).
        function: &'static str,
    },
    /// Wrong number of inputs for an evaluation.
    #[error("{found} input values given, the graph has {expected} inputs")]
    InputLength {
        /// Inputs of the graph.
        expected: usize,
        /// Values given.
        found: usize,
    },
    /// A matrix whose entry count is not rows × cols.
    #[error("output {name}: {found} entries for a {rows} x {cols} matrix")]
    Shape {
        /// The output.
        name: String,
        /// Rows.
        rows: usize,
        /// Columns.
        cols: usize,
        /// Entries given.
        found: usize,
    },
    /// A name that cannot be used (empty, duplicate, not an identifier where one is needed).
    #[error("invalid name {name:?}: {reason}")]
    Name {
        /// The name.
        name: String,
        /// Why.
        reason: String,
    },
}
