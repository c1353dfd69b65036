//! CLIPS's error code: `get-error`, `set-error`, `clear-error`, and the helpers the builtins
//! that set it use (`read` sets `EOF`, `READ_ERROR` or `LOGICAL_NAME_ERROR`, `read-number`
//! `READ_ERROR`, `string-to-field` `EOF` or `INVALID_ARGUMENT`, the math functions that can
//! fail `DOMAIN_ERROR`, `ARGUMENT_OVERFLOW` or `SINGULARITY_AT_ASYMPTOTE`; `reset` and
//! `clear` set it back to FALSE).

use clipsx_lang::Arity;
use clipsx_runtime::{Environment, Registry, Types, Value};

/// The error code of one environment (FALSE when no error is recorded).
struct ErrorCode(Value);

impl Default for ErrorCode {
    fn default() -> Self {
        ErrorCode(Value::boolean(false))
    }
}

pub fn install(r: &mut Registry) {
    r.strict("get-error", Arity::exactly(0), |e, _| Ok(get(e)))
        .doc("the error code last set (by set-error or a function that failed), or FALSE");
    r.strict("set-error", Arity::exactly(1), |e, a| {
        set(e, a.get(0).clone());
        Ok(Value::Void)
    })
    .doc("nothing; makes its argument the error code get-error answers")
    .returns(Types::VOID);
    r.strict("clear-error", Arity::exactly(0), |e, _| {
        let old = get(e);
        clear(e);
        Ok(old)
    })
    .doc("the error code, which it sets back to FALSE");
}

pub(crate) fn get(env: &mut Environment) -> Value {
    env.extension_mut::<ErrorCode>().0.clone()
}

pub(crate) fn set(env: &mut Environment, value: Value) {
    env.extension_mut::<ErrorCode>().0 = value;
}

/// Sets the error code to a symbol (`EOF`, `READ_ERROR`, ...).
pub(crate) fn set_symbol(env: &mut Environment, name: &str) {
    set(env, Value::symbol(name));
}

pub(crate) fn clear(env: &mut Environment) {
    set(env, Value::boolean(false));
}
