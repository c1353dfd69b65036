//! The clipsx function library: the CLIPS builtins, grouped by area. Each file registers its
//! functions in one `install` function; this file lists the files once.
//!
//! ```
//! let mut env = clipsx_stdlib::environment();
//! assert_eq!(env.eval_str("(+ 1 2)"), Some(clipsx_runtime::Value::Integer(3)));
//! ```

mod args;
mod console;
mod construct_admin;
mod constructs;
mod control;
mod error_code;
mod eval_build;
mod fact_files;
mod facts;
mod files;
mod format;
mod generics;
mod io;
mod library;
mod math;
mod memory;
mod misc;
mod modules;
mod multifield;
mod predicate;
mod settings;
mod streams;
mod string;
mod templates;
mod textpro;
mod trig;
mod watch_items;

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
    streams::install(registry);
    error_code::install(registry);
    math::install(registry);
    memory::install(registry);
    trig::install(registry);
    misc::install(registry);
    predicate::install(registry);
    string::install(registry);
    eval_build::install(registry);
    templates::install(registry);
    textpro::install(registry);
    multifield::install(registry);
    settings::install(registry);
    console::install(registry);
    constructs::install(registry);
    construct_admin::install(registry);
    generics::install(registry);
    watch_items::install(registry);
    modules::install(registry);
    library::install(registry);
    clipsx_rl::install(registry);
}

/// A new environment with the whole function library, writing to the process's streams.
pub fn environment() -> Environment {
    let mut env = Environment::new_raw();
    install(&mut env);
    env
}
