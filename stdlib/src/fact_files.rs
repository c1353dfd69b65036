//! Facts as text: `save-facts`, `load-facts` and `assert-string`.
//!
//! `save-facts` writes one fact per line in the form `(facts)` lists it; `load-facts` reads
//! such facts back (constants only, as CLIPS does: no variables or function calls) until
//! the text holds no more `(`; `assert-string` asserts the first fact of a string, whose
//! function calls are evaluated.

use clipsx_lang::ast::{Expr, ExprKind};
use clipsx_lang::diagnostic::{Diagnostic, ErrorId};
use clipsx_lang::{Arity, Parser, SourceFile};
use clipsx_runtime::facts::TemplateId;
use clipsx_runtime::function::OnError;
use clipsx_runtime::{ArgTypes, Args, Environment, Eval, Frame, Registry, Types, Unwind, Value};

pub fn install(r: &mut Registry) {
    r.strict_typed(
        "save-facts",
        Arity::at_least(1),
        ArgTypes {
            default: Types::SYMBOL,
            each: &[Types::LEXEME, Types::SYMBOL],
        },
        save_facts,
    )
    .doc("the number of facts written to the file (of the templates listed, if any), or -1");
    r.strict_typed(
        "load-facts",
        Arity::exactly(1),
        ArgTypes::all(Types::LEXEME),
        load_facts,
    )
    .doc("the number of facts read from the file and asserted, or -1");
    r.strict_typed(
        "assert-string",
        Arity::exactly(1),
        ArgTypes::all(Types::STRING),
        assert_string,
    )
    .doc("the fact asserted from the string's first fact, or FALSE")
    .on_error(OnError::False);
}

fn file_name<'a>(env: &mut Environment, args: &'a Args) -> Eval<&'a str> {
    match args.get(0) {
        Value::Symbol(s) | Value::String(s) => Ok(s),
        _ => Err(env.type_error(args, 0, "symbol or string")),
    }
}

/// `[ARGACCES3]`: the file cannot be opened.
fn cannot_open(env: &mut Environment, function: &str, path: &str) -> Eval {
    env.error(
        ErrorId::new("ARGACCES", 3),
        format!("Function '{function}' was unable to open file '{path}'."),
    );
    Ok(Value::Integer(-1))
}

/// `(save-facts <file> [local | visible [<template>+]])`.
fn save_facts(env: &mut Environment, args: &Args) -> Eval {
    let path = file_name(env, args)?.to_string();
    let scope = match args.values.get(1) {
        None => "local".to_string(),
        Some(Value::Symbol(s)) if matches!(&**s, "local" | "visible") => s.to_string(),
        Some(Value::Symbol(_)) => {
            return Err(env.type_error(args, 1, "symbol with value local or visible"));
        }
        Some(_) => return Err(env.type_error(args, 1, "symbol")),
    };
    let mut only: Vec<TemplateId> = Vec::new();
    for (i, v) in args.values.iter().enumerate().skip(2) {
        let found = match v {
            Value::Symbol(s) => env.templates().lookup(s),
            _ => None,
        };
        match found {
            Some(id) => only.push(id),
            None => {
                let expected = format!("'{scope} deftemplate name'");
                return Err(env.type_error(args, i, &expected));
            }
        }
    }
    let mut text = String::new();
    let mut count = 0;
    for fact in env.facts().iter() {
        if only.is_empty() || only.contains(&fact.template) {
            text.push_str(&fact.save_form(env.templates().get(fact.template)));
            text.push('\n');
            count += 1;
        }
    }
    if clipsx_runtime::atomic_write::write_atomically(&path, text.as_bytes()).is_err() {
        return cannot_open(env, "save-facts", &path);
    }
    Ok(Value::Integer(count))
}

/// True when a parsed fact holds constants only (a template fact's slots, constants).
fn constant_fact(env: &Environment, fact: &Expr) -> bool {
    let ExprKind::Call(call) = &fact.kind else {
        return false;
    };
    let template = env
        .templates()
        .lookup(&call.name.text)
        .is_some_and(|id| !env.templates().get(id).implied);
    let literal = |e: &Expr| matches!(e.kind, ExprKind::Literal(_));
    call.args.iter().all(|arg| match &arg.kind {
        ExprKind::Call(slot) if template => slot.args.iter().all(literal),
        _ => literal(arg),
    })
}

/// True when a parsed fact uses a local variable (`?x`, `$?x`).
fn uses_variable(fact: &Expr) -> bool {
    let mut found = false;
    clipsx_lang::parser::visit(fact, &mut |e| {
        found |= matches!(e.kind, ExprKind::Variable(_) | ExprKind::MultiVariable(_));
    });
    found
}

/// `(load-facts <file>)`.
fn load_facts(env: &mut Environment, args: &Args) -> Eval {
    let path = file_name(env, args)?.to_string();
    let Ok(bytes) = std::fs::read(&path) else {
        return cannot_open(env, "load-facts", &path);
    };
    let file = SourceFile::from_bytes(&path, &bytes);
    let mut parser = Parser::new(&file);
    // A string cut off by the end of the file is reported, as CLIPS's file scanner does.
    parser.set_completion_errors(true);
    let mut count = 0;
    loop {
        let next = {
            let mut view = env.parse_env();
            parser.next_fact(&mut view)
        };
        for warning in parser.take_warnings() {
            let text = clipsx_lang::diagnostic::render_clips(
                &warning,
                clipsx_lang::diagnostic::ClipsLocation::Command,
            );
            env.write("stderr", &text);
        }
        let fact = match next {
            None => break,
            Some(Ok(fact)) if constant_fact(env, &fact) => fact,
            Some(Ok(fact)) => {
                let diag = syntax_error(fact.span);
                return Err(load_error(env, &diag));
            }
            // load-facts reads constants only: whatever else the reader objects to (a call
            // inside an ordered fact, say) is CLIPS's plain syntax error.
            // A template fact's own errors (unknown slot, one value too many, a broken slot
            // list) are reported as they are.
            Some(Err(diag))
                if diag.id.is_some_and(|id| id.module == "TMPLTDEF")
                    || diag.is_syntax_error_for("deftemplate pattern") =>
            {
                return Err(load_error(env, &diag));
            }
            Some(Err(diag)) => return Err(load_error(env, &syntax_error(diag.span))),
        };
        match env.eval_fact_form(&fact, &mut Frame::new()) {
            Ok((template, fields)) => {
                env.check_fact_room(template, &fields)?;
                env.assert_fact(template, fields);
                count += 1;
            }
            Err(_) => {
                env.write("stderr", "Function load-facts encountered an error\n");
                return Err(Unwind::Error);
            }
        }
    }
    Ok(Value::Integer(count))
}

fn syntax_error(span: clipsx_lang::Span) -> Diagnostic {
    Diagnostic::error(
        Some(ErrorId::new("PRNTUTIL", 2)),
        "Syntax Error:  Check appropriate syntax for RHS patterns.",
        span,
    )
}

/// Reports a fact that cannot be read, as `load-facts` does, without a file location.
fn load_error(env: &mut Environment, diag: &Diagnostic) -> Unwind {
    let text = clipsx_lang::diagnostic::render_clips(
        diag,
        clipsx_lang::diagnostic::ClipsLocation::Command,
    );
    env.write("stderr", &text);
    env.write("stderr", "Function load-facts encountered an error\n");
    Unwind::Error
}

/// `(assert-string <string>)`: a syntax error stops evaluation; a fact that cannot be made
/// (an unknown slot, several values for a single-field slot) gives FALSE.
fn assert_string(env: &mut Environment, args: &Args) -> Eval {
    let Value::String(text) = args.get(0) else {
        return Err(env.type_error(args, 0, "string"));
    };
    let file = SourceFile::new("assert-string", text.to_string());
    let mut parser = Parser::new(&file);
    let next = {
        let mut view = env.parse_env();
        parser.next_fact(&mut view)
    };
    let fact = match next {
        None => {
            let diag = parser.not_a_fact();
            return Err(report_command(env, &diag));
        }
        Some(Err(diag)) => {
            let syntax = diag.id == Some(ErrorId::new("PRNTUTIL", 2));
            let unwind = report_command(env, &diag);
            return if syntax {
                Err(unwind)
            } else {
                Ok(Value::boolean(false))
            };
        }
        Some(Ok(fact)) => fact,
    };
    if uses_variable(&fact) {
        let diag = Diagnostic::error(
            Some(ErrorId::new("PRNTUTIL", 6)),
            "Local variables can not be accessed by the assert-string function.",
            fact.span,
        );
        return Err(report_command(env, &diag));
    }
    match env.eval_fact_form(&fact, &mut Frame::new()) {
        Ok((template, fields)) => {
            if env.check_fact_room(template, &fields).is_err() {
                return Ok(Value::boolean(false));
            }
            let count = env.facts().len();
            let id = env.assert_fact(template, fields);
            if env.facts().len() > count {
                crate::settings::check_fact(env, id)?;
            }
            Ok(Value::Fact(id))
        }
        Err(Unwind::Error) => Ok(Value::boolean(false)),
        Err(other) => Err(other),
    }
}

/// Reports a diagnostic of the string being read, as a command's (no file location).
fn report_command(env: &mut Environment, diag: &Diagnostic) -> Unwind {
    let text = clipsx_lang::diagnostic::render_clips(
        diag,
        clipsx_lang::diagnostic::ClipsLocation::Command,
    );
    env.write("stderr", &text);
    Unwind::Error
}
