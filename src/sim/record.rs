//! What a simulation run records, one row per controller step.

/// The recorded trajectory of one run (spec S-6): at each controller step `t_k = k dt`, the
/// true state, the reference, the true output error, the applied input and `θ̂` (the
/// estimate used at that step, before its update).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trajectory {
    /// Time `t_k`, s.
    pub t: Vec<f64>,
    /// True state `[x₀, y₀, φ, v, ω]`.
    pub x: Vec<[f64; 5]>,
    /// Reference `y_r(t_k)`.
    pub yr: Vec<[f64; 2]>,
    /// True output error `e = h(x) − y_r`.
    pub e: Vec<[f64; 2]>,
    /// Applied (saturated) input `[u_R, u_L]`, V.
    pub ua: Vec<[f64; 2]>,
    /// Whether the command saturated at this step.
    pub saturated: Vec<bool>,
    /// `θ̂` (P6).
    pub theta_hat: Vec<[f64; 6]>,
    /// The constraint force `λ` of eq. (1) at `(t_k, x_k)` under the applied input, with the
    /// plant's friction and disturbance, N (A of eq. 47: the lateral force at the axle).
    pub lambda: Vec<[f64; 1]>,
    /// The no-slip margin `1 − |λ| / (μ N)` at this step (`N` the axle's static load).
    pub slip_margin: Vec<f64>,
}

impl Trajectory {
    /// An empty trajectory with room for `n` rows.
    pub fn with_capacity(n: usize) -> Self {
        Self {
            t: Vec::with_capacity(n),
            x: Vec::with_capacity(n),
            yr: Vec::with_capacity(n),
            e: Vec::with_capacity(n),
            ua: Vec::with_capacity(n),
            saturated: Vec::with_capacity(n),
            theta_hat: Vec::with_capacity(n),
            lambda: Vec::with_capacity(n),
            slip_margin: Vec::with_capacity(n),
        }
    }

    /// The number of rows.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// No rows.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
}
