//! clipsx: a CLIPS 6.4-compatible rules engine, embeddable in Rust.
//!
//! ```
//! let mut env = clipsx::Environment::new();
//! env.load_source(
//!     std::sync::Arc::new(clipsx::lang::SourceFile::new("demo.clp", "(deffunction twice (?x) (* 2 ?x))")),
//!     false,
//! );
//! assert_eq!(env.eval_str("(twice 21)"), Some(clipsx::Value::Integer(42)));
//! ```
//!
//! The pieces, each its own crate: [`lang`] reads CLIPS text (tokens, AST, diagnostics),
//! [`runtime`] holds the environment and evaluates, [`stdlib`] is the function library.

pub use clipsx_lang as lang;
pub use clipsx_runtime as runtime;
pub use clipsx_stdlib as stdlib;

pub use clipsx_runtime::{Environment as RawEnvironment, Value};

/// The front door: an environment with the whole function library installed.
pub struct Environment;

impl Environment {
    #[allow(clippy::new_ret_no_self)]
    pub fn new() -> clipsx_runtime::Environment {
        clipsx_stdlib::environment()
    }
}
