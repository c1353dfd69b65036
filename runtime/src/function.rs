//! The function registry: every builtin is registered once, with its name, its arity (checked
//! by the reader, as CLIPS does) and its implementation.

use crate::env::Environment;
use crate::eval::{Eval, Frame};
use crate::value::Value;
use clipsx_lang::ast::{Expr, ResolveCache};
use clipsx_lang::Arity;
use rustc_hash::FxHashMap as HashMap;
use std::sync::atomic::{AtomicU32, Ordering};

/// Index of a builtin in its [`Registry`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct FunctionId(u32);

/// A builtin that receives its arguments evaluated.
pub type StrictFn = fn(&mut Environment, &Args) -> Eval;
/// A builtin that evaluates its own arguments (`and`, `or`, ...).
pub type LazyFn = fn(&mut Environment, &mut Frame, &[Expr]) -> Eval;

/// A host function (a Rust closure) callable from CLIPS code.
pub type HostFn = std::sync::Arc<dyn Fn(&mut Environment, &Args) -> Eval + Send + Sync>;

#[derive(Clone)]
pub enum Implementation {
    Strict(StrictFn),
    /// A closure registered by the host (`Environment::add_function`).
    Host(HostFn),
    Lazy(LazyFn),
    /// A special form whose syntax the reader handles (`if`, `bind`, ...); the evaluator
    /// runs it from its AST node.
    SpecialForm,
}

/// A set of CLIPS value types, for argument restrictions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Types(u16);

impl Types {
    pub const INTEGER: Types = Types(1);
    pub const FLOAT: Types = Types(2);
    pub const SYMBOL: Types = Types(4);
    pub const STRING: Types = Types(8);
    pub const INSTANCE_NAME: Types = Types(16);
    pub const MULTIFIELD: Types = Types(32);
    pub const FACT_ADDRESS: Types = Types(64);
    /// No value: what a command such as `(run)` returns (only in return types).
    pub const VOID: Types = Types(128);
    pub const INSTANCE_ADDRESS: Types = Types(256);
    pub const EXTERNAL_ADDRESS: Types = Types(512);
    pub const NUMBER: Types = Types(1 | 2);
    pub const LEXEME: Types = Types(4 | 8);
    pub const ANY: Types = Types(u16::MAX);

    pub const fn or(self, other: Types) -> Types {
        Types(self.0 | other.0)
    }

    pub fn contains(self, other: Types) -> bool {
        self.0 & other.0 != 0
    }

    /// Whether every type of `self` is one of `set`'s.
    pub fn within(self, set: Types) -> bool {
        self.0 & !set.0 == 0
    }

    /// The type of a value, as a one-element set.
    pub fn of(value: &Value) -> Types {
        match value {
            Value::Integer(_) => Types::INTEGER,
            Value::Float(_) => Types::FLOAT,
            Value::Symbol(_) => Types::SYMBOL,
            Value::String(_) => Types::STRING,
            Value::InstanceName(_) => Types::INSTANCE_NAME,
            Value::Multifield(_) => Types::MULTIFIELD,
            Value::Fact(_) | Value::DummyFact => Types::FACT_ADDRESS,
            Value::DummyInstance => Types::INSTANCE_ADDRESS,
            Value::NullPointer => Types::EXTERNAL_ADDRESS,
            Value::Void => Types(0),
        }
    }

    /// CLIPS's wording: "integer or float", "integer, float, symbol, string, or instance name".
    pub fn describe(self) -> String {
        let names: Vec<&str> = [
            (Types::INTEGER, "integer"),
            (Types::FLOAT, "float"),
            (Types::SYMBOL, "symbol"),
            (Types::STRING, "string"),
            (Types::INSTANCE_NAME, "instance name"),
            (Types::MULTIFIELD, "multifield"),
            (Types::FACT_ADDRESS, "fact address"),
        ]
        .into_iter()
        .filter(|(t, _)| self.contains(*t))
        .map(|(_, n)| n)
        .collect();
        match names.as_slice() {
            [] => String::new(),
            [one] => one.to_string(),
            [a, b] => format!("{a} or {b}"),
            [rest @ .., last] => format!("{}, or {last}", rest.join(", ")),
        }
    }
}

/// The types each argument of a builtin accepts.
#[derive(Clone, Copy, Debug)]
pub struct ArgTypes {
    /// For every argument not listed in `each`.
    pub default: Types,
    /// The first arguments' own restrictions.
    pub each: &'static [Types],
}

impl ArgTypes {
    pub const ANY: ArgTypes = ArgTypes {
        default: Types::ANY,
        each: &[],
    };

    pub const fn all(types: Types) -> ArgTypes {
        ArgTypes {
            default: types,
            each: &[],
        }
    }

    pub fn of(&self, index: usize) -> Types {
        self.each.get(index).copied().unwrap_or(self.default)
    }
}

#[derive(Clone)]
pub struct Builtin {
    pub name: &'static str,
    pub arity: Arity,
    pub arg_types: ArgTypes,
    pub implementation: Implementation,
    /// One line for `help`-style listings and completion: what the function returns.
    pub doc: &'static str,
    /// What the function answers when it fails (the console prints it after the error).
    pub on_error: OnError,
    /// The types of the values it can return: the reader refuses a call of it as an
    /// argument that takes none of them (`(str-cat (create$))`), as CLIPS does.
    pub returns: Types,
}

/// The value a builtin answers when it fails, which CLIPS's console prints after the error
/// message (`(/ 2 ?x)` with `?x` a symbol prints its error, then `0.0`). CLIPS picks it from
/// the function's return type; a function may answer another value for one of its own errors
/// ([`Environment::fail_with`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum OnError {
    /// No value (a command such as `facts`): the console prints nothing.
    #[default]
    Nothing,
    False,
    EmptyString,
    Nil,
    Zero,
    ZeroFloat,
    EmptyMultifield,
}

impl OnError {
    pub fn value(self) -> Option<Value> {
        Some(match self {
            OnError::Nothing => return None,
            OnError::False => Value::boolean(false),
            OnError::EmptyString => Value::string(""),
            OnError::Nil => Value::symbol("nil"),
            OnError::Zero => Value::Integer(0),
            OnError::ZeroFloat => Value::Float(0.0),
            OnError::EmptyMultifield => Value::Multifield(Default::default()),
        })
    }
}

/// The builtin just registered, to attach its documentation:
/// `r.strict("abs", Arity::exactly(1), abs).doc("the absolute value of a number");`
pub struct Registered<'a>(&'a mut Builtin);

impl Registered<'_> {
    pub fn doc(self, text: &'static str) -> Self {
        self.0.doc = text;
        self
    }

    /// The types of value the function returns (see [`Builtin::returns`]).
    pub fn returns(self, types: Types) -> Self {
        self.0.returns = types;
        self
    }

    /// The value the function answers when it fails (see [`OnError`]).
    pub fn on_error(self, value: OnError) -> Self {
        self.0.on_error = value;
        self
    }
}

pub struct Registry {
    functions: Vec<Builtin>,
    by_name: HashMap<&'static str, FunctionId>,
    /// This registry's identity among every registry of the process (never 0): what a
    /// call's [`ResolveCache`] records next to the function's index, so an index one
    /// registry stored is never taken for another's.
    stamp: u32,
}

impl Default for Registry {
    fn default() -> Self {
        static NEXT: AtomicU32 = AtomicU32::new(1);
        Registry {
            functions: Vec::new(),
            by_name: HashMap::default(),
            stamp: NEXT.fetch_add(1, Ordering::Relaxed),
        }
    }
}

impl Registry {
    /// A copy of every function under a new identity (a call's cached index is only ever
    /// used with the registry that filled it).
    pub fn duplicate(&self) -> Registry {
        Registry {
            functions: self.functions.clone(),
            by_name: self.by_name.clone(),
            ..Registry::default()
        }
    }

    /// Adds (or replaces) a builtin.
    pub fn register(&mut self, builtin: Builtin) -> Registered<'_> {
        let id = match self.by_name.get(builtin.name) {
            Some(&id) => {
                self.functions[id.0 as usize] = builtin;
                id
            }
            None => {
                let id = FunctionId(self.functions.len() as u32);
                self.by_name.insert(builtin.name, id);
                self.functions.push(builtin);
                id
            }
        };
        Registered(&mut self.functions[id.0 as usize])
    }

    pub fn strict(&mut self, name: &'static str, arity: Arity, f: StrictFn) -> Registered<'_> {
        self.strict_typed(name, arity, ArgTypes::ANY, f)
    }

    /// A builtin whose arguments are restricted to `arg_types`: constants of another type are
    /// refused while reading, other values when the call is evaluated.
    pub fn strict_typed(
        &mut self,
        name: &'static str,
        arity: Arity,
        arg_types: ArgTypes,
        f: StrictFn,
    ) -> Registered<'_> {
        self.register(Builtin {
            name,
            arity,
            arg_types,
            implementation: Implementation::Strict(f),
            doc: "",
            on_error: OnError::Nothing,
            returns: Types::ANY,
        })
    }

    pub fn lazy(&mut self, name: &'static str, arity: Arity, f: LazyFn) -> Registered<'_> {
        self.register(Builtin {
            name,
            arity,
            arg_types: ArgTypes::ANY,
            implementation: Implementation::Lazy(f),
            doc: "",
            on_error: OnError::Nothing,
            returns: Types::ANY,
        })
    }

    pub fn special_form(&mut self, name: &'static str) -> Registered<'_> {
        self.register(Builtin {
            name,
            arity: Arity::ANY,
            arg_types: ArgTypes::ANY,
            implementation: Implementation::SpecialForm,
            doc: "",
            on_error: OnError::Nothing,
            returns: Types::ANY,
        })
    }

    pub fn lookup(&self, name: &str) -> Option<FunctionId> {
        self.by_name.get(name).copied()
    }

    /// [`Registry::lookup`], remembered in `cache` (a call's): the next call with the same
    /// cache is an index, no hashing. Sound because a name, once registered, keeps its id
    /// for the registry's life (registering it again replaces the builtin in place, and
    /// nothing is ever removed); a name not found is not remembered.
    pub fn lookup_cached(&self, name: &str, cache: &ResolveCache) -> Option<FunctionId> {
        let packed = cache.get();
        if (packed >> 32) as u32 == self.stamp {
            return Some(FunctionId(packed as u32));
        }
        let id = self.lookup(name)?;
        cache.set((u64::from(self.stamp) << 32) | u64::from(id.0));
        Some(id)
    }

    pub fn get(&self, id: FunctionId) -> &Builtin {
        &self.functions[id.0 as usize]
    }

    /// Every function name, in registration order.
    pub fn names(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.functions.iter().map(|b| b.name)
    }
}

/// The evaluated arguments of a call, with the function's name for error messages.
pub struct Args<'a> {
    pub function: &'a str,
    pub values: ArgValues,
}

/// The values of a call's arguments: most calls have four or fewer, which are kept in place,
/// so collecting them allocates nothing.
pub type ArgValues = smallvec::SmallVec<[Value; 4]>;

impl<'a> Args<'a> {
    /// The arguments `values` of a call of `function`.
    pub fn new(function: &'a str, values: impl Into<ArgValues>) -> Args<'a> {
        Args {
            function,
            values: values.into(),
        }
    }

    /// One argument, for a message about it.
    pub fn one(function: &'a str, value: Value) -> Args<'a> {
        let mut values = ArgValues::new();
        values.push(value);
        Args { function, values }
    }

    pub fn len(&self) -> usize {
        self.values.len()
    }

    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    pub fn get(&self, i: usize) -> &Value {
        &self.values[i]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn nothing(_: &mut Environment, _: &Args) -> Eval {
        Ok(Value::Void)
    }

    fn one(_: &mut Environment, _: &Args) -> Eval {
        Ok(Value::Integer(1))
    }

    #[test]
    fn a_cached_lookup_answers_the_id_and_survives_re_registration() {
        let mut r = Registry::default();
        r.strict("a", Arity::ANY, nothing);
        r.strict("b", Arity::ANY, nothing);
        let cache = ResolveCache::default();
        let id = r.lookup_cached("b", &cache);
        assert_eq!(id, r.lookup("b"));
        assert_ne!(cache.get(), 0);
        // Registering the name again replaces the builtin under the same id.
        r.strict("b", Arity::exactly(1), one);
        assert_eq!(r.lookup_cached("b", &cache), id);
        assert_eq!(r.get(id.unwrap()).arity, Arity::exactly(1));
    }

    #[test]
    fn a_name_not_found_is_not_remembered() {
        let mut r = Registry::default();
        let cache = ResolveCache::default();
        assert_eq!(r.lookup_cached("later", &cache), None);
        assert_eq!(cache.get(), 0);
        r.strict("later", Arity::ANY, nothing);
        assert_eq!(r.lookup_cached("later", &cache), r.lookup("later"));
    }

    #[test]
    fn another_registry_does_not_take_an_index_it_did_not_store() {
        let mut first = Registry::default();
        first.strict("x", Arity::ANY, nothing);
        first.strict("y", Arity::ANY, nothing);
        let mut second = Registry::default();
        second.strict("y", Arity::ANY, nothing);
        let cache = ResolveCache::default();
        assert_eq!(first.lookup_cached("y", &cache), first.lookup("y"));
        // The same call evaluated by another environment resolves in its own registry.
        assert_eq!(second.lookup_cached("y", &cache), second.lookup("y"));
        assert_ne!(first.lookup("y"), second.lookup("y"));
    }
}
