//! clipsx: a CLIPS 6.4-compatible rules engine, embeddable in Rust.
//!
//! ```
//! use clipsx::runtime::{router::SharedCapture, ArgTypes, Types, Value};
//! use clipsx::lang::Arity;
//!
//! let mut env = clipsx::Environment::new();
//! // Capture what the program prints instead of writing to the process's stdout.
//! let out = SharedCapture::default();
//! env.set_output(Box::new(out.clone()));
//!
//! // A host function, callable from rules, with its arity and argument types checked.
//! env.add_function("double", Arity::exactly(1), ArgTypes::all(Types::INTEGER), |_, args| {
//!     match args.get(0) {
//!         Value::Integer(i) => Ok(Value::Integer(i * 2)),
//!         _ => unreachable!("the engine checked the type"),
//!     }
//! });
//!
//! assert!(env.load_str(
//!     "(deftemplate reading (slot sensor) (slot value))
//!      (defrule report (reading (sensor ?s) (value ?v&:(> ?v 10)))
//!         => (printout t ?s \" high: \" (double ?v) crlf))",
//! ));
//! env.reset();
//! env.eval_str("(assert (reading (sensor s1) (value 21)) (reading (sensor s2) (value 3)))");
//! assert_eq!(env.run(None), 1);
//! assert_eq!(out.take(), "s1 high: 42\n");
//!
//! // Facts and their slots, from Rust.
//! let first = env.facts().iter().next().unwrap().id;
//! assert_eq!(env.fact_relation(first), Some("reading"));
//! assert_eq!(env.fact_slot(first, "value"), Some(Value::Integer(21)));
//! ```
//!
//! The pieces, each its own crate: [`lang`] reads CLIPS text (tokens, AST, diagnostics),
//! [`runtime`] holds the environment (facts, matcher, agenda, evaluator), [`stdlib`] is the
//! function library. An environment is `Send`: many can run on many threads.

pub use clipsx_lang as lang;
pub use clipsx_rl as rl;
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

#[cfg(test)]
mod tests {
    #[test]
    fn environments_run_on_many_threads() {
        fn assert_send<T: Send>() {}
        assert_send::<clipsx_runtime::Environment>();
        let handles: Vec<_> = (0..4)
            .map(|i| {
                std::thread::spawn(move || {
                    let mut env = super::Environment::new();
                    env.set_output(Box::new(clipsx_runtime::router::Capture::default()));
                    env.load_str("(defrule r (n ?x) => (assert (m (* ?x 2))))");
                    env.eval_str(&format!("(assert (n {i}))"));
                    env.run(None);
                    env.facts().len()
                })
            })
            .collect();
        for h in handles {
            assert_eq!(h.join().unwrap(), 2);
        }
    }
}
