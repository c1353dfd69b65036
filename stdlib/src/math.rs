//! Arithmetic and numeric comparison.

use crate::args::{number, Number};
use clipsx_lang::diagnostic::ErrorId;
use clipsx_lang::Arity;
use clipsx_runtime::{ArgTypes, Args, Environment, Eval, Registry, Types, Value};

const NUMBERS: ArgTypes = ArgTypes::all(Types::NUMBER);

pub fn install(r: &mut Registry) {
    r.strict_typed(
        "random",
        Arity::between(0, 2),
        ArgTypes::all(Types::INTEGER),
        random,
    );
    r.strict_typed(
        "seed",
        Arity::exactly(1),
        ArgTypes::all(Types::INTEGER),
        seed,
    );
    r.strict_typed("+", Arity::at_least(2), NUMBERS, add);
    r.strict_typed("-", Arity::at_least(2), NUMBERS, subtract);
    r.strict_typed("*", Arity::at_least(2), NUMBERS, multiply);
    r.strict_typed("/", Arity::at_least(2), NUMBERS, divide);
    r.strict_typed("div", Arity::at_least(2), NUMBERS, integer_divide);
    r.strict_typed("=", Arity::at_least(2), NUMBERS, |e, a| {
        compare(e, a, |o| o == std::cmp::Ordering::Equal)
    });
    r.strict_typed("<>", Arity::at_least(2), NUMBERS, not_equal);
    r.strict_typed("<", Arity::at_least(2), NUMBERS, |e, a| {
        compare(e, a, |o| o == std::cmp::Ordering::Less)
    });
    r.strict_typed("<=", Arity::at_least(2), NUMBERS, |e, a| {
        compare(e, a, |o| o != std::cmp::Ordering::Greater)
    });
    r.strict_typed(">", Arity::at_least(2), NUMBERS, |e, a| {
        compare(e, a, |o| o == std::cmp::Ordering::Greater)
    });
    r.strict_typed(">=", Arity::at_least(2), NUMBERS, |e, a| {
        compare(e, a, |o| o != std::cmp::Ordering::Less)
    });
}

/// Folds the arguments left to right; the result is an integer while every operand is one.
fn fold(
    env: &mut Environment,
    args: &Args,
    int: fn(i64, i64) -> i64,
    float: fn(f64, f64) -> f64,
) -> Eval {
    let mut acc = number(env, args, 0)?;
    for i in 1..args.len() {
        let next = number(env, args, i)?;
        acc = match (acc, next) {
            (Number::Integer(a), Number::Integer(b)) => Number::Integer(int(a, b)),
            (a, b) => Number::Float(float(a.as_f64(), b.as_f64())),
        };
    }
    Ok(acc.into_value())
}

fn add(env: &mut Environment, args: &Args) -> Eval {
    fold(env, args, i64::wrapping_add, |a, b| a + b)
}

fn subtract(env: &mut Environment, args: &Args) -> Eval {
    fold(env, args, i64::wrapping_sub, |a, b| a - b)
}

fn multiply(env: &mut Environment, args: &Args) -> Eval {
    fold(env, args, i64::wrapping_mul, |a, b| a * b)
}

fn divide_by_zero(env: &mut Environment, function: &str) -> clipsx_runtime::Unwind {
    env.error(
        ErrorId::new("PRNTUTIL", 7),
        format!("Attempt to divide by zero in '{function}' function."),
    )
}

/// `/` always gives a float.
fn divide(env: &mut Environment, args: &Args) -> Eval {
    let mut acc = number(env, args, 0)?.as_f64();
    for i in 1..args.len() {
        let d = number(env, args, i)?.as_f64();
        if d == 0.0 {
            return Err(divide_by_zero(env, "/"));
        }
        acc /= d;
    }
    Ok(Value::Float(acc))
}

/// `div`: integer division of the integer parts.
fn integer_divide(env: &mut Environment, args: &Args) -> Eval {
    let whole = |n: Number| match n {
        Number::Integer(i) => i,
        Number::Float(f) => f as i64,
    };
    let mut acc = whole(number(env, args, 0)?);
    for i in 1..args.len() {
        let d = whole(number(env, args, i)?);
        if d == 0 {
            return Err(divide_by_zero(env, "div"));
        }
        acc = acc.wrapping_div(d);
    }
    Ok(Value::Integer(acc))
}

fn ordering(a: Number, b: Number) -> std::cmp::Ordering {
    match (a, b) {
        (Number::Integer(x), Number::Integer(y)) => x.cmp(&y),
        (x, y) => x
            .as_f64()
            .partial_cmp(&y.as_f64())
            .unwrap_or(std::cmp::Ordering::Equal),
    }
}

/// True when each adjacent pair of arguments satisfies `ok`; every argument is checked.
fn compare(env: &mut Environment, args: &Args, ok: fn(std::cmp::Ordering) -> bool) -> Eval {
    let mut prev = number(env, args, 0)?;
    let mut result = true;
    for i in 1..args.len() {
        let next = number(env, args, i)?;
        result &= ok(ordering(prev, next));
        prev = next;
    }
    Ok(Value::boolean(result))
}

/// `<>`: the first argument differs from every other one.
fn not_equal(env: &mut Environment, args: &Args) -> Eval {
    let first = number(env, args, 0)?;
    let mut result = true;
    for i in 1..args.len() {
        let next = number(env, args, i)?;
        result &= ordering(first, next) != std::cmp::Ordering::Equal;
    }
    Ok(Value::boolean(result))
}

/// `(random [<start> <end>])`: C's `rand()`, or `start + rand() % (end - start + 1)`.
fn random(env: &mut Environment, args: &Args) -> Eval {
    let r = env.rand.next() as i64;
    match args.values.as_slice() {
        [Value::Integer(lo), Value::Integer(hi)] => {
            if hi < lo {
                return Err(env.error(
                    ErrorId::new("ARGACCES", 3),
                    "Function 'random' expected argument #1 to be less than or equal to argument #2.",
                ));
            }
            Ok(Value::Integer(lo + r % (hi - lo + 1)))
        }
        [] => Ok(Value::Integer(r)),
        _ => Err(env.error(
            ErrorId::new("ARGACCES", 1),
            "Function 'random' expected exactly 0 or 2 arguments.",
        )),
    }
}

/// `(seed <n>)`: C's `srand(n)`.
fn seed(env: &mut Environment, args: &Args) -> Eval {
    if let Value::Integer(n) = args.get(0) {
        env.rand = clipsx_runtime::random::CRand::new(*n as u32);
    }
    Ok(Value::Void)
}
