//! Generic function commands: `call-next-method`, `override-next-method`, `next-methodp`,
//! `call-specific-method`, `undefmethod`, `undefgeneric`, `list-defmethods`, `ppdefmethod`,
//! `get-defmethod-list`, `preview-generic`.

use clipsx_lang::diagnostic::ErrorId;
use clipsx_lang::Arity;
use clipsx_runtime::function::OnError;
use clipsx_runtime::generic::describe_method;
use clipsx_runtime::modules::bare_name;
use clipsx_runtime::{ArgTypes, Args, Environment, Eval, Multifield, Registry, Types, Value};

const NAME: Types = Types::SYMBOL;
const INDEX: Types = Types::INTEGER.or(Types::SYMBOL);

pub fn install(r: &mut Registry) {
    r.strict("call-next-method", Arity::exactly(0), |e, _| {
        e.call_next_method()
    })
    .doc("the value of the next most specific applicable method");
    r.lazy("override-next-method", Arity::ANY, |e, frame, args| {
        let values = e.eval_args_deeper(args, frame)?;
        e.override_next_method(values)
    })
    .doc("the value of the next applicable method for new arguments")
    .on_error(OnError::False);
    r.strict("next-methodp", Arity::exactly(0), |e, _| {
        e.next_methodp().map(Value::boolean)
    })
    .doc("TRUE if a shadowed method applies");
    r.strict_typed(
        "call-specific-method",
        Arity::at_least(2),
        ArgTypes {
            default: Types::ANY,
            each: &[NAME, Types::INTEGER],
        },
        call_specific_method,
    )
    .on_error(OnError::False);
    r.strict_typed(
        "undefmethod",
        Arity::exactly(2),
        ArgTypes {
            default: Types::ANY,
            each: &[NAME, INDEX],
        },
        undefmethod,
    )
    .returns(Types::VOID);
    r.strict_typed(
        "undefgeneric",
        Arity::exactly(1),
        ArgTypes::all(NAME),
        undefgeneric,
    )
    .returns(Types::VOID);
    r.strict_typed(
        "list-defmethods",
        Arity::between(0, 1),
        ArgTypes::all(NAME),
        list_defmethods,
    )
    .returns(Types::VOID);
    r.strict_typed(
        "ppdefmethod",
        Arity::between(2, 3),
        ArgTypes {
            default: Types::ANY,
            each: &[NAME, Types::INTEGER],
        },
        ppdefmethod,
    )
    .returns(Types::VOID);
    r.strict_typed(
        "get-method-restrictions",
        Arity::exactly(2),
        ArgTypes {
            default: Types::ANY,
            each: &[NAME, Types::INTEGER],
        },
        get_method_restrictions,
    )
    .doc("a method's restrictions: counts, offsets, then each parameter's query flag and classes")
    .on_error(OnError::EmptyMultifield)
    .returns(Types::MULTIFIELD);
    r.strict_typed(
        "defgeneric-module",
        Arity::exactly(1),
        ArgTypes::all(NAME),
        defgeneric_module,
    )
    .doc("the module a generic function is defined in")
    .on_error(OnError::False);
    r.strict_typed(
        "get-defmethod-list",
        Arity::between(0, 1),
        ArgTypes::all(NAME),
        get_defmethod_list,
    )
    .on_error(OnError::EmptyMultifield)
    .returns(Types::MULTIFIELD);
    r.strict_typed(
        "preview-generic",
        Arity::at_least(1),
        ArgTypes {
            default: Types::ANY,
            each: &[NAME],
        },
        preview_generic,
    )
    .returns(Types::VOID);
}

/// `[GENRCFUN3]`: no generic of that name (`quoted`: the function's name in quotes).
fn no_generic(
    env: &mut Environment,
    name: &str,
    function: &str,
    quoted: bool,
) -> clipsx_runtime::Unwind {
    let function = if quoted {
        format!("'{function}'")
    } else {
        function.to_string()
    };
    env.error(
        ErrorId::new("GENRCFUN", 3),
        format!("Unable to find generic function '{name}' in function {function}."),
    )
}

fn no_method(
    env: &mut Environment,
    name: &str,
    index: i64,
    function: &str,
) -> clipsx_runtime::Unwind {
    env.error(
        ErrorId::new("GENRCFUN", 2),
        format!("Unable to find method '{name}' #{index} in function '{function}'."),
    )
}

fn name_arg(args: &Args, i: usize) -> String {
    args.get(i).lexeme().unwrap_or("").to_string()
}

/// The generic a command names: a `MODULE::name` in that module whether exported or not (as
/// CLIPS's commands find it), a bare name as the current module sees it.
fn key_of(env: &Environment, name: &str) -> Option<String> {
    if name.contains("::") {
        let modules = env.modules();
        let (module, bare) = modules.split(name)?;
        let key = modules.key(module, bare).into_owned();
        return env.generics().get(&key).is_some().then_some(key);
    }
    env.visible_generic(name).map(|k| k.into_owned())
}

/// The index argument `i` of a method of `key`, if the generic has such a method.
fn method_index(env: &Environment, key: &str, args: &Args, i: usize) -> Option<u32> {
    let Value::Integer(n) = args.get(i) else {
        return None;
    };
    let n = u32::try_from(*n).ok()?;
    env.generic_methods(key)?.by_index(n).map(|m| m.index)
}

/// The generic named by argument 0 and the method index of argument 1, or CLIPS's error for
/// a missing generic or method.
fn generic_and_method(env: &mut Environment, args: &Args) -> Eval<(String, u32)> {
    let name = name_arg(args, 0);
    let Some(key) = key_of(env, &name) else {
        return Err(no_generic(env, &name, args.function, true));
    };
    let Some(index) = method_index(env, &key, args, 1) else {
        let n = match args.get(1) {
            Value::Integer(n) => *n,
            _ => 0,
        };
        return Err(no_method(env, &name, n, args.function));
    };
    Ok((key, index))
}

fn call_specific_method(env: &mut Environment, args: &Args) -> Eval {
    let (key, index) = generic_and_method(env, args)?;
    env.call_specific_method(&key, index, args.values[2..].to_vec())
}

fn undefmethod(env: &mut Environment, args: &Args) -> Eval {
    let name = name_arg(args, 0);
    if name == "*" {
        if !matches!(args.get(1), Value::Symbol(s) if &**s == "*") {
            return Err(env.error(
                ErrorId::new("GENRCCOM", 3),
                "Incomplete method specification for deletion.",
            ));
        }
        for key in current_module_keys(env) {
            if !env.generic_busy(&key) {
                env.undefine_method(&key, None);
            }
        }
        return Ok(Value::Void);
    }
    let Some(key) = key_of(env, &name) else {
        return Err(env.error(
            ErrorId::new("GENRCCOM", 1),
            format!("No such generic function '{name}' in function undefmethod."),
        ));
    };
    let index = match args.get(1) {
        Value::Symbol(s) if &**s == "*" => None,
        Value::Integer(n) if *n > 0 => match method_index(env, &key, args, 1) {
            Some(i) => Some(i),
            None => return Err(no_method(env, &name, *n, args.function)),
        },
        _ => {
            return Err(env.error(
                ErrorId::new("GENRCCOM", 2),
                "Expected a valid method index in function undefmethod.",
            ))
        }
    };
    if env.generic_busy(&key) {
        // Reported, but evaluation goes on, as in CLIPS.
        let _ = env.error(
            ErrorId::new("GENRCFUN", 1),
            format!(
                "Defgeneric '{}' cannot be modified while one of its methods is executing.",
                bare_name(&key)
            ),
        );
        return Ok(Value::Void);
    }
    if !env.undefine_method(&key, index) {
        return Err(env.error(
            ErrorId::new("GENRCCOM", 4),
            format!(
                "Cannot remove implicit system function method for generic function '{}'.",
                bare_name(&key)
            ),
        ));
    }
    Ok(Value::Void)
}

fn undefgeneric(env: &mut Environment, args: &Args) -> Eval {
    let name = name_arg(args, 0);
    if name == "*" {
        let keys: Vec<String> = env.generics().iter().map(|g| g.name.clone()).collect();
        for key in keys {
            env.undefine_generic(&key);
        }
        return Ok(Value::Void);
    }
    match key_of(env, &name) {
        Some(key) if env.generic_busy(&key) || env.procedure_referenced(&key) => {
            // Running or used by another construct: reported, and evaluation goes on, as
            // in CLIPS.
            let _ = env.error(
                ErrorId::new("PRNTUTIL", 4),
                format!("Unable to delete defgeneric '{name}'."),
            );
            Ok(Value::Void)
        }
        Some(key) if env.undefine_generic(&key) => Ok(Value::Void),
        _ => Err(env.error(
            ErrorId::new("PRNTUTIL", 1),
            format!("Unable to find defgeneric '{name}'."),
        )),
    }
}

/// The lines describing the methods of `key`.
fn method_lines(env: &Environment, key: &str) -> Vec<String> {
    let name = bare_name(key);
    env.generic_methods(key)
        .map(|m| m.list.iter().map(|m| describe_method(name, m)).collect())
        .unwrap_or_default()
}

/// The keys of the generics in the current module, in definition order.
fn current_module_keys(env: &Environment) -> Vec<String> {
    let modules = env.modules();
    let current = modules.current;
    env.generics()
        .iter()
        .map(|g| g.name.clone())
        .filter(|k| modules.module_of_key(k) == current)
        .collect()
}

fn list_defmethods(env: &mut Environment, args: &Args) -> Eval {
    let groups: Vec<Vec<String>> = match args.values.first() {
        Some(_) => {
            let name = name_arg(args, 0);
            let Some(key) = key_of(env, &name) else {
                return Err(no_generic(env, &name, args.function, true));
            };
            vec![method_lines(env, &key)]
        }
        None => current_module_keys(env)
            .iter()
            .map(|k| method_lines(env, k))
            .collect(),
    };
    let count: usize = groups.iter().map(Vec::len).sum();
    let mut text = String::new();
    for (i, lines) in groups.iter().enumerate() {
        for line in lines {
            text.push_str(line);
            text.push('\n');
        }
        if i + 1 < groups.len() {
            text.push('\n');
        }
    }
    if count > 0 {
        let plural = if count == 1 { "" } else { "s" };
        text.push_str(&format!("For a total of {count} method{plural}.\n"));
    }
    env.write("stdout", &text);
    Ok(Value::Void)
}

fn ppdefmethod(env: &mut Environment, args: &Args) -> Eval {
    let (key, index) = generic_and_method(env, args)?;
    let pretty = env
        .generic_methods(&key)
        .and_then(|m| m.by_index(index))
        .map(|m| m.pretty.clone())
        .unwrap_or_default();
    crate::constructs::pretty_output(env, args, 2, pretty)
}

/// `(get-method-restrictions <generic> <index>)`: as CLIPS lays it out, the minimum and
/// maximum argument counts (-1: no maximum), the number of restrictions, the 1-based position
/// of each restriction's description, then each description: TRUE if it has a query, the
/// number of classes, the classes.
fn get_method_restrictions(env: &mut Environment, args: &Args) -> Eval {
    let (key, index) = generic_and_method(env, args)?;
    let Some(method) = env
        .generic_methods(&key)
        .and_then(|m| m.by_index(index))
        .cloned()
    else {
        return Ok(Value::boolean(false));
    };
    let count = method.restrictions.len();
    let required = count - usize::from(method.wildcard);
    let max = if method.wildcard { -1 } else { count as i64 };
    let mut head = vec![
        Value::Integer(required as i64),
        Value::Integer(max),
        Value::Integer(count as i64),
    ];
    let mut body = Vec::new();
    let mut at = 3 + count as i64 + 1;
    for r in &method.restrictions {
        head.push(Value::Integer(at));
        body.push(Value::boolean(r.query.is_some()));
        body.push(Value::Integer(r.classes.len() as i64));
        body.extend(r.classes.iter().map(|c| Value::symbol(c)));
        at += 2 + r.classes.len() as i64;
    }
    head.extend(body);
    Ok(Value::Multifield(Multifield::new(head)))
}

/// `(defgeneric-module <generic>)`.
fn defgeneric_module(env: &mut Environment, args: &Args) -> Eval {
    let name = name_arg(args, 0);
    let Some(key) = key_of(env, &name) else {
        return Err(env.error(
            ErrorId::new("PRNTUTIL", 1),
            format!("Unable to find defgeneric '{name}'."),
        ));
    };
    let modules = env.modules();
    let module = modules.name(modules.module_of_key(&key)).to_string();
    Ok(Value::symbol(&module))
}

fn get_defmethod_list(env: &mut Environment, args: &Args) -> Eval {
    let keys = match args.values.first() {
        Some(_) => {
            let name = name_arg(args, 0);
            let Some(key) = key_of(env, &name) else {
                return Err(no_generic(env, &name, args.function, true));
            };
            vec![key]
        }
        None => env.generics().iter().map(|g| g.name.clone()).collect(),
    };
    let mut values = Vec::new();
    for key in keys {
        if let Some(methods) = env.generic_methods(&key) {
            for m in &methods.list {
                values.push(Value::symbol(bare_name(&key)));
                values.push(Value::Integer(i64::from(m.index)));
            }
        }
    }
    Ok(Value::Multifield(Multifield::new(values)))
}

fn preview_generic(env: &mut Environment, args: &Args) -> Eval {
    let name = name_arg(args, 0);
    let Some(key) = key_of(env, &name) else {
        return Err(no_generic(env, &name, args.function, false));
    };
    let methods = env.applicable_methods(&key, &args.values[1..])?;
    let mut text = String::new();
    if methods.is_empty() {
        text = format!("No applicable methods for {name}.\n");
    }
    for m in &methods {
        text.push_str(&describe_method(bare_name(&key), m));
        text.push('\n');
    }
    env.write("stdout", &text);
    Ok(Value::Void)
}
