//! The clipsx runtime: an [`Environment`] that reads constructs and commands, keeps their
//! definitions, evaluates expressions and writes all output through its router.
//!
//! The runtime has no functions of its own; the function library (`clipsx-stdlib`) installs
//! them. The fact base, the Rete matcher and the agenda come with the engine issue.

pub mod agenda;
mod arg_vecs;
pub mod atomic_write;
mod compilations;
pub mod define;
pub mod engine;
pub mod env;
pub mod eval;
pub mod facts;
pub mod files;
mod focus;
mod frame;
pub mod function;
pub mod generic;
mod generic_checks;
pub mod generic_watch;
mod global_hints;
mod id_hash;
pub mod interrupt;
pub mod limits;
pub mod load;
pub mod memory;
pub mod modules;
pub mod procedure;
mod query;
pub mod random;
pub mod references;
pub mod reported;
pub mod rete;
pub mod router;
mod rule_constraints;
pub mod settings;
mod spare;
mod statistics;
pub mod tms;
pub mod value;

pub use env::Environment;
pub use eval::{Eval, Frame, Unwind};
pub use function::{ArgTypes, ArgValues, Args, Registry, Types};
pub use interrupt::InterruptHandle;
pub use load::BatchMode;
pub use value::{Multifield, Value};
