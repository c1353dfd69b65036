//! Symbol generation, the clock, and the list of functions.

use clipsx_lang::diagnostic::ErrorId;
use clipsx_lang::Arity;
use clipsx_runtime::function::OnError;
use clipsx_runtime::{ArgTypes, Args, Environment, Eval, Multifield, Registry, Types, Value};

pub fn install(r: &mut Registry) {
    r.strict("gensym", Arity::exactly(0), |e, _| {
        Ok(Value::symbol(&next_gensym(e)))
    })
    .doc("a new symbol genN, N counting up from 1 (or from setgen's value)")
    .returns(Types::SYMBOL);
    r.strict("gensym*", Arity::exactly(0), gensym_star)
        .doc("like gensym, skipping names already in use")
        .returns(Types::SYMBOL);
    r.strict_typed(
        "setgen",
        Arity::exactly(1),
        ArgTypes::all(Types::INTEGER),
        setgen,
    )
    .doc("the number the next gensym symbol gets, after setting it")
    .on_error(OnError::Zero);
    r.strict("time", Arity::exactly(0), |_, _| {
        Ok(Value::Float(seconds_now()))
    })
    .doc("the current time in seconds, as a float");
    r.strict("get-function-list", Arity::exactly(0), |e, _| {
        let names = e.functions().names().map(Value::symbol).collect();
        Ok(Value::Multifield(Multifield::new(names)))
    })
    .doc("a multifield of the names of every builtin function");
}

fn next_gensym(env: &mut Environment) -> String {
    let n = env.gensym_next;
    env.gensym_next = n.wrapping_add(1);
    format!("gen{n}")
}

/// clipsx keeps no table of every symbol read, so "in use" means the name of a function,
/// deffunction, template, rule, deffacts or global.
fn in_use(env: &Environment, name: &str) -> bool {
    env.functions().lookup(name).is_some()
        || env.deffunction_key(name).is_some()
        || env.find_template(name).is_some()
        || env.rules().get(name).is_some()
        || env.deffacts().get(name).is_some()
        || env.global(name).is_some()
}

fn gensym_star(env: &mut Environment, _: &Args) -> Eval {
    loop {
        let name = next_gensym(env);
        if !in_use(env, &name) {
            return Ok(Value::symbol(&name));
        }
    }
}

/// `(setgen n)`: n must be at least 1; otherwise CLIPS reports it and keeps the counter.
fn setgen(env: &mut Environment, args: &Args) -> Eval {
    if let Value::Integer(n) = args.get(0) {
        if *n >= 1 {
            env.gensym_next = *n;
        } else {
            // CLIPS prints the error but goes on, returning the counter unchanged.
            let _ = env.error(
                ErrorId::new("ARGACCES", 2),
                "Function 'setgen' expected argument #1 to be of type integer (greater than or equal to 1).",
            );
        }
    }
    Ok(Value::Integer(env.gensym_next))
}

fn seconds_now() -> f64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64())
}
