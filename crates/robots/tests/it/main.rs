//! pfaff-robots' integration tests as one test binary (one link instead of one per file).
//! Each module was a test file of its own; `support/mutate.rs` (the fuzz mutations) stays at
//! its path, which the facade's `tests/it/fuzz_inputs.rs` includes too.

mod car;
mod constraint_forces;
mod full_vs_reduced;
mod fuzz_urdf;
mod mobile_manipulator;
mod multibody;
mod rolling;
mod sparse_engine;
mod trailers;
mod urdf;
mod urdf_corpus;
mod urdf_input;
mod urdf_reader;
mod wheeled;
mod wheeled_structured;
mod xacro;
