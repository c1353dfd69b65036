//! `(list-watch-items [<item> [<name>...]])`: every watch item and its state, or one item's
//! state and, for the items that watch constructs, each construct's flag by module.
//! clipsx keeps per-construct flags for deffunctions, generic functions and methods only;
//! the others' constructs show their item's flag, which is what CLIPS shows unless a construct was
//! watched by name. (As CLIPS does, rules show their activations flag for both items.)

use crate::constructs::keys_in;
use clipsx_lang::diagnostic::ErrorId;
use clipsx_lang::Arity;
use clipsx_runtime::generic::Method;
use clipsx_runtime::modules::bare_name;
use clipsx_runtime::{ArgTypes, Args, Environment, Eval, Registry, Types, Value};

const ITEMS: &[&str] = &[
    "facts",
    "instances",
    "slots",
    "rules",
    "activations",
    "messages",
    "message-handlers",
    "generic-functions",
    "methods",
    "deffunctions",
    "compilations",
    "statistics",
    "globals",
    "focus",
];

pub fn install(r: &mut Registry) {
    r.strict_typed(
        "list-watch-items",
        Arity::ANY,
        ArgTypes {
            default: Types::SYMBOL.or(Types::INTEGER),
            each: &[Types::SYMBOL],
        },
        list_watch_items,
    )
    .doc("prints the watch items' states, or one item's and its constructs'")
    .returns(Types::VOID);
}

fn on_off(on: bool) -> &'static str {
    if on {
        "on"
    } else {
        "off"
    }
}

/// The state of a watch item (COOL's are always off: clipsx has no COOL yet).
fn item_state(env: &mut Environment, item: &str) -> bool {
    let w = *env.watch_mut();
    match item {
        "facts" => w.facts,
        "rules" => w.rules,
        "activations" => w.activations,
        "generic-functions" => w.generic_functions,
        "methods" => w.methods,
        "deffunctions" => w.deffunctions,
        "compilations" => w.compilations,
        "statistics" => w.statistics,
        "globals" => w.globals,
        "focus" => w.focus,
        _ => false,
    }
}

/// The construct kind whose constructs an item lists, if it lists any.
fn construct_kind(item: &str) -> Option<&'static str> {
    Some(match item {
        "facts" => "deftemplate",
        "rules" | "activations" => "defrule",
        "generic-functions" | "methods" => "defgeneric",
        "deffunctions" => "deffunction",
        "globals" => "defglobal",
        _ => return None,
    })
}

/// The lines for the generic `key` under `item`: the generic's flag, or each method's.
fn generic_lines(env: &Environment, item: &str, key: &str) -> Vec<String> {
    let Some(methods) = env.generic_methods(key) else {
        return Vec::new();
    };
    let name = bare_name(key);
    if item == "generic-functions" {
        return vec![format!("{name} = {}", on_off(methods.traces.generic))];
    }
    methods
        .list
        .iter()
        .map(|m| {
            let on = methods.traces.methods.contains(&m.index);
            format!("{} = {}", method_line(name, m), on_off(on))
        })
        .collect()
}

/// `name 2  (INTEGER)`: a method as list-watch-items shows it.
fn method_line(name: &str, m: &Method) -> String {
    let described = clipsx_runtime::generic::describe_method(name, m);
    described.replacen(" #", " ", 1)
}

fn list_watch_items(env: &mut Environment, args: &Args) -> Eval {
    let Some(item) = args
        .values
        .first()
        .map(|v| v.lexeme().unwrap_or("").to_string())
    else {
        let mut text = String::new();
        for item in ITEMS {
            let state = item_state(env, item);
            text.push_str(&format!("{item} = {}\n", on_off(state)));
        }
        env.write("stdout", &text);
        return Ok(Value::Void);
    };
    if !ITEMS.contains(&item.as_str()) {
        return Err(env.error(
            ErrorId::new("ARGACCES", 2),
            "Function 'list-watch-items' expected argument #1 to be of type 'watchable symbol'.",
        ));
    }
    let state = item_state(env, &item);
    let Some(kind) = construct_kind(&item) else {
        if args.values.len() > 1 {
            return Err(env.error(
                ErrorId::new("ARGACCES", 1),
                "Function 'list-watch-items' expected exactly 1 argument.",
            ));
        }
        env.write("stdout", &format!("{item} = {}\n", on_off(state)));
        return Ok(Value::Void);
    };
    let flag = match item.as_str() {
        "rules" => item_state(env, "activations"),
        _ => state,
    };
    let lines_of = |env: &Environment, key: &str| -> Vec<String> {
        if kind == "defgeneric" {
            generic_lines(env, &item, key)
        } else if kind == "deffunction" {
            let on = env.deffunction_traced(key);
            vec![format!("{} = {}", bare_name(key), on_off(on))]
        } else {
            vec![format!("{} = {}", bare_name(key), on_off(flag))]
        }
    };
    let mut text = format!("{item} = {}\n", on_off(state));
    if args.values.len() > 1 {
        for (i, v) in args.values.iter().enumerate().skip(1) {
            let name = v.lexeme().unwrap_or("");
            let key = match kind {
                "defgeneric" => env.visible_generic(name).map(|k| k.into_owned()),
                _ => {
                    let current = env.modules().current;
                    keys_in(env, kind, current)
                        .into_iter()
                        .find(|k| bare_name(k) == name)
                }
            };
            let Some(key) = key else {
                let expected = match kind {
                    "defgeneric" => "'generic function name'".to_string(),
                    _ => kind.to_string(),
                };
                env.write("stdout", &text);
                return Err(env.error(
                    ErrorId::new("ARGACCES", 2),
                    format!(
                        "Function 'list-watch-items' expected argument #{} to be of type {expected}.",
                        i + 1
                    ),
                ));
            };
            for line in lines_of(env, &key) {
                text.push_str(&line);
                text.push('\n');
            }
        }
        env.write("stdout", &text);
        return Ok(Value::Void);
    }
    let modules: Vec<_> = env
        .modules()
        .iter()
        .map(|(id, m)| (id, m.name.clone()))
        .collect();
    for (id, module) in modules {
        text.push_str(&format!("{module}:\n"));
        for key in keys_in(env, kind, id) {
            for line in lines_of(env, &key) {
                text.push_str(&format!("   {line}\n"));
            }
        }
    }
    env.write("stdout", &text);
    Ok(Value::Void)
}
