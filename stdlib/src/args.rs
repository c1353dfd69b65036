//! Typed access to evaluated arguments, with CLIPS's `[ARGACCES2]` message on a mismatch.

use clipsx_runtime::{Args, Environment, Eval, Value};

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Number {
    Integer(i64),
    Float(f64),
}

impl Number {
    pub fn as_f64(self) -> f64 {
        match self {
            Number::Integer(i) => i as f64,
            Number::Float(f) => f,
        }
    }

    pub fn into_value(self) -> Value {
        match self {
            Number::Integer(i) => Value::Integer(i),
            Number::Float(f) => Value::Float(f),
        }
    }
}

pub fn number(env: &mut Environment, args: &Args, i: usize) -> Eval<Number> {
    match args.get(i) {
        Value::Integer(v) => Ok(Number::Integer(*v)),
        Value::Float(v) => Ok(Number::Float(*v)),
        _ => Err(env.type_error(args, i, "integer or float")),
    }
}

pub fn integer(env: &mut Environment, args: &Args, i: usize) -> Eval<i64> {
    match args.get(i) {
        Value::Integer(v) => Ok(*v),
        _ => Err(env.type_error(args, i, "integer")),
    }
}

/// A symbol, string or instance name.
pub fn lexeme<'a>(
    env: &mut Environment,
    args: &'a Args,
    i: usize,
    expected: &str,
) -> Eval<&'a str> {
    match args.get(i).lexeme() {
        Some(s) => Ok(s),
        None => Err(env.type_error(args, i, expected)),
    }
}
