//! `deftemplate-module`, `defrule-module`, `deffacts-module`, `defglobal-module`,
//! `deffunction-module` (the module a visible construct is defined in) and `undeffacts`,
//! `undefglobal` (one by name, or `*` for the current module's).

use clipsx_lang::diagnostic::ErrorId;
use clipsx_lang::Arity;
use clipsx_runtime::function::OnError;
use clipsx_runtime::modules::{bare_name, Portable};
use clipsx_runtime::{ArgTypes, Args, Environment, Eval, Registry, Types, Value};

pub fn install(r: &mut Registry) {
    for (function, kind) in [
        ("deftemplate-module", "deftemplate"),
        ("defrule-module", "defrule"),
        ("deffacts-module", "deffacts"),
        ("defglobal-module", "defglobal"),
        ("deffunction-module", "deffunction"),
    ] {
        r.strict_typed(
            function,
            Arity::exactly(1),
            ArgTypes::all(Types::SYMBOL),
            match kind {
                "deftemplate" => |e, a| module_of(e, a, "deftemplate"),
                "defrule" => |e, a| module_of(e, a, "defrule"),
                "deffacts" => |e, a| module_of(e, a, "deffacts"),
                "defglobal" => |e, a| module_of(e, a, "defglobal"),
                _ => |e, a| module_of(e, a, "deffunction"),
            },
        )
        .doc("the module the construct is defined in")
        .on_error(OnError::False);
    }
    r.strict_typed(
        "undeffacts",
        Arity::exactly(1),
        ArgTypes::all(Types::SYMBOL),
        |e, a| undefine(e, a, "deffacts"),
    )
    .doc("removes a deffacts (or every one of the current module for *)")
    .returns(Types::VOID);
    r.strict_typed(
        "undefglobal",
        Arity::exactly(1),
        ArgTypes::all(Types::SYMBOL),
        |e, a| undefine(e, a, "defglobal"),
    )
    .doc("removes a defglobal (or every one of the current module for *)")
    .returns(Types::VOID);
}

/// The key of the `kind` construct `name` written in the current module means.
fn key_of(env: &Environment, kind: &str, name: &str) -> Option<String> {
    match kind {
        "deftemplate" => env
            .find_template(name)
            .map(|id| env.templates().get(id).key.clone()),
        "defrule" => env.rule_key(name),
        "deffacts" => env.deffacts_key(name),
        "defglobal" => {
            // Only what the current module sees (global_key also finds any module's, for
            // code that runs in its caller's module).
            let exists = |k: &str| env.globals().get(k).is_some();
            env.modules()
                .resolve(Portable::Defglobal, name, &exists)
                .map(|k| k.into_owned())
        }
        _ => env.visible_deffunction(name).map(|k| k.into_owned()),
    }
}

/// `[PRNTUTIL1] Unable to find <kind> '<name>'.`, reported; evaluation goes on.
fn not_found(env: &mut Environment, kind: &str, name: &str) {
    let _ = env.error(
        ErrorId::new("PRNTUTIL", 1),
        format!("Unable to find {kind} '{name}'."),
    );
}

fn module_of(env: &mut Environment, args: &Args, kind: &str) -> Eval {
    let name = args.get(0).lexeme().unwrap_or("").to_string();
    let Some(key) = key_of(env, kind, &name) else {
        not_found(env, kind, &name);
        return Ok(Value::boolean(false));
    };
    let modules = env.modules();
    let module = modules.name(modules.module_of_key(&key)).to_string();
    Ok(Value::symbol(&module))
}

fn undefine(env: &mut Environment, args: &Args, kind: &str) -> Eval {
    let name = args.get(0).lexeme().unwrap_or("").to_string();
    let names: Vec<String> = if name == "*" {
        let modules = env.modules();
        let current = modules.current;
        let keys: Vec<String> = match kind {
            "deffacts" => env.deffacts().iter().map(|d| d.name.clone()).collect(),
            _ => env.globals().iter().map(|g| g.name.clone()).collect(),
        };
        keys.into_iter()
            .filter(|k| modules.module_of_key(k) == current)
            .map(|k| bare_name(&k).to_string())
            .collect()
    } else {
        vec![name]
    };
    for name in names {
        let removed = match kind {
            "deffacts" => env.undefine_deffacts(&name).then_some(true),
            _ => env.undefine_global(&name),
        };
        match removed {
            Some(true) => {}
            Some(false) => {
                let _ = env.error(
                    ErrorId::new("PRNTUTIL", 4),
                    format!("Unable to delete {kind} '{name}'."),
                );
            }
            None => not_found(env, kind, &name),
        }
    }
    Ok(Value::Void)
}
