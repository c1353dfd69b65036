//! `eval` and `build`: code given as a string, read by the reader and run by the evaluator
//! (`eval`: one expression) or defined (`build`: one construct), with CLIPS's messages.

use crate::args::lexeme;
use clipsx_lang::ast::Item;
use clipsx_lang::diagnostic::{Diagnostic, ErrorId};
use clipsx_lang::lexer::TokenKind;
use clipsx_lang::parser::is_construct_keyword;
use clipsx_lang::{Arity, Parser, SourceFile, Span};
use clipsx_runtime::function::OnError;
use clipsx_runtime::{ArgTypes, Args, Environment, Eval, Frame, Registry, Types, Unwind, Value};

pub fn install(r: &mut Registry) {
    let text = ArgTypes::all(Types::LEXEME);
    r.strict_typed("eval", Arity::exactly(1), text, eval)
        .doc("the value of the expression a string holds")
        .on_error(OnError::False);
    r.strict_typed("build", Arity::exactly(1), text, build)
        .doc("TRUE if the construct a string holds was defined")
        .on_error(OnError::False);
}

/// How the text given to `eval` begins.
#[derive(Debug, PartialEq)]
enum Shape {
    /// A constant, a variable, or a balanced `(name ...)`.
    Expression,
    /// `(deftemplate ...)` and the like: not a function call.
    Construct(String),
    /// Nothing, a stray delimiter, or a call that the text ends inside.
    Incomplete,
}

fn shape(parser: &Parser<'_>, text: &str) -> Shape {
    let tokens = parser.tokens();
    let slice = |i: usize| {
        let s = tokens[i].span;
        &text[s.start as usize..s.end as usize]
    };
    match tokens[0].kind {
        TokenKind::LParen => {}
        k if k.is_constant() || k.is_variable() => return Shape::Expression,
        _ => return Shape::Incomplete,
    }
    if tokens[1].kind == TokenKind::Symbol && is_construct_keyword(slice(1)) {
        return Shape::Construct(slice(1).to_string());
    }
    let mut depth = 0usize;
    for tok in tokens {
        match tok.kind {
            TokenKind::LParen => depth += 1,
            TokenKind::RParen => {
                depth -= 1;
                if depth == 0 {
                    return Shape::Expression;
                }
            }
            TokenKind::Eof => break,
            _ => {}
        }
    }
    Shape::Incomplete
}

fn extraneous(env: &mut Environment, function: &str) -> Unwind {
    env.error(
        ErrorId::new("STRNGFUN", 2),
        format!("Function '{function}' encountered extraneous input."),
    )
}

fn eval(env: &mut Environment, args: &Args) -> Eval {
    let text = lexeme(env, args, 0, "symbol or string")?;
    let file = SourceFile::new("eval", text);
    let mut parser = Parser::new(&file);
    match shape(&parser, text) {
        Shape::Expression => {}
        Shape::Construct(name) => {
            let diag = Diagnostic::error(
                Some(ErrorId::EXPRNPSR3),
                format!("Missing function declaration for '{name}'."),
                Span::default(),
            );
            env.report(&diag);
            return Err(Unwind::Error);
        }
        Shape::Incomplete => {
            let open_string = parser
                .tokens()
                .iter()
                .any(|t| t.kind == TokenKind::UnterminatedString);
            if open_string {
                let diag = Diagnostic::error(
                    Some(ErrorId::SCANNER1),
                    "Encountered End-Of-File while scanning a string",
                    Span::default(),
                );
                env.report(&diag);
            }
            let diag = Diagnostic::error(
                Some(ErrorId::EXPRNPSR2),
                "Expected a constant, variable, or expression.",
                Span::default(),
            );
            env.report(&diag);
            return Err(Unwind::Error);
        }
    }
    let item = {
        let mut view = env.parse_env();
        parser.next_command(&mut view)
    };
    for warning in parser.take_warnings() {
        env.report(&warning);
    }
    let expr = match item {
        Some(Ok(Item::Expr(expr))) => expr,
        Some(Err(diag)) => {
            env.report(&diag);
            return Err(Unwind::Error);
        }
        Some(Ok(Item::Construct(_))) | None => return Err(Unwind::Error),
    };
    if !parser.at_end() {
        return Err(extraneous(env, "eval"));
    }
    match env.eval_command(&expr, &mut Frame::new()) {
        Ok(v) | Err(Unwind::Return(v)) => Ok(v),
        Err(e) => Err(e),
    }
}

fn build(env: &mut Environment, args: &Args) -> Eval {
    let text = lexeme(env, args, 0, "symbol or string")?;
    let file = SourceFile::new("build", text);
    let mut parser = Parser::new(&file);
    let tokens = parser.tokens();
    let starts_construct = tokens[0].kind == TokenKind::LParen
        && tokens[1].kind == TokenKind::Symbol
        && is_construct_keyword(file.slice(tokens[1].span));
    if !starts_construct {
        return Ok(Value::boolean(false));
    }
    let first = {
        let mut view = env.parse_env();
        parser.next_construct(&mut view)
    };
    for warning in parser.take_warnings() {
        env.report(&warning);
    }
    let mut defined = match first {
        Some(Ok(construct)) => env.define(construct).is_ok(),
        Some(Err(diag)) => {
            env.report(&diag);
            // A syntax error also stops the evaluation that called build.
            if diag.id == Some(ErrorId::PRNTUTIL2) {
                return Err(Unwind::Error);
            }
            false
        }
        None => false,
    };
    // The rest of a multi-variable defglobal.
    while defined {
        let next = {
            let mut view = env.parse_env();
            parser.continue_construct(&mut view)
        };
        match next {
            None => break,
            Some(Ok(part)) => defined = env.define(part).is_ok(),
            Some(Err(diag)) => {
                env.report(&diag);
                defined = false;
            }
        }
    }
    if defined && !parser.at_end() {
        return Err(extraneous(env, "build"));
    }
    Ok(Value::boolean(defined))
}
