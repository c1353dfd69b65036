//! The clipsx function library: the CLIPS builtins, grouped by area. Each file registers its
//! functions in one `install` function; this file lists the files once.
//!
//! ```
//! let mut env = clipsx_stdlib::environment();
//! assert_eq!(env.eval_str("(+ 1 2)"), Some(clipsx_runtime::Value::Integer(3)));
//! ```

mod args;
mod console;
mod constructs;
mod control;
mod fact_files;
mod facts;
mod files;
mod format;
mod io;
mod math;
mod multifield;
mod predicate;
mod settings;
mod string;

use clipsx_runtime::Environment;

/// Installs every builtin into `env`.
pub fn install(env: &mut Environment) {
    let registry = env.functions_mut();
    control::install(registry);
    facts::install(registry);
    fact_files::install(registry);
    facts::install_agenda(registry);
    io::install(registry);
    format::install(registry);
    files::install(registry);
    math::install(registry);
    predicate::install(registry);
    string::install(registry);
    multifield::install(registry);
    settings::install(registry);
    console::install(registry);
    constructs::install(registry);
}

/// A new environment with the whole function library, writing to the process's streams.
pub fn environment() -> Environment {
    let mut env = Environment::new_raw();
    install(&mut env);
    env
}
