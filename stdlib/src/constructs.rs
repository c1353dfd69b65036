//! Construct commands: `ppdeftemplate`, `ppdefrule`, `ppdeffacts`, `ppdeffunction`,
//! `ppdefglobal`, `ppdefmodule`, `ppdefgeneric`: each prints the construct's text as it was
//! read (CLIPS's canonical layout).

use crate::args::lexeme;
use clipsx_lang::diagnostic::ErrorId;
use clipsx_lang::Arity;
use clipsx_runtime::{Args, Environment, Eval, Registry, Value};

pub fn install(r: &mut Registry) {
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
        "deftemplate" => env.templates().by_name(bare).filter(|t| !t.implied).map(|t| t.pretty.clone()),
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
        None => Err(env.error(
            ErrorId::new("PRNTUTIL", 1),
            format!("Unable to find {kind} '{name}'."),
        )),
    }
}
