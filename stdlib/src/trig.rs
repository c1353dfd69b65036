//! Trigonometric and hyperbolic functions, their inverses, and angle conversions. Each takes
//! one number and gives a float; arguments outside a function's domain, or at one of its
//! asymptotes, are errors with CLIPS's `[EMATHFUN]` messages.

use crate::args::number;
use crate::error_code;
use clipsx_lang::diagnostic::ErrorId;
use clipsx_lang::Arity;
use clipsx_runtime::function::OnError;
use clipsx_runtime::{ArgTypes, Args, Environment, Eval, Registry, Types, Unwind, Value};
use std::f64::consts::{FRAC_PI_2, PI};

const NUMBER: ArgTypes = ArgTypes::all(Types::NUMBER);

/// Below this magnitude, a denominator (cos for tan and sec, sin for csc and cot) is taken as
/// zero: the argument is at an asymptote.
const ASYMPTOTE: f64 = 1e-15;

/// Why a math function refused its argument.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum MathError {
    Domain,
    Overflow,
    Singularity,
}

pub(crate) fn math_error(env: &mut Environment, function: &str, e: MathError) -> Unwind {
    let (n, text) = match e {
        MathError::Domain => (1, format!("Domain error for '{function}' function.")),
        MathError::Overflow => (2, format!("Argument overflow for '{function}' function.")),
        MathError::Singularity => (
            3,
            format!("Singularity at asymptote in '{function}' function."),
        ),
    };
    let code = [
        "DOMAIN_ERROR",
        "ARGUMENT_OVERFLOW",
        "SINGULARITY_AT_ASYMPTOTE",
    ][usize::from(n) - 1];
    error_code::set_symbol(env, code);
    env.error(ErrorId::new("EMATHFUN", n), text)
}

/// The math functions that can fail: each clears the error code (`get-error`) when it
/// succeeds, as CLIPS's do before they start.
const CAN_FAIL: [&str; 20] = [
    "tan", "sec", "csc", "cot", "acos", "asin", "atan2", "asec", "acsc", "csch", "coth", "acosh",
    "atanh", "asech", "acsch", "acoth", "log", "log10", "sqrt", "**",
];

/// The value of a math function that succeeded (see [`CAN_FAIL`]).
pub(crate) fn succeeded(env: &mut Environment, function: &str, value: f64) -> Eval {
    if CAN_FAIL.contains(&function) {
        error_code::clear(env);
    }
    Ok(Value::Float(value))
}

/// Applies `f` to the single numeric argument.
pub(crate) fn unary(
    env: &mut Environment,
    args: &Args,
    f: fn(f64) -> Result<f64, MathError>,
) -> Eval {
    let x = number(env, args, 0)?.as_f64();
    match f(x) {
        Ok(y) => succeeded(env, args.function, y),
        Err(e) => Err(math_error(env, args.function, e)),
    }
}

/// `1 / d`, unless `d` is within [`ASYMPTOTE`] of zero.
fn reciprocal(d: f64) -> Result<f64, MathError> {
    if d.abs() < ASYMPTOTE {
        Err(MathError::Singularity)
    } else {
        Ok(1.0 / d)
    }
}

fn domain(ok: bool, value: impl FnOnce() -> f64) -> Result<f64, MathError> {
    if ok {
        Ok(value())
    } else {
        Err(MathError::Domain)
    }
}

/// The reciprocal hyperbolic functions: a singularity at zero, an overflow next to it.
fn near_zero(x: f64) -> Result<(), MathError> {
    if x == 0.0 {
        Err(MathError::Singularity)
    } else if x.abs() <= 1e-25 {
        Err(MathError::Overflow)
    } else {
        Ok(())
    }
}

macro_rules! unary_fns {
    ($r:ident; $($name:literal => $f:expr, $doc:literal;)*) => {
        $(
            $r.strict_typed($name, Arity::exactly(1), NUMBER, |e, a| unary(e, a, $f))
                .doc($doc)
                .on_error(OnError::ZeroFloat)
                .returns(Types::FLOAT);
        )*
    };
}

pub fn install(r: &mut Registry) {
    unary_fns! { r;
        "sin" => |x| Ok(x.sin()), "the sine of an angle in radians";
        "cos" => |x| Ok(x.cos()), "the cosine of an angle in radians";
        "tan" => |x| reciprocal(x.cos()).map(|c| x.sin() * c), "the tangent of an angle in radians";
        "sec" => |x| reciprocal(x.cos()), "the secant of an angle in radians";
        "csc" => |x| reciprocal(x.sin()), "the cosecant of an angle in radians";
        "cot" => |x| reciprocal(x.sin()).map(|s| x.cos() * s), "the cotangent of an angle in radians";
        "asin" => |x| domain((-1.0..=1.0).contains(&x), || x.asin()), "the arc sine, in radians";
        "acos" => |x| domain((-1.0..=1.0).contains(&x), || x.acos()), "the arc cosine, in radians";
        "atan" => |x| Ok(x.atan()), "the arc tangent, in radians";
        "asec" => |x| domain(!(x > -1.0 && x < 1.0), || (1.0 / x).acos()), "the arc secant, in radians";
        "acsc" => |x| domain(!(x > -1.0 && x < 1.0), || (1.0 / x).asin()), "the arc cosecant, in radians";
        "acot" => |x| Ok(if x.abs() <= 1e-25 { FRAC_PI_2 } else { (1.0 / x).atan() }), "the arc cotangent, in radians";
        "sinh" => |x| Ok(x.sinh()), "the hyperbolic sine";
        "cosh" => |x| Ok(x.cosh()), "the hyperbolic cosine";
        "tanh" => |x| Ok(x.tanh()), "the hyperbolic tangent";
        "sech" => |x| Ok(1.0 / x.cosh()), "the hyperbolic secant";
        "csch" => |x| near_zero(x).map(|_| 1.0 / x.sinh()), "the hyperbolic cosecant";
        "coth" => |x| near_zero(x).map(|_| 1.0 / x.tanh()), "the hyperbolic cotangent";
        "asinh" => |x| Ok((x + (x * x + 1.0).sqrt()).ln()), "the inverse hyperbolic sine";
        "acosh" => |x| domain(x >= 1.0, || (x + (x * x - 1.0).sqrt()).ln()), "the inverse hyperbolic cosine";
        "atanh" => |x| domain(x > -1.0 && x < 1.0, || 0.5 * ((1.0 + x) / (1.0 - x)).ln()), "the inverse hyperbolic tangent";
        "asech" => |x| domain(x > 0.0 && x <= 1.0, || (1.0 / x + (1.0 / (x * x) - 1.0).sqrt()).ln()), "the inverse hyperbolic secant";
        "acsch" => |x| domain(x != 0.0, || (1.0 / x + (1.0 / (x * x) + 1.0).sqrt()).ln()), "the inverse hyperbolic cosecant";
        "acoth" => |x| domain(!(-1.0..=1.0).contains(&x), || 0.5 * ((x + 1.0) / (x - 1.0)).ln()), "the inverse hyperbolic cotangent";
        "deg-rad" => |x| Ok(x * PI / 180.0), "degrees converted to radians";
        "rad-deg" => |x| Ok(x * 180.0 / PI), "radians converted to degrees";
        "deg-grad" => |x| Ok(x / 0.9), "degrees converted to gradians";
        "grad-deg" => |x| Ok(x * 0.9), "gradians converted to degrees";
    }
    r.strict_typed("atan2", Arity::exactly(2), NUMBER, atan2)
        .doc("the angle of the point (x, y) given as (atan2 y x), in radians")
        .on_error(OnError::ZeroFloat)
        .returns(Types::FLOAT);
    r.strict_typed("pi", Arity::exactly(0), NUMBER, |_, _| Ok(Value::Float(PI)))
        .doc("the constant pi");
}

fn atan2(env: &mut Environment, args: &Args) -> Eval {
    let y = number(env, args, 0)?.as_f64();
    let x = number(env, args, 1)?.as_f64();
    if x == 0.0 && y == 0.0 {
        return Err(math_error(env, "atan2", MathError::Domain));
    }
    succeeded(env, "atan2", y.atan2(x))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn asymptotes_and_domains() {
        assert_eq!(reciprocal(0.0), Err(MathError::Singularity));
        assert_eq!(reciprocal(2.0), Ok(0.5));
        assert_eq!(near_zero(0.0), Err(MathError::Singularity));
        assert_eq!(near_zero(1e-30), Err(MathError::Overflow));
        assert_eq!(domain(false, || 1.0), Err(MathError::Domain));
    }
}
