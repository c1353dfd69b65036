//! Modules and the focus stack: `focus`, `pop-focus`, `get-focus`, `get-focus-stack`,
//! `list-focus-stack`, `clear-focus-stack`, `get-current-module`, `set-current-module`,
//! `list-defmodules`, `get-defmodule-list`; and the module argument of listings.

use clipsx_lang::diagnostic::ErrorId;
use clipsx_lang::Arity;
use clipsx_runtime::function::OnError;
use clipsx_runtime::modules::ModuleId;
use clipsx_runtime::{
    ArgTypes, Args, Environment, Eval, Multifield, Registry, Types, Unwind, Value,
};

pub fn install(r: &mut Registry) {
    let symbols = ArgTypes::all(Types::SYMBOL);
    r.strict_typed("focus", Arity::at_least(1), symbols, focus)
        .doc("pushes the modules on the focus stack, the first on top; FALSE if one is unknown")
        .on_error(OnError::False);
    r.strict("pop-focus", Arity::exactly(0), |e, _| {
        Ok(match e.pop_focus() {
            Some(m) => Value::symbol(e.modules().name(m)),
            None => Value::boolean(false),
        })
    })
    .doc("removes the focus; returns its module name, FALSE when the stack is empty");
    r.strict("get-focus", Arity::exactly(0), |e, _| {
        Ok(match e.modules().focus() {
            Some(m) => Value::symbol(e.modules().name(m)),
            None => Value::boolean(false),
        })
    })
    .doc("the module whose agenda fires next, FALSE when the stack is empty");
    r.strict("get-focus-stack", Arity::exactly(0), |e, _| {
        let modules = e.modules();
        let names = modules
            .focus_stack()
            .map(|m| Value::symbol(modules.name(m)))
            .collect();
        Ok(Value::Multifield(Multifield::new(names)))
    })
    .doc("the focus stack as a multifield, top first")
    .returns(Types::MULTIFIELD);
    r.strict("list-focus-stack", Arity::exactly(0), |e, _| {
        let modules = e.modules();
        let text: String = modules
            .focus_stack()
            .map(|m| format!("{}\n", modules.name(m)))
            .collect();
        e.write("stdout", &text);
        Ok(Value::Void)
    })
    .doc("prints the focus stack, top first")
    .returns(Types::VOID);
    r.strict("clear-focus-stack", Arity::exactly(0), |e, _| {
        e.clear_focus_stack();
        Ok(Value::Void)
    })
    .doc("empties the focus stack")
    .returns(Types::VOID);
    r.strict("get-current-module", Arity::exactly(0), |e, _| {
        Ok(Value::symbol(e.modules().current_name()))
    })
    .doc("the name of the current module");
    r.strict_typed(
        "set-current-module",
        Arity::exactly(1),
        symbols,
        set_current_module,
    )
    .doc("makes a module current; returns the previous one's name")
    .on_error(OnError::Nil)
    .returns(Types::LEXEME.or(Types::INSTANCE_NAME));
    r.strict("list-defmodules", Arity::exactly(0), |e, _| {
        let names: Vec<String> = e.modules().iter().map(|(_, m)| m.name.clone()).collect();
        let mut text: String = names.iter().map(|n| format!("{n}\n")).collect();
        let plural = if names.len() == 1 { "" } else { "s" };
        text.push_str(&format!(
            "For a total of {} defmodule{plural}.\n",
            names.len()
        ));
        e.write("stdout", &text);
        Ok(Value::Void)
    })
    .doc("prints every module's name");
    r.strict("get-defmodule-list", Arity::exactly(0), |e, _| {
        let names = e
            .modules()
            .iter()
            .map(|(_, m)| Value::symbol(&m.name))
            .collect();
        Ok(Value::Multifield(Multifield::new(names)))
    })
    .doc("every module's name, as a multifield");
}

/// `[PRNTUTIL1] Unable to find defmodule 'NAME'.`
pub fn unknown_module(env: &mut Environment, name: &str) -> Unwind {
    env.error(
        ErrorId::new("PRNTUTIL", 1),
        format!("Unable to find defmodule '{name}'."),
    )
}

fn focus(env: &mut Environment, args: &Args) -> Eval {
    let mut modules = Vec::with_capacity(args.len());
    for v in &args.values {
        let name = v.lexeme().unwrap_or("");
        match env.modules().id(name) {
            Some(id) => modules.push(id),
            None => {
                // CLIPS reports it and goes on with FALSE, focusing nothing.
                unknown_module(env, name);
                return Ok(Value::boolean(false));
            }
        }
    }
    for id in modules.into_iter().rev() {
        env.focus(id);
    }
    Ok(Value::boolean(true))
}

fn set_current_module(env: &mut Environment, args: &Args) -> Eval {
    let previous = Value::symbol(env.modules().current_name());
    let name = args.get(0).lexeme().unwrap_or("");
    match env.modules().id(name) {
        Some(id) => env.set_current_module(id),
        None => {
            unknown_module(env, name);
        }
    }
    Ok(previous)
}

/// Which modules a listing covers.
pub enum Scope {
    One(ModuleId),
    /// `*`: every module.
    All,
}

/// The optional module argument of a listing (`(agenda A)`, `(list-defrules *)`): a module
/// name or `*`; without it, the current module. A name of no module is refused with
/// `[ARGACCES2] ... of type 'defmodule name'`, as CLIPS does.
pub fn scope(env: &mut Environment, args: &Args) -> Result<Scope, Unwind> {
    let Some(arg) = args.values.first() else {
        return Ok(Scope::One(env.modules().current));
    };
    match arg {
        Value::Symbol(s) if &**s == "*" => Ok(Scope::All),
        Value::Symbol(s) => match env.modules().id(s) {
            Some(id) => Ok(Scope::One(id)),
            None => Err(env.type_error(args, 0, "'defmodule name'")),
        },
        _ => Err(env.type_error(args, 0, "'defmodule name'")),
    }
}
