//! Fact functions and commands: `assert`, `retract`, `modify`, `duplicate`, `facts`,
//! `reset`, `clear`, `fact-index`, `fact-existp`, `fact-relation`, `fact-slot-value`,
//! `fact-slot-names`, `watch`, `unwatch`.

use clipsx_lang::ast::{Expr, ExprKind};
use clipsx_lang::diagnostic::{Diagnostic, ErrorId};
use clipsx_lang::Arity;
use clipsx_runtime::agenda::SalienceEvaluation;
use clipsx_runtime::facts::FactId;
use clipsx_runtime::function::OnError;
use clipsx_runtime::{
    ArgTypes, Args, Environment, Eval, Frame, Multifield, Registry, Types, Unwind, Value,
};

/// A fact address or index first (fact-slot-value, ppfact).
const FACT_THEN_SLOT: [Types; 1] = [Types::INTEGER.or(Types::FACT_ADDRESS)];

pub fn install(r: &mut Registry) {
    let fact_or_index = ArgTypes::all(Types::INTEGER.or(Types::FACT_ADDRESS));
    r.lazy("assert", Arity::at_least(1), assert);
    r.strict_typed(
        "retract",
        Arity::at_least(1),
        ArgTypes::all(Types::INTEGER.or(Types::FACT_ADDRESS).or(Types::SYMBOL)),
        retract,
    )
    .returns(Types::VOID);
    r.lazy("modify", Arity::at_least(1), |e, f, a| {
        change(e, f, a, "modify")
    })
    .on_error(OnError::False);
    r.lazy("duplicate", Arity::at_least(1), |e, f, a| {
        change(e, f, a, "duplicate")
    })
    .on_error(OnError::False);
    r.strict_typed(
        "facts",
        Arity::between(0, 4),
        ArgTypes::all(Types::INTEGER.or(Types::SYMBOL)),
        facts,
    )
    .returns(Types::VOID);
    r.strict("reset", Arity::exactly(0), |e, _| {
        e.reset();
        crate::error_code::clear(e);
        Ok(Value::Void)
    })
    .returns(Types::VOID);
    r.strict("clear", Arity::exactly(0), |e, _| {
        // While a rule, a procedure or a query runs its constructs are in use: CLIPS says so
        // and goes on (in a rule's actions, without the facts).
        if e.constructs_in_use() {
            e.clear_refused();
            e.error(
                ErrorId::new("CONSTRCT", 1),
                "Some constructs are still in use. Clear cannot continue.",
            );
            return Ok(Value::Void);
        }
        e.clear();
        crate::error_code::clear(e);
        Ok(Value::Void)
    })
    .returns(Types::VOID);
    r.strict_typed(
        "fact-index",
        Arity::exactly(1),
        ArgTypes::all(Types::FACT_ADDRESS),
        fact_index,
    )
    .on_error(OnError::Zero)
    .returns(Types::INTEGER);
    r.strict_typed("fact-existp", Arity::exactly(1), fact_or_index, fact_existp)
        .on_error(OnError::False);
    r.strict_typed(
        "ppfact",
        Arity::between(1, 3),
        ArgTypes {
            default: Types::ANY,
            each: &FACT_THEN_SLOT,
        },
        ppfact,
    )
    .doc("prints a fact one slot per line (to a logical name; nil: returns the text)")
    .on_error(OnError::EmptyString)
    .returns(Types::LEXEME.or(Types::INSTANCE_NAME));
    r.strict_typed(
        "fact-relation",
        Arity::exactly(1),
        fact_or_index,
        fact_relation,
    )
    .on_error(OnError::False);
    r.strict_typed(
        "fact-slot-value",
        Arity::exactly(2),
        ArgTypes {
            default: Types::SYMBOL,
            each: &FACT_THEN_SLOT,
        },
        fact_slot_value,
    )
    .on_error(OnError::False);
    r.strict_typed(
        "fact-slot-names",
        Arity::exactly(1),
        fact_or_index,
        fact_slot_names,
    )
    .on_error(OnError::False);
    r.strict_typed(
        "watch",
        Arity::at_least(1),
        // The item, then construct names (and, for methods, method indices).
        ArgTypes {
            default: Types::SYMBOL.or(Types::INTEGER),
            each: &[Types::SYMBOL],
        },
        |e, a| watch(e, a, true),
    )
    .returns(Types::VOID);
    r.strict_typed(
        "unwatch",
        Arity::at_least(1),
        // The item, then construct names (and, for methods, method indices).
        ArgTypes {
            default: Types::SYMBOL.or(Types::INTEGER),
            each: &[Types::SYMBOL],
        },
        |e, a| watch(e, a, false),
    )
    .returns(Types::VOID);
}

/// `(assert <fact>+)`: the address of the last fact (an identical fact already present is
/// returned instead of a new one).
fn assert(env: &mut Environment, frame: &mut Frame, facts: &[Expr]) -> Eval {
    let mut last = Value::boolean(false);
    for (i, fact) in facts.iter().enumerate() {
        let (template, fields, failed) = env.eval_fact_form_for_assert(fact, frame)?;
        env.check_fact_room(template, &fields)?;
        let count = env.facts().len();
        let id = env.assert_fact(template, fields);
        let new = env.facts().len() > count;
        if new {
            crate::settings::check_fact(env, id)?;
        }
        last = Value::Fact(id);
        // As in CLIPS, a fact with a failing field is asserted all the same, and assert stops
        // there: its value is that fact if it was the last one and new, FALSE otherwise.
        if failed {
            let value = match i + 1 == facts.len() && new {
                true => last,
                false => Value::boolean(false),
            };
            env.halt_with_warning(false);
            return Err(env.fail_with(Unwind::Error, value));
        }
    }
    Ok(last)
}

/// The fact an argument names: a fact address or an index.
fn fact_id(value: &Value) -> Option<FactId> {
    match value {
        Value::Fact(id) => Some(*id),
        Value::Integer(i) if *i > 0 => Some(FactId(*i as u64)),
        _ => None,
    }
}

/// Reports a fact that is not there: `[PRNTUTIL11]` for the address of a retracted fact,
/// `[PRNTUTIL1]` for an index. Returns the error.
fn unable_to_find(env: &mut Environment, value: &Value) -> Unwind {
    match value {
        Value::Fact(id) => env.error(
            ErrorId::new("PRNTUTIL", 11),
            format!("The fact f-{} has been retracted.", id.0),
        ),
        other => {
            let index = match other {
                Value::Integer(i) => *i,
                _ => 0,
            };
            env.error(
                ErrorId::new("PRNTUTIL", 1),
                format!("Unable to find fact f-{index}."),
            )
        }
    }
}

/// `(retract <fact-or-index>+)` or `(retract *)`.
fn retract(env: &mut Environment, args: &Args) -> Eval {
    for (i, value) in args.values.iter().enumerate() {
        match value {
            Value::Symbol(s) if &**s == "*" => {
                let ids: Vec<FactId> = env.facts().iter().map(|f| f.id).collect();
                for id in ids {
                    env.retract_fact(id);
                }
            }
            // An unbound variable (FALSE in its place) was reported already.
            Value::Symbol(_) if env.argument_unbound() => return Err(Unwind::Error),
            Value::Symbol(_) => {
                let expected = "fact-address, fact-index, or the symbol *";
                return Err(env.type_error(args, i, expected));
            }
            other => {
                let found = fact_id(other).is_some_and(|id| env.retract_fact(id));
                if !found && !matches!(other, Value::Fact(_)) {
                    unable_to_find(env, other);
                }
            }
        }
    }
    Ok(Value::Void)
}

/// `(modify <fact> (<slot> <value>*)*)` and `duplicate`.
/// A slot's values as written in `modify` or `duplicate`, with each `=` that marks a value
/// call (`(s =(+ ?x 1))`, as in a fact) dropped: the call's value is the field.
fn without_value_call_marks(args: &[Expr]) -> std::borrow::Cow<'_, [Expr]> {
    let is_mark = |i: usize| clipsx_lang::ast::is_value_call_mark(args, i);
    if !(0..args.len()).any(is_mark) {
        return std::borrow::Cow::Borrowed(args);
    }
    let kept = (0..args.len())
        .filter(|&i| !is_mark(i))
        .map(|i| args[i].clone());
    std::borrow::Cow::Owned(kept.collect())
}

fn change(env: &mut Environment, frame: &mut Frame, args: &[Expr], function: &str) -> Eval {
    let target = match env.eval(&args[0], frame) {
        Ok(v) => v,
        Err(Unwind::Error) => {
            // CLIPS goes on to check the (missing) value's type, and says so too.
            let call = Args::one(function, Value::Void);
            return Err(env.type_error(&call, 0, "integer or fact address"));
        }
        Err(other) => return Err(other),
    };
    let Some(id) = fact_id(&target).filter(|id| env.facts().get(*id).is_some()) else {
        if !matches!(target, Value::Integer(_) | Value::Fact(_)) {
            let call = Args::one(function, target);
            return Err(env.type_error(&call, 0, "integer or fact address"));
        }
        unable_to_find(env, &target);
        return Ok(Value::boolean(false));
    };
    let template_id = env.facts().get(id).expect("checked").template;
    let mut updates = Vec::new();
    for arg in &args[1..] {
        let ExprKind::Call(slot) = &arg.kind else {
            continue;
        };
        let template = env.templates().get(template_id);
        let Some(index) = template
            .slot_index(&slot.name.text)
            .filter(|_| !template.implied)
        else {
            let message = format!(
                "Invalid slot '{}' not defined in corresponding deftemplate '{}'.",
                slot.name.text, template.name
            );
            env.report(&Diagnostic::error(
                Some(ErrorId::new("TMPLTDEF", 1)),
                message,
                slot.name.span,
            ));
            return Err(Unwind::Error);
        };
        let multi = template.slots[index].multi;
        let values = env.eval_args(&without_value_call_marks(&slot.args), frame)?;
        let value = env.slot_value_for(template_id, index, multi, values)?;
        updates.push((index, value));
    }
    let result = if function == "modify" {
        env.modify_fact(id, &updates)
    } else {
        if let Some(fact) = env.facts().get(id).cloned() {
            let mut fields = fact.fields.clone();
            for (slot, value) in &updates {
                fields[*slot] = value.clone();
            }
            env.check_fact_room(fact.template, &fields)?;
        }
        env.duplicate_fact(id, &updates)
    };
    if let Some(id) = result {
        crate::settings::check_fact(env, id)?;
    }
    Ok(result.map_or(Value::boolean(false), Value::Fact))
}

/// `(facts [<module> | *] [<start> [<end> [<max>]]])`: the facts the module (by default the
/// current one) sees, or every fact.
fn facts(env: &mut Environment, args: &Args) -> Eval {
    let module = match args.values.first() {
        Some(Value::Symbol(s)) if &**s == "*" => None,
        Some(Value::Symbol(s)) => match env.modules().id(s) {
            Some(id) => Some(id),
            None => return Err(crate::modules::unknown_module(env, s)),
        },
        _ => Some(env.modules().current),
    };
    let numbers: Vec<i64> = args
        .values
        .iter()
        .filter_map(|v| match v {
            Value::Integer(i) => Some(*i),
            _ => None,
        })
        .collect();
    env.print_facts(
        module,
        numbers.first().copied(),
        numbers.get(1).copied(),
        numbers.get(2).copied(),
    );
    Ok(Value::Void)
}

fn fact_index(env: &mut Environment, args: &Args) -> Eval {
    match args.get(0) {
        Value::Fact(id) => {
            // A retracted fact has no index any more (-1), and CLIPS says so.
            if env.facts().get(*id).is_none() {
                unable_to_find(env, args.get(0));
                return Ok(Value::Integer(-1));
            }
            Ok(Value::Integer(id.0 as i64))
        }
        _ => Ok(Value::Integer(-1)),
    }
}

/// A negative fact index is a type error in CLIPS (0 names no fact, without an error).
fn refuse_negative(env: &mut Environment, args: &Args) -> Result<(), Unwind> {
    match args.get(0) {
        Value::Integer(i) if *i < 0 => Err(env.type_error(args, 0, "fact-address or fact-index")),
        _ => Ok(()),
    }
}

fn fact_existp(env: &mut Environment, args: &Args) -> Eval {
    refuse_negative(env, args)?;
    Ok(Value::boolean(
        fact_id(args.get(0)).is_some_and(|id| env.facts().get(id).is_some()),
    ))
}

/// The fact named by argument 0, reporting `[PRNTUTIL1]` when there is none (the caller
/// answers FALSE). A retracted fact's address is an error ([PRNTUTIL11]), as in CLIPS.
fn existing(env: &mut Environment, args: &Args) -> Result<Option<FactId>, Unwind> {
    let found = fact_id(args.get(0)).filter(|id| env.facts().get(*id).is_some());
    if found.is_none() {
        let error = unable_to_find(env, args.get(0));
        if matches!(args.get(0), Value::Fact(_)) {
            return Err(error);
        }
    }
    Ok(found)
}

fn fact_relation(env: &mut Environment, args: &Args) -> Eval {
    refuse_negative(env, args)?;
    let Some(id) = existing(env, args)? else {
        return Ok(Value::boolean(false));
    };
    let template = env.facts().get(id).expect("exists").template;
    Ok(Value::symbol(&env.templates().get(template).name))
}

fn fact_slot_value(env: &mut Environment, args: &Args) -> Eval {
    refuse_negative(env, args)?;
    let Some(id) = existing(env, args)? else {
        return Ok(Value::boolean(false));
    };
    let fact = env.facts().get(id).expect("exists").clone();
    let slot = args.get(1).lexeme().unwrap_or("");
    env.slot_value(&fact, slot)
}

fn fact_slot_names(env: &mut Environment, args: &Args) -> Eval {
    refuse_negative(env, args)?;
    let Some(id) = existing(env, args)? else {
        return Ok(Value::boolean(false));
    };
    let template = env.facts().get(id).expect("exists").template;
    let names = env
        .templates()
        .get(template)
        .slots
        .iter()
        .map(|s| Value::symbol(&s.name))
        .collect();
    Ok(Value::Multifield(Multifield::new(names)))
}

/// `(watch <item> [<name>...])` / `(unwatch ...)`: one item, and for the items that watch
/// constructs, optionally which ones.
fn watch(env: &mut Environment, args: &Args, on: bool) -> Eval {
    let item = args.values.first().and_then(Value::lexeme).unwrap_or("");
    let named = &args.values[1..];
    if matches!(item, "generic-functions" | "methods" | "deffunctions") {
        let methods = item == "methods";
        let result = match (item, named.is_empty()) {
            ("deffunctions", true) => {
                env.watch_all_deffunctions(on);
                Ok(())
            }
            ("deffunctions", false) => env.watch_deffunctions_named(on, named),
            (_, true) => {
                env.watch_all_generics(methods, on);
                Ok(())
            }
            (_, false) => env.watch_generics_named(methods, on, named),
        };
        if let Err(bad) = result {
            let function = if bad.names_caller {
                args.function
            } else {
                "watch"
            };
            let message = format!(
                "Function '{function}' expected argument #{} to be of type {}.",
                bad.position, bad.expected
            );
            return Err(env.error(ErrorId::new("ARGACCES", 2), message));
        }
        return Ok(Value::Void);
    }
    // The items that watch constructs clipsx traces only as a whole.
    let construct = match item {
        "facts" => Some("deftemplate"),
        "rules" | "activations" => Some("defrule"),
        "globals" => Some("defglobal"),
        _ => None,
    };
    let known =
        construct.is_some() || matches!(item, "compilations" | "statistics" | "focus" | "all");
    if !known {
        let message = format!(
            "Function '{}' expected argument #1 to be of type watchable symbol.",
            args.function
        );
        return Err(env.error(ErrorId::new("ARGACCES", 2), message));
    }
    if !named.is_empty() {
        let Some(kind) = construct else {
            let message = format!("Function '{}' expected exactly 1 argument.", args.function);
            return Err(env.error(ErrorId::new("ARGACCES", 1), message));
        };
        for (i, v) in named.iter().enumerate() {
            let name = v.lexeme().unwrap_or("");
            let exists = match kind {
                "deftemplate" => env.find_template(name).is_some(),
                "defrule" => env.rule_key(name).is_some(),
                _ => env.global_key(name).is_some(),
            };
            if !exists {
                let message = format!(
                    "Function 'watch' expected argument #{} to be of type {kind}.",
                    i + 2
                );
                return Err(env.error(ErrorId::new("ARGACCES", 2), message));
            }
        }
        let message = format!("Watching individual {kind}s is not supported yet.");
        return Err(env.error(ErrorId::CLIPSX_WATCH_NAMED, message));
    }
    let w = env.watch_mut();
    match item {
        "facts" => w.facts = on,
        "rules" => w.rules = on,
        "activations" => w.activations = on,
        "globals" => w.globals = on,
        "compilations" => w.compilations = on,
        "statistics" => w.statistics = on,
        "focus" => w.focus = on,
        _ => {
            *w = clipsx_runtime::env::Watch {
                facts: on,
                rules: on,
                activations: on,
                globals: on,
                deffunctions: on,
                compilations: on,
                statistics: on,
                focus: on,
                generic_functions: on,
                methods: on,
            };
            env.watch_all_generics(false, on);
            env.watch_all_generics(true, on);
            env.watch_all_deffunctions(on);
        }
    }
    Ok(Value::Void)
}

/// The agenda commands: `run`, `halt`, `agenda`, `set-strategy`, `get-strategy`.
pub fn install_agenda(r: &mut Registry) {
    r.strict_typed(
        "run",
        Arity::between(0, 1),
        ArgTypes::all(Types::INTEGER),
        |e, a| {
            let limit = match a.values.first() {
                Some(Value::Integer(i)) => Some(*i),
                _ => None,
            };
            e.run(limit);
            Ok(Value::Void)
        },
    )
    .returns(Types::VOID);
    r.strict("halt", Arity::exactly(0), |e, _| {
        e.halt();
        Ok(Value::Void)
    })
    .returns(Types::VOID);
    r.strict("agenda", Arity::between(0, 1), |e, a| {
        let module = match crate::modules::scope(e, a)? {
            crate::modules::Scope::One(m) => Some(m),
            crate::modules::Scope::All => None,
        };
        e.print_agenda(module);
        Ok(Value::Void)
    })
    .doc("prints a module's agenda (the current module's, or every module's for *)")
    .returns(Types::VOID);
    r.strict_typed(
        "set-strategy",
        Arity::exactly(1),
        ArgTypes::all(Types::SYMBOL),
        |e, a| {
            let old = e.agenda().strategy();
            match a
                .get(0)
                .lexeme()
                .and_then(clipsx_runtime::agenda::Strategy::from_name)
            {
                Some(s) => {
                    e.set_strategy(s);
                    Ok(Value::symbol(old.name()))
                }
                None => Err(e.type_error(a, 0, "symbol")),
            }
        },
    )
    .on_error(OnError::Nil)
    .returns(Types::LEXEME.or(Types::INSTANCE_NAME));
    r.strict("get-strategy", Arity::exactly(0), |e, _| {
        Ok(Value::symbol(e.agenda().strategy().name()))
    });
    r.strict_typed(
        "set-salience-evaluation",
        Arity::exactly(1),
        ArgTypes::all(Types::SYMBOL),
        |e, a| {
            let old = e.salience_evaluation;
            match a.get(0).lexeme().and_then(SalienceEvaluation::from_name) {
                Some(s) => {
                    e.salience_evaluation = s;
                    Ok(Value::symbol(old.name()))
                }
                None => Err(e.type_error(
                    a,
                    0,
                    "symbol with value when-defined, when-activated, or every-cycle",
                )),
            }
        },
    )
    .on_error(OnError::Nil)
    .returns(Types::LEXEME.or(Types::INSTANCE_NAME));
    r.strict("get-salience-evaluation", Arity::exactly(0), |e, _| {
        Ok(Value::symbol(e.salience_evaluation.name()))
    });
    r.strict("refresh-agenda", Arity::between(0, 1), |e, _| {
        e.refresh_agenda();
        Ok(Value::Void)
    })
    .returns(Types::VOID);
}

/// `(ppfact <fact> [<logical-name> [<ignore-defaults>]])`: the fact with one slot per line;
/// with ignore-defaults TRUE, slots holding their static default are left out.
fn ppfact(env: &mut Environment, args: &Args) -> Eval {
    if let Err(e) = refuse_negative(env, args) {
        return Err(env.fail_with(e, Value::Void));
    }
    let fact = fact_id(args.get(0)).and_then(|id| env.facts().get(id).cloned());
    let Some(fact) = fact else {
        let error = unable_to_find(env, args.get(0));
        if matches!(args.get(0), Value::Fact(_)) {
            return Err(env.fail_with(error, Value::Void));
        }
        return Ok(Value::Void);
    };
    let router = match args.values.get(1) {
        None => Some("stdout".to_string()),
        Some(_) => match crate::io::output_name(env, args, 1)? {
            Some(router) => router,
            None => return Ok(Value::Void),
        },
    };
    let ignore_defaults = args.values.get(2).is_some_and(|v| v.is_true());
    let text = fact.pretty(env.templates().get(fact.template), ignore_defaults);
    match router {
        Some(router) => {
            env.write(&router, &format!("{text}\n"));
            Ok(Value::Void)
        }
        None => Ok(Value::string(&text)),
    }
}
