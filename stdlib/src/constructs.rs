//! Construct commands (and `undeffunction`): `ppdeftemplate`, `ppdefrule`, `ppdeffacts`, `ppdeffunction`,
//! `ppdefglobal`, `ppdefmodule`, `ppdefgeneric`: each prints the construct's text as it was
//! read (CLIPS's canonical layout).

use crate::modules::{scope, Scope};
use clipsx_lang::diagnostic::ErrorId;
use clipsx_lang::Arity;
use clipsx_runtime::function::OnError;
use clipsx_runtime::modules::{bare_name, ModuleId, Portable};
use clipsx_runtime::rete::matches::Verbosity;
use clipsx_runtime::{
    ArgTypes, Args, Environment, Eval, Multifield, Registry, Types, Unwind, Value,
};

pub fn install(r: &mut Registry) {
    r.strict_typed(
        "undefrule",
        Arity::exactly(1),
        ArgTypes::all(Types::SYMBOL),
        undefrule,
    )
    .returns(Types::VOID);
    r.strict_typed(
        "undeffunction",
        Arity::exactly(1),
        ArgTypes::all(Types::SYMBOL),
        undeffunction,
    )
    .returns(Types::VOID);
    r.strict_typed(
        "refresh",
        Arity::exactly(1),
        ArgTypes::all(Types::SYMBOL),
        refresh,
    )
    .returns(Types::VOID);
    r.strict("rules", Arity::between(0, 1), |e, a| list(e, a, "defrule"))
        .returns(Types::VOID);
    r.strict_typed(
        "matches",
        Arity::between(1, 2),
        ArgTypes::all(Types::SYMBOL),
        matches,
    )
    .on_error(OnError::False);
    r.strict("list-defrules", Arity::between(0, 1), |e, a| {
        list(e, a, "defrule")
    })
    .returns(Types::VOID);
    r.strict("list-deftemplates", Arity::between(0, 1), |e, a| {
        list(e, a, "deftemplate")
    })
    .returns(Types::VOID);
    r.strict("list-deffacts", Arity::between(0, 1), |e, a| {
        list(e, a, "deffacts")
    })
    .returns(Types::VOID);
    r.strict("list-deffunctions", Arity::between(0, 1), |e, a| {
        list(e, a, "deffunction")
    })
    .returns(Types::VOID);
    r.strict("list-defglobals", Arity::between(0, 1), |e, a| {
        list(e, a, "defglobal")
    })
    .returns(Types::VOID);
    r.strict("list-defgenerics", Arity::between(0, 1), |e, a| {
        list(e, a, "defgeneric")
    })
    .returns(Types::VOID);
    r.strict("get-defgeneric-list", Arity::between(0, 1), |e, a| {
        names_value(e, a, "defgeneric")
    })
    .on_error(OnError::EmptyMultifield)
    .returns(Types::MULTIFIELD);
    r.strict("show-defglobals", Arity::between(0, 1), show_defglobals)
        .doc("prints the values of a module's globals (the current module's, or all for *)")
        .returns(Types::VOID);
    r.strict("get-defrule-list", Arity::between(0, 1), |e, a| {
        names_value(e, a, "defrule")
    })
    .on_error(OnError::EmptyMultifield)
    .returns(Types::MULTIFIELD);
    r.strict("get-deftemplate-list", Arity::between(0, 1), |e, a| {
        names_value(e, a, "deftemplate")
    })
    .on_error(OnError::EmptyMultifield)
    .returns(Types::MULTIFIELD);
    r.strict("get-deffacts-list", Arity::between(0, 1), |e, a| {
        names_value(e, a, "deffacts")
    })
    .on_error(OnError::EmptyMultifield)
    .returns(Types::MULTIFIELD);
    r.strict("get-deffunction-list", Arity::between(0, 1), |e, a| {
        names_value(e, a, "deffunction")
    })
    .on_error(OnError::EmptyMultifield)
    .returns(Types::MULTIFIELD);
    r.strict("get-defglobal-list", Arity::between(0, 1), |e, a| {
        names_value(e, a, "defglobal")
    })
    .on_error(OnError::EmptyMultifield)
    .returns(Types::MULTIFIELD);
    r.strict("ppdeftemplate", Arity::between(1, 2), |e, a| {
        pretty_print(e, a, "deftemplate")
    })
    .returns(Types::LEXEME.or(Types::INSTANCE_NAME));
    r.strict("ppdefrule", Arity::between(1, 2), |e, a| {
        pretty_print(e, a, "defrule")
    })
    .returns(Types::LEXEME.or(Types::INSTANCE_NAME));
    r.strict("ppdeffacts", Arity::between(1, 2), |e, a| {
        pretty_print(e, a, "deffacts")
    })
    .returns(Types::LEXEME.or(Types::INSTANCE_NAME));
    r.strict("ppdeffunction", Arity::between(1, 2), |e, a| {
        pretty_print(e, a, "deffunction")
    })
    .returns(Types::LEXEME.or(Types::INSTANCE_NAME));
    r.strict("ppdefglobal", Arity::between(1, 2), |e, a| {
        pretty_print(e, a, "defglobal")
    })
    .returns(Types::LEXEME.or(Types::INSTANCE_NAME));
    r.strict("ppdefmodule", Arity::between(1, 2), |e, a| {
        pretty_print(e, a, "defmodule")
    })
    .returns(Types::VOID);
    r.strict("ppdefgeneric", Arity::between(1, 2), |e, a| {
        pretty_print(e, a, "defgeneric")
    })
    .returns(Types::LEXEME.or(Types::INSTANCE_NAME));
}

/// The key of the construct `kind` a name written in the current module means: rules and
/// deffacts belong to one module, the other kinds may be imported.
fn construct_key(env: &Environment, kind: &str, written: &str) -> Option<String> {
    let modules = env.modules();
    let local = |exists: &dyn Fn(&str) -> bool| {
        let (module, name) = modules.split(written)?;
        let key = modules.key(module, name);
        exists(&key).then(|| key.into_owned())
    };
    // A command may name any module's construct: `MOD::name` needs no export.
    let imported = |portable, exists: &dyn Fn(&str) -> bool| {
        if written.contains("::") {
            return local(exists);
        }
        modules
            .resolve(portable, written, exists)
            .map(|k| k.into_owned())
    };
    match kind {
        "deftemplate" => imported(Portable::Deftemplate, &|k| {
            env.templates().by_name(k).is_some_and(|t| !t.implied)
        }),
        "defrule" => local(&|k| env.rules().get(k).is_some()),
        "deffacts" => local(&|k| env.deffacts().get(k).is_some()),
        "deffunction" => imported(Portable::Deffunction, &|k| {
            env.deffunctions().get(k).is_some()
        }),
        "defglobal" => imported(Portable::Defglobal, &|k| env.globals().get(k).is_some()),
        "defgeneric" => imported(Portable::Defgeneric, &|k| env.generics().get(k).is_some()),
        _ => None,
    }
}

/// The stored text of the construct `kind` called `name` (a `MODULE::` prefix is allowed).
fn pretty_text(env: &Environment, kind: &str, name: &str) -> Option<String> {
    if kind == "defmodule" {
        let modules = env.modules();
        return modules.id(name).map(|id| modules.get(id).pretty.clone());
    }
    let key = construct_key(env, kind, name)?;
    match kind {
        "deftemplate" => env.templates().by_name(&key).map(|t| t.pretty.clone()),
        "defrule" => env.rules().get(&key).map(|c| c.pretty.clone()),
        "deffacts" => env.deffacts().get(&key).map(|c| c.pretty.clone()),
        "deffunction" => env.deffunctions().get(&key).map(|c| c.pretty.clone()),
        "defglobal" => env.globals().get(&key).map(|g| g.pretty.clone()),
        "defgeneric" => env.generics().get(&key).map(|c| c.pretty.clone()),
        _ => None,
    }
}

fn pretty_print(env: &mut Environment, args: &Args, kind: &str) -> Eval {
    // CLIPS takes a symbol only (a string or instance name is a type error).
    let Value::Symbol(name) = args.get(0) else {
        return Err(env.type_error(args, 0, "symbol"));
    };
    let name = name.to_string();
    match pretty_text(env, kind, &name) {
        Some(text) => {
            // A construct defined under conserve-mem has no text: nothing is printed.
            let text = if text.is_empty() || text.ends_with('\n') {
                text
            } else {
                format!("{text}\n")
            };
            pretty_output(env, args, 1, text)
        }
        None => Err(not_found(env, kind, &name)),
    }
}

/// Where a `ppdef*` command's text goes: its optional logical name argument `i` (the console
/// without one); for `nil`, the text is the command's value instead, as in CLIPS.
pub(crate) fn pretty_output(env: &mut Environment, args: &Args, i: usize, text: String) -> Eval {
    if args.values.len() <= i {
        env.write("stdout", &text);
        return Ok(Value::Void);
    }
    match crate::io::output_name(env, args, i)? {
        Some(None) => Ok(Value::string(&text)),
        Some(Some(router)) => {
            env.write(&router, &text);
            Ok(Value::Void)
        }
        // An unknown logical name is reported (ROUTER1) and the command has no value.
        None => Ok(Value::Void),
    }
}

/// The keys of the constructs of one kind, in definition order (templates include the
/// implied ones of ordered facts, as CLIPS lists them).
fn keys(env: &Environment, kind: &str) -> Vec<String> {
    match kind {
        "defrule" => env.rules().iter().map(|c| c.name.clone()).collect(),
        "deftemplate" => env.templates().all().map(|t| t.key.clone()).collect(),
        "deffacts" => env.deffacts().iter().map(|c| c.name.clone()).collect(),
        "deffunction" => env.deffunctions().iter().map(|c| c.name.clone()).collect(),
        "defglobal" => env.globals().iter().map(|g| g.name.clone()).collect(),
        "defgeneric" => env.generics().iter().map(|g| g.name.clone()).collect(),
        _ => Vec::new(),
    }
}

/// The keys of the constructs of one kind in `module`, in definition order.
pub(crate) fn keys_in(env: &Environment, kind: &str, module: ModuleId) -> Vec<String> {
    let modules = env.modules();
    keys(env, kind)
        .into_iter()
        .filter(|k| modules.module_of_key(k) == module)
        .collect()
}

/// The bare names of the constructs of one kind in `module`, in definition order.
fn names_in(env: &Environment, kind: &str, module: ModuleId) -> Vec<String> {
    keys_in(env, kind, module)
        .iter()
        .map(|k| bare_name(k).to_string())
        .collect()
}

/// `(list-defrules [module | *])` and friends: one name a line, grouped by module for `*`,
/// then the count (nothing when empty).
fn list(env: &mut Environment, args: &Args, kind: &str) -> Eval {
    let mut text = String::new();
    let mut count = 0;
    match scope(env, args)? {
        Scope::One(module) => {
            for name in names_in(env, kind, module) {
                text.push_str(&format!("{name}\n"));
                count += 1;
            }
        }
        Scope::All => {
            let modules = module_names(env);
            for (id, module) in modules {
                text.push_str(&format!("{module}:\n"));
                for name in names_in(env, kind, id) {
                    text.push_str(&format!("   {name}\n"));
                    count += 1;
                }
            }
        }
    }
    if count > 0 {
        let plural = if count == 1 || kind == "deffacts" {
            ""
        } else {
            "s"
        };
        text.push_str(&format!("For a total of {count} {kind}{plural}.\n"));
    }
    env.write("stdout", &text);
    Ok(Value::Void)
}

/// `(show-defglobals [module | *])`: `?*name* = value`, one a line.
fn show_defglobals(env: &mut Environment, args: &Args) -> Eval {
    let line = |env: &Environment, key: &str, indent: &str| {
        let value = env
            .globals()
            .get(key)
            .map(|g| g.value.print_form().to_string());
        format!(
            "{indent}?*{}* = {}\n",
            bare_name(key),
            value.unwrap_or_default()
        )
    };
    let mut text = String::new();
    match scope(env, args)? {
        Scope::One(module) => {
            for key in keys_in(env, "defglobal", module) {
                text.push_str(&line(env, &key, ""));
            }
        }
        Scope::All => {
            let modules = module_names(env);
            for (id, module) in modules {
                text.push_str(&format!("{module}:\n"));
                for key in keys_in(env, "defglobal", id) {
                    text.push_str(&line(env, &key, "   "));
                }
            }
        }
    }
    env.write("stdout", &text);
    Ok(Value::Void)
}

/// `(get-defrule-list [module | *])` and friends: bare names of one module, or every
/// construct's qualified name for `*`.
fn names_value(env: &mut Environment, args: &Args, kind: &str) -> Eval {
    let names: Vec<String> = match scope(env, args) {
        Ok(Scope::One(module)) => names_in(env, kind, module),
        Ok(Scope::All) => {
            let modules = env.modules();
            let mut keys = keys(env, kind);
            keys.sort_by_key(|k| modules.module_of_key(k));
            keys.iter()
                .map(|k| {
                    let module = modules.name(modules.module_of_key(k));
                    format!("{module}::{}", bare_name(k))
                })
                .collect()
        }
        // CLIPS reports a bad module name and goes on with an empty list.
        Err(_) => Vec::new(),
    };
    let values = names.iter().map(|n| Value::symbol(n)).collect();
    Ok(Value::Multifield(Multifield::new(values)))
}

/// `(undefrule <name>)` or `(undefrule *)`.
fn undefrule(env: &mut Environment, args: &Args) -> Eval {
    let name = args.get(0).lexeme().unwrap_or("").to_string();
    if name == "*" {
        for rule in keys(env, "defrule") {
            env.undefine_rule(&rule);
        }
        return Ok(Value::Void);
    }
    if !env.undefine_rule(&name) {
        return Err(not_found(env, "defrule", &name));
    }
    Ok(Value::Void)
}

/// `(undeffunction <name> | *)`: a running deffunction is reported and kept, and
/// evaluation goes on, as in CLIPS.
fn undeffunction(env: &mut Environment, args: &Args) -> Eval {
    let name = args.get(0).lexeme().unwrap_or("").to_string();
    let names = if name == "*" {
        names_in(env, "deffunction", env.modules().current)
    } else {
        vec![name]
    };
    for name in names {
        match env.undefine_deffunction(&name) {
            Some(true) => {}
            Some(false) => {
                let _ = env.error(
                    ErrorId::new("PRNTUTIL", 4),
                    format!("Unable to delete deffunction '{name}'."),
                );
            }
            None => return Err(not_found(env, "deffunction", &name)),
        }
    }
    Ok(Value::Void)
}

/// `(matches <rule> [verbose | succinct | terse])`: prints the rule's matches and returns
/// the counts of pattern matches, partial matches and activations.
fn matches(env: &mut Environment, args: &Args) -> Eval {
    let name = args.get(0).lexeme().unwrap_or("").to_string();
    let verbosity = match args.values.get(1).and_then(Value::lexeme) {
        None | Some("verbose") => Verbosity::Verbose,
        Some("succinct") => Verbosity::Succinct,
        Some("terse") => Verbosity::Terse,
        Some(_) => {
            // CLIPS reports the error and goes on with FALSE as the value.
            env.type_error(args, 1, "symbol with value verbose, succinct, or terse");
            return Ok(Value::boolean(false));
        }
    };
    match env.print_matches(&name, verbosity) {
        Some(c) => Ok(Value::Multifield(Multifield::new(vec![
            Value::Integer(c.patterns),
            Value::Integer(c.partial),
            Value::Integer(c.activations),
        ]))),
        None => {
            // CLIPS reports it and goes on with FALSE as the value.
            not_found(env, "defrule", &name);
            Ok(Value::boolean(false))
        }
    }
}

/// `(refresh <rule>)`.
fn refresh(env: &mut Environment, args: &Args) -> Eval {
    let name = args.get(0).lexeme().unwrap_or("").to_string();
    if !env.refresh_rule(&name) {
        return Err(not_found(env, "defrule", &name));
    }
    Ok(Value::Void)
}

/// `[PRNTUTIL1]`: no construct of this kind has that name.
fn not_found(env: &mut Environment, kind: &str, name: &str) -> Unwind {
    env.error(
        ErrorId::new("PRNTUTIL", 1),
        format!("Unable to find {kind} '{name}'."),
    )
}

/// Every module with its name, in definition order (owned, so the environment can be used
/// while walking them).
fn module_names(env: &Environment) -> Vec<(ModuleId, String)> {
    env.modules()
        .iter()
        .map(|(id, m)| (id, m.name.clone()))
        .collect()
}
