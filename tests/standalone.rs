//! The tests that need no renderer of this process's: the command line's (each a `senka`
//! process of its own) and the CPU-only ones (the BRDFs' integrals, geometry properties,
//! naga reading the shaders). One test binary, so that senka links once for all of them.
//! Each file is a module named after it: `cargo test --release --test standalone cli::`
//! runs tests/cli.rs.

mod common;
mod quadrature;

mod bench_cli;
mod brdf;
mod broken_pipe;
mod cli;
mod cli_ranges;
mod environment;
mod furnace;
mod geometry_properties;
mod model_cli;
mod model_mutations;
mod obj_recorded;
mod wgpu_naga;
