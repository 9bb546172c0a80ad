//! # pfaff-robots
//!
//! Robots for pfaff, each a set of trait impls of `pfaff-model`:
//!
//! * [`wmr`]: the differential-drive wheeled mobile robot of Shojaei et al. (ISME2010),
//!   eqs. (47)–(52), with the look-ahead output and its `θ` parametrizations.

pub mod wmr;
