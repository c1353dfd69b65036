//! Libraries written in `.clp` and shipped inside clipsx: `(require goal-reasoning)` loads
//! one (once per environment), whatever the working directory.

use clipsx_lang::diagnostic::ErrorId;
use clipsx_lang::{Arity, SourceFile};
use clipsx_runtime::{ArgTypes, Args, Environment, Eval, Registry, Types, Value};
use std::sync::Arc;

/// A library: its name, a deffunction it defines (present once it is loaded), and its files
/// in load order.
struct Library {
    name: &'static str,
    marker: &'static str,
    files: &'static [(&'static str, &'static str)],
}

const LIBRARIES: &[Library] = &[Library {
    name: "goal-reasoning",
    marker: "goal-select-next",
    files: &[
        ("templates.clp", include_str!("../clp/templates.clp")),
        ("clock.clp", include_str!("../clp/clock.clp")),
        ("domain.clp", include_str!("../clp/domain.clp")),
        ("goals.clp", include_str!("../clp/goals.clp")),
        ("plans.clp", include_str!("../clp/plans.clp")),
        ("goal-trees.clp", include_str!("../clp/goal-trees.clp")),
    ],
}];

pub fn install(r: &mut Registry) {
    r.strict_typed(
        "require",
        Arity::exactly(1),
        ArgTypes::all(Types::LEXEME),
        require,
    )
    .doc(
        "loads a library shipped with clipsx (goal-reasoning) unless already loaded; TRUE if it is",
    );
}

/// The names of the shipped libraries.
pub fn library_names() -> impl Iterator<Item = &'static str> {
    LIBRARIES.iter().map(|l| l.name)
}

fn require(env: &mut Environment, args: &Args) -> Eval {
    let name = args.get(0).lexeme().unwrap_or("");
    let Some(library) = LIBRARIES.iter().find(|l| l.name == name) else {
        let known: Vec<&str> = library_names().collect();
        return Err(env.error(
            ErrorId::CLIPSX_UNKNOWN_LIBRARY,
            format!(
                "There is no library called '{name}' (clipsx ships: {}).",
                known.join(", ")
            ),
        ));
    };
    if env.deffunction_key(library.marker).is_some() {
        return Ok(Value::boolean(true));
    }
    // The library's constructs go into MAIN, whatever module requires it.
    let module = env.modules().current;
    env.set_current_module(clipsx_runtime::modules::ModuleId::MAIN);
    let mut ok = true;
    for (file, text) in library.files {
        let source = SourceFile::new(format!("{}/{file}", library.name), *text);
        ok &= env.load_source(Arc::new(source), false);
    }
    env.set_current_module(module);
    Ok(Value::boolean(ok))
}
