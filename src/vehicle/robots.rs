//! The robots a vehicle run knows: the car and the tractor with `N` trailers, with their
//! tracked point, names and static wheel loads.

use nalgebra::SVector;
use pfaff_model::{OutputMap, PfaffianSystem};
use pfaff_robots::car::{Car, SteeredLookAhead};
use pfaff_robots::trailers::{NTrailer, TractorLookAhead};

use super::scenario::SlipSpec;
use crate::Error;

/// A wheeled robot with two inputs whose every constraint row is the lateral velocity of one
/// wheel set (a unit normal), so that `λ_j` is that wheel set's lateral force in N.
pub trait Vehicle<const N: usize, const M: usize>: PfaffianSystem<N, M, 2> {
    /// The tracked output.
    type Output: OutputMap<N, 2>;
    /// The tracked point at look-ahead `l`.
    fn output(&self, l: f64) -> Result<Self::Output, Error>;
    /// State names, `q` then `v`.
    fn state_names(&self) -> Vec<String>;
    /// Input names.
    fn input_names(&self) -> [&'static str; 2];
    /// The static normal load `N_j` carried by the wheels of constraint `j`, N (> 0).
    fn static_loads(&self, slip: &SlipSpec) -> Result<SVector<f64, M>, Error>;
}

fn positive_loads<const M: usize>(
    loads: SVector<f64, M>,
    what: &str,
) -> Result<SVector<f64, M>, Error> {
    match loads.iter().position(|n| !(n.is_finite() && *n > 0.0)) {
        Some(j) => Err(Error::InvalidArgument {
            what: "slip".into(),
            reason: format!(
                "the static load on the wheels of constraint {} is {} N: {what}",
                j + 1,
                loads[j]
            ),
        }),
        None => Ok(loads),
    }
}

/// A differential-drive axle with the centre of mass `a` ahead of it and a caster at `c`
/// (default `2a`, half the weight on the axle): the axle carries `m g (1 − a / c)`.
pub fn differential_drive_load(mass: f64, com_offset: f64, slip: &SlipSpec) -> f64 {
    if com_offset == 0.0 && slip.caster_offset.is_none() {
        return mass * slip.gravity;
    }
    let c = slip.caster_offset.unwrap_or(2.0 * com_offset);
    mass * slip.gravity * (1.0 - com_offset / c)
}

impl Vehicle<4, 2> for Car {
    type Output = SteeredLookAhead;
    fn output(&self, l: f64) -> Result<SteeredLookAhead, Error> {
        Ok(SteeredLookAhead::new(self, l)?)
    }
    fn state_names(&self) -> Vec<String> {
        ["x", "y", "theta", "phi", "v_r", "phi_dot"]
            .map(String::from)
            .to_vec()
    }
    fn input_names(&self) -> [&'static str; 2] {
        ["F", "tau_s"]
    }
    /// Rear axle `m g (ℓ − a)/ℓ`, front wheel `m g a/ℓ` (constraint rows 1, 2).
    fn static_loads(&self, slip: &SlipSpec) -> Result<SVector<f64, 2>, Error> {
        let p = self.params();
        let w = p.mass * slip.gravity;
        positive_loads(
            SVector::<f64, 2>::new(
                w * (1.0 - p.com_offset / p.wheelbase),
                w * p.com_offset / p.wheelbase,
            ),
            "the centre of mass must lie between the axles",
        )
    }
}

impl<const NT: usize, const NQ: usize, const M: usize> Vehicle<NQ, M> for NTrailer<NT, NQ, M> {
    type Output = TractorLookAhead<NQ>;
    fn output(&self, l: f64) -> Result<TractorLookAhead<NQ>, Error> {
        if !(l.is_finite() && l > 0.0) {
            return Err(Error::InvalidArgument {
                what: "look_ahead".into(),
                reason: format!("{l} must be finite and > 0"),
            });
        }
        Ok(self.look_ahead(l))
    }
    fn state_names(&self) -> Vec<String> {
        let mut n = vec!["x".to_string(), "y".into()];
        n.extend((0..=NT).map(|i| format!("theta{i}")));
        n.extend(["v0", "omega0"].map(String::from));
        n
    }
    fn input_names(&self) -> [&'static str; 2] {
        ["F", "tau"]
    }
    /// The tractor's axle as a differential drive ([`differential_drive_load`]); trailer `i`
    /// carries its own weight `m_i g` (centre of mass on its axle, hitched on-axle).
    fn static_loads(&self, slip: &SlipSpec) -> Result<SVector<f64, M>, Error> {
        let p = self.params();
        let mut loads = SVector::<f64, M>::zeros();
        loads[0] = differential_drive_load(p.tractor.mass, p.tractor.com_offset, slip);
        for (i, t) in p.trailers.iter().enumerate() {
            loads[1 + i] = t.mass * slip.gravity;
        }
        positive_loads(loads, "the caster must lie beyond the centre of mass")
    }
}

/// Calls `$body` with `$robot` bound to the typical tractor with `$n` trailers (1..=10) and the
/// const sizes `$nq`, `$m`, `$nx` in scope; another `$n` evaluates `$otherwise`.
#[macro_export]
macro_rules! with_trailers {
    ($n:expr, |$robot:ident, $nq:ident, $m:ident, $nx:ident| $body:expr, $otherwise:expr) => {{
        macro_rules! __one {
            ($nt:literal) => {{
                const $nq: usize = $nt + 3;
                const $m: usize = $nt + 1;
                const $nx: usize = $nt + 5;
                let $robot = $crate::robots::trailers::NTrailer::<$nt, $nq, $m>::typical();
                $body
            }};
        }
        match $n {
            1 => __one!(1),
            2 => __one!(2),
            3 => __one!(3),
            4 => __one!(4),
            5 => __one!(5),
            6 => __one!(6),
            7 => __one!(7),
            8 => __one!(8),
            9 => __one!(9),
            10 => __one!(10),
            _ => $otherwise,
        }
    }};
}
