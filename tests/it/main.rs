//! pfaff's integration tests as one test binary (one link instead of one per file: most of a
//! cold `cargo test` was compiling and linking 22 binaries here). Each module was a test file.

mod bicycle;
mod bicycle_sim;
mod common;
mod control_closed_form_step;
mod control_errors;
mod control_law;
mod dynamics_cli;
mod export;
mod fuzz_inputs;
mod generated_mm;
mod generated_step;
mod input_checks;
mod lambda_newton;
mod mm_cli;
mod model_ad_vs_closed_form;
mod model_elimination;
mod model_generalized_forces;
mod model_identities;
mod model_mechanical_engine;
mod model_no_alloc;
mod model_small_items;
mod outputs_cli;
mod outside_robot;
mod plot;
mod recommended_controller;
mod recorded;
mod robots_cli;
mod sim_experiment;
mod urdf_cli;
mod urdf_input_cli;
mod urdf_robot_cli;
mod urdf_warnings_cli;
mod wmr_reference_control;
mod wmr_reference_model;
