//! Construct commands: `ppdeftemplate`, `ppdefrule`, `ppdeffacts`, `ppdeffunction`,
//! `ppdefglobal`, `ppdefmodule`, `ppdefgeneric`: each prints the construct's text as it was
//! read (CLIPS's canonical layout).

use crate::args::lexeme;
use clipsx_lang::diagnostic::ErrorId;
use clipsx_lang::Arity;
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
    );
    r.strict_typed(
        "refresh",
        Arity::exactly(1),
        ArgTypes::all(Types::SYMBOL),
        refresh,
    );
    r.strict("rules", Arity::between(0, 1), |e, _| list(e, "defrule"));
    r.strict_typed(
        "matches",
        Arity::between(1, 2),
        ArgTypes::all(Types::SYMBOL),
        matches,
    );
    r.strict("list-defrules", Arity::between(0, 1), |e, _| {
        list(e, "defrule")
    });
    r.strict("list-deftemplates", Arity::between(0, 1), |e, _| {
        list(e, "deftemplate")
    });
    r.strict("list-deffacts", Arity::between(0, 1), |e, _| {
        list(e, "deffacts")
    });
    r.strict("list-deffunctions", Arity::between(0, 1), |e, _| {
        list(e, "deffunction")
    });
    r.strict("list-defglobals", Arity::between(0, 1), |e, _| {
        list(e, "defglobal")
    });
    r.strict("get-defrule-list", Arity::between(0, 1), |e, _| {
        names_value(e, "defrule")
    });
    r.strict("get-deftemplate-list", Arity::between(0, 1), |e, _| {
        names_value(e, "deftemplate")
    });
    r.strict("get-deffacts-list", Arity::between(0, 1), |e, _| {
        names_value(e, "deffacts")
    });
    r.strict("get-deffunction-list", Arity::between(0, 1), |e, _| {
        names_value(e, "deffunction")
    });
    r.strict("get-defglobal-list", Arity::between(0, 1), |e, _| {
        names_value(e, "defglobal")
    });
    r.strict("ppdeftemplate", Arity::between(1, 2), |e, a| {
        pretty_print(e, a, "deftemplate")
    });
    r.strict("ppdefrule", Arity::between(1, 2), |e, a| {
        pretty_print(e, a, "defrule")
    });
    r.strict("ppdeffacts", Arity::between(1, 2), |e, a| {
        pretty_print(e, a, "deffacts")
    });
    r.strict("ppdeffunction", Arity::between(1, 2), |e, a| {
        pretty_print(e, a, "deffunction")
    });
    r.strict("ppdefglobal", Arity::between(1, 2), |e, a| {
        pretty_print(e, a, "defglobal")
    });
    r.strict("ppdefmodule", Arity::between(1, 2), |e, a| {
        pretty_print(e, a, "defmodule")
    });
    r.strict("ppdefgeneric", Arity::between(1, 2), |e, a| {
        pretty_print(e, a, "defgeneric")
    });
}

/// The stored text of the construct `kind` called `name` (a `MODULE::` prefix is allowed).
fn pretty_text(env: &Environment, kind: &str, name: &str) -> Option<String> {
    let bare = name.rsplit_once("::").map_or(name, |(_, n)| n);
    match kind {
        "deftemplate" => env
            .templates()
            .by_name(bare)
            .filter(|t| !t.implied)
            .map(|t| t.pretty.clone()),
        "defrule" => env.rules().get(bare).map(|c| c.pretty.clone()),
        "deffacts" => env.deffacts().get(bare).map(|c| c.pretty.clone()),
        "deffunction" => env.deffunctions().get(bare).map(|c| c.pretty.clone()),
        "defglobal" => env.globals().get(bare).map(|g| g.pretty.clone()),
        "defmodule" => env.module_defs().get(name).map(|c| c.pretty.clone()),
        "defgeneric" => env.generics().get(bare).map(|c| c.pretty.clone()),
        _ => None,
    }
}

fn pretty_print(env: &mut Environment, args: &Args, kind: &str) -> Eval {
    let name = lexeme(env, args, 0, "symbol, string, or instance name")?.to_string();
    match pretty_text(env, kind, &name) {
        Some(text) => {
            let text = if text.ends_with('\n') {
                text
            } else {
                format!("{text}\n")
            };
            env.write("stdout", &text);
            Ok(Value::Void)
        }
        None => Err(not_found(env, kind, &name)),
    }
}

/// The names of the constructs of one kind, in definition order (templates include the
/// implied ones of ordered facts, as CLIPS lists them).
fn names(env: &Environment, kind: &str) -> Vec<String> {
    match kind {
        "defrule" => env.rules().iter().map(|c| c.name.clone()).collect(),
        "deftemplate" => env.templates().all().map(|t| t.name.clone()).collect(),
        "deffacts" => env.deffacts().iter().map(|c| c.name.clone()).collect(),
        "deffunction" => env.deffunctions().iter().map(|c| c.name.clone()).collect(),
        "defglobal" => env.globals().iter().map(|g| g.name.clone()).collect(),
        _ => Vec::new(),
    }
}

/// `(list-defrules)` and friends: one name a line, then the count (nothing when empty).
fn list(env: &mut Environment, kind: &str) -> Eval {
    let names = names(env, kind);
    if !names.is_empty() {
        let mut text: String = names.iter().map(|n| format!("{n}\n")).collect();
        let plural = if names.len() == 1 { "" } else { "s" };
        text.push_str(&format!("For a total of {} {kind}{plural}.\n", names.len()));
        env.write("stdout", &text);
    }
    Ok(Value::Void)
}

fn names_value(env: &mut Environment, kind: &str) -> Eval {
    let values = names(env, kind).iter().map(|n| Value::symbol(n)).collect();
    Ok(Value::Multifield(Multifield::new(values)))
}

/// `(undefrule <name>)` or `(undefrule *)`.
fn undefrule(env: &mut Environment, args: &Args) -> Eval {
    let name = args.get(0).lexeme().unwrap_or("").to_string();
    if name == "*" {
        for rule in names(env, "defrule") {
            env.undefine_rule(&rule);
        }
        return Ok(Value::Void);
    }
    if !env.undefine_rule(&name) {
        return Err(not_found(env, "defrule", &name));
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
