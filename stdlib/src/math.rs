//! Arithmetic and numeric comparison.

use crate::args::{number, Number};
use crate::trig::{math_error, succeeded, unary, MathError};
use clipsx_lang::diagnostic::ErrorId;
use clipsx_lang::Arity;
use clipsx_runtime::function::OnError;
use clipsx_runtime::{ArgTypes, Args, Environment, Eval, Registry, Types, Value};

const NUMBERS: ArgTypes = ArgTypes::all(Types::NUMBER);

pub fn install(r: &mut Registry) {
    r.strict_typed(
        "random",
        Arity::between(0, 2),
        ArgTypes::all(Types::INTEGER),
        random,
    )
    .doc("a pseudo-random integer, optionally within [start, end]")
    .returns(Types::INTEGER);
    r.strict_typed(
        "seed",
        Arity::exactly(1),
        ArgTypes::all(Types::INTEGER),
        seed,
    )
    .doc("nothing; seeds the random number generator")
    .returns(Types::VOID);
    r.strict_typed("+", Arity::at_least(2), NUMBERS, add)
        .doc("the sum of the arguments (integer while all are integers)")
        .on_error(OnError::Zero)
        .returns(Types::NUMBER);
    r.strict_typed("-", Arity::at_least(2), NUMBERS, subtract)
        .doc("the first argument minus the others")
        .on_error(OnError::Zero)
        .returns(Types::NUMBER);
    r.strict_typed("*", Arity::at_least(2), NUMBERS, multiply)
        .doc("the product of the arguments")
        .on_error(OnError::Zero)
        .returns(Types::NUMBER);
    r.strict_typed("/", Arity::at_least(2), NUMBERS, divide)
        .doc("the first argument divided by the others, as a float")
        .on_error(OnError::ZeroFloat)
        .returns(Types::FLOAT);
    r.strict_typed("div", Arity::at_least(2), NUMBERS, integer_divide)
        .doc("the integer quotient of the arguments' integer parts")
        .on_error(OnError::Zero)
        .returns(Types::INTEGER);
    r.strict_typed("=", Arity::at_least(2), NUMBERS, |e, a| {
        compare(e, a, |o| o == std::cmp::Ordering::Equal)
    })
    .doc("TRUE if all the numbers are equal")
    .on_error(OnError::False);
    r.strict_typed("<>", Arity::at_least(2), NUMBERS, not_equal)
        .doc("TRUE if the first number differs from every other")
        .on_error(OnError::False);
    r.strict_typed("!=", Arity::at_least(2), NUMBERS, not_equal)
        .doc("the same as <>")
        .on_error(OnError::False);
    r.strict_typed("<", Arity::at_least(2), NUMBERS, |e, a| {
        compare(e, a, |o| o == std::cmp::Ordering::Less)
    })
    .doc("TRUE if the numbers are strictly increasing")
    .on_error(OnError::False);
    r.strict_typed("<=", Arity::at_least(2), NUMBERS, |e, a| {
        compare(e, a, |o| o != std::cmp::Ordering::Greater)
    })
    .doc("TRUE if the numbers are non-decreasing")
    .on_error(OnError::False);
    r.strict_typed(">", Arity::at_least(2), NUMBERS, |e, a| {
        compare(e, a, |o| o == std::cmp::Ordering::Greater)
    })
    .doc("TRUE if the numbers are strictly decreasing")
    .on_error(OnError::False);
    r.strict_typed(">=", Arity::at_least(2), NUMBERS, |e, a| {
        compare(e, a, |o| o != std::cmp::Ordering::Less)
    })
    .doc("TRUE if the numbers are non-increasing")
    .on_error(OnError::False);
    r.strict_typed("abs", Arity::exactly(1), NUMBERS, abs)
        .doc("the absolute value of a number, of the same type")
        .on_error(OnError::Zero)
        .returns(Types::NUMBER);
    r.strict_typed("min", Arity::at_least(1), NUMBERS, |e, a| {
        extremum(e, a, std::cmp::Ordering::Less)
    })
    .doc("the smallest argument (the first of equals)")
    .on_error(OnError::Zero)
    .returns(Types::NUMBER);
    r.strict_typed("max", Arity::at_least(1), NUMBERS, |e, a| {
        extremum(e, a, std::cmp::Ordering::Greater)
    })
    .doc("the largest argument (the first of equals)")
    .on_error(OnError::Zero)
    .returns(Types::NUMBER);
    r.strict_typed("integer", Arity::exactly(1), NUMBERS, |e, a| {
        Ok(Value::Integer(match number(e, a, 0)? {
            Number::Integer(i) => i,
            Number::Float(f) => c_truncate(f),
        }))
    })
    .doc("a number truncated to an integer")
    .on_error(OnError::Zero)
    .returns(Types::INTEGER);
    r.strict_typed("float", Arity::exactly(1), NUMBERS, |e, a| {
        Ok(Value::Float(number(e, a, 0)?.as_f64()))
    })
    .doc("a number converted to a float")
    .on_error(OnError::ZeroFloat)
    .returns(Types::FLOAT);
    r.strict_typed("round", Arity::exactly(1), NUMBERS, |e, a| {
        Ok(Value::Integer(match number(e, a, 0)? {
            Number::Integer(i) => i,
            Number::Float(f) => c_truncate(f.round()),
        }))
    })
    .doc("a number rounded to the nearest integer, halves away from zero")
    .on_error(OnError::Zero)
    .returns(Types::INTEGER);
    r.strict_typed("mod", Arity::exactly(2), NUMBERS, modulus)
        .doc("the remainder of truncated division, float if either argument is")
        .on_error(OnError::Zero)
        .returns(Types::NUMBER);
    r.strict_typed("sqrt", Arity::exactly(1), NUMBERS, |e, a| {
        unary(e, a, |x| {
            if x < 0.0 {
                Err(MathError::Domain)
            } else {
                Ok(x.sqrt())
            }
        })
    })
    .doc("the square root of a non-negative number")
    .on_error(OnError::ZeroFloat)
    .returns(Types::FLOAT);
    r.strict_typed("exp", Arity::exactly(1), NUMBERS, |e, a| {
        unary(e, a, |x| Ok(x.exp()))
    })
    .doc("e raised to a power")
    .on_error(OnError::ZeroFloat)
    .returns(Types::FLOAT);
    r.strict_typed("log", Arity::exactly(1), NUMBERS, |e, a| {
        unary(e, a, |x| logarithm(x, f64::ln))
    })
    .doc("the natural logarithm of a positive number")
    .on_error(OnError::ZeroFloat)
    .returns(Types::FLOAT);
    r.strict_typed("log10", Arity::exactly(1), NUMBERS, |e, a| {
        unary(e, a, |x| logarithm(x, f64::log10))
    })
    .doc("the base-10 logarithm of a positive number")
    .on_error(OnError::ZeroFloat)
    .returns(Types::FLOAT);
    r.strict_typed("**", Arity::exactly(2), NUMBERS, power)
        .doc("the first argument raised to the power of the second, as a float")
        .on_error(OnError::ZeroFloat)
        .returns(Types::FLOAT);
}

fn logarithm(x: f64, f: fn(f64) -> f64) -> Result<f64, MathError> {
    if x < 0.0 {
        Err(MathError::Domain)
    } else if x == 0.0 {
        Err(MathError::Overflow)
    } else {
        Ok(f(x))
    }
}

/// `(** base exponent)`: zero has no non-positive powers, a negative base only whole ones.
fn power(env: &mut Environment, args: &Args) -> Eval {
    let base = number(env, args, 0)?.as_f64();
    let exponent = number(env, args, 1)?.as_f64();
    if (base == 0.0 && exponent <= 0.0) || (base < 0.0 && exponent.trunc() != exponent) {
        return Err(math_error(env, "**", MathError::Domain));
    }
    succeeded(env, "**", base.powf(exponent))
}

/// C's `(long long)` conversion of a double as CLIPS's host does it: the integer part, or the
/// minimum integer when the value does not fit (x86's "integer indefinite").
pub(crate) fn c_truncate(f: f64) -> i64 {
    const LIMIT: f64 = 9_223_372_036_854_775_808.0; // 2^63
    if f.is_nan() || f >= LIMIT || f < -LIMIT {
        i64::MIN
    } else {
        f as i64
    }
}

fn overflow(env: &mut Environment, function: &str) -> clipsx_runtime::Unwind {
    env.error(
        ErrorId::new("PRNTUTIL", 17),
        format!("Over or underflow of long long integer in '{function}' function."),
    )
}

fn abs(env: &mut Environment, args: &Args) -> Eval {
    Ok(match number(env, args, 0)? {
        Number::Integer(i) => Value::Integer(i.wrapping_abs()),
        Number::Float(f) => Value::Float(if f < 0.0 { -f } else { f }),
    })
}

/// `min`/`max`: the argument that is `wanted` relative to all others; ties keep the first.
fn extremum(env: &mut Environment, args: &Args, wanted: std::cmp::Ordering) -> Eval {
    let mut best = number(env, args, 0)?;
    for i in 1..args.len() {
        let next = number(env, args, i)?;
        if ordering(next, best) == wanted {
            best = next;
        }
    }
    Ok(best.into_value())
}

/// `(mod a b)`: `a - trunc(a / b) * b`.
fn modulus(env: &mut Environment, args: &Args) -> Eval {
    let a = number(env, args, 0)?;
    let b = number(env, args, 1)?;
    if b.as_f64() == 0.0 {
        return Err(divide_by_zero(env, "mod"));
    }
    match (a, b) {
        (Number::Integer(x), Number::Integer(y)) => match x.checked_rem(y) {
            Some(r) => Ok(Value::Integer(r)),
            None => Err(overflow(env, "mod")),
        },
        (x, y) => {
            let (x, y) = (x.as_f64(), y.as_f64());
            Ok(Value::Float(x - (x / y).trunc() * y))
        }
    }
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
            let e = divide_by_zero(env, "/");
            return Err(env.fail_with(e, Value::Float(1.0)));
        }
        acc /= d;
    }
    Ok(Value::Float(acc))
}

/// `div`: integer division of the integer parts.
fn integer_divide(env: &mut Environment, args: &Args) -> Eval {
    let whole = |n: Number| match n {
        Number::Integer(i) => i,
        Number::Float(f) => c_truncate(f),
    };
    let mut acc = whole(number(env, args, 0)?);
    for i in 1..args.len() {
        let d = whole(number(env, args, i)?);
        if d == 0 {
            let e = divide_by_zero(env, "div");
            return Err(env.fail_with(e, Value::Integer(1)));
        }
        acc = match acc.checked_div(d) {
            Some(q) => q,
            None => {
                let e = overflow(env, "div");
                return Err(env.fail_with(e, Value::Integer(1)));
            }
        };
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn out_of_range_floats_become_the_minimum_integer() {
        assert_eq!(c_truncate(3.9), 3);
        assert_eq!(c_truncate(-3.9), -3);
        assert_eq!(c_truncate(1e30), i64::MIN);
        assert_eq!(c_truncate(-1e30), i64::MIN);
        assert_eq!(c_truncate(f64::NAN), i64::MIN);
        assert_eq!(c_truncate(-9_223_372_036_854_775_808.0), i64::MIN);
    }

    #[test]
    fn logarithms_refuse_zero_and_negatives() {
        assert_eq!(logarithm(0.0, f64::ln), Err(MathError::Overflow));
        assert_eq!(logarithm(-1.0, f64::ln), Err(MathError::Domain));
        assert_eq!(logarithm(100.0, f64::log10), Ok(2.0));
    }
}
