//! The clipsx runtime: an [`Environment`] that reads constructs and commands, keeps their
//! definitions, evaluates expressions and writes all output through its router.
//!
//! The runtime has no functions of its own; the function library (`clipsx-stdlib`) installs
//! them. The fact base, the Rete matcher and the agenda come with the engine issue.

pub mod agenda;
pub mod define;
pub mod engine;
pub mod env;
pub mod eval;
pub mod facts;
mod focus;
pub mod function;
pub mod generic;
pub mod load;
pub mod modules;
pub mod random;
pub mod rete;
pub mod router;
mod spare;
pub mod tms;
pub mod value;

pub use env::Environment;
pub use eval::{Eval, Frame, Unwind};
pub use function::{ArgTypes, Args, Registry, Types};
pub use load::BatchMode;
pub use value::{Multifield, Value};
