//! The end-to-end tests, one binary (each test file would be a binary of
//! its own, compiled and linked apart): the figure pipeline run as a user
//! runs it, hostile parameter files, and the layering of every crate.
//!
//! `cargo test --release -p end-to-end --test e2e [name]`

mod figures_pipeline;
mod hostile_artifacts;
mod layering;
