//! The function registry: every builtin is registered once, with its name, its arity (checked
//! by the reader, as CLIPS does) and its implementation.

use crate::env::Environment;
use crate::eval::{Eval, Frame};
use crate::value::Value;
use clipsx_lang::ast::Expr;
use clipsx_lang::Arity;
use std::collections::HashMap;

/// Index of a builtin in its [`Registry`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct FunctionId(u32);

/// A builtin that receives its arguments evaluated.
pub type StrictFn = fn(&mut Environment, &Args) -> Eval;
/// A builtin that evaluates its own arguments (`and`, `or`, ...).
pub type LazyFn = fn(&mut Environment, &mut Frame, &[Expr]) -> Eval;

#[derive(Clone, Copy)]
pub enum Implementation {
    Strict(StrictFn),
    Lazy(LazyFn),
    /// A special form whose syntax the reader handles (`if`, `bind`, ...); the evaluator
    /// runs it from its AST node.
    SpecialForm,
}

#[derive(Clone)]
pub struct Builtin {
    pub name: &'static str,
    pub arity: Arity,
    pub implementation: Implementation,
}

#[derive(Default)]
pub struct Registry {
    functions: Vec<Builtin>,
    by_name: HashMap<&'static str, FunctionId>,
}

impl Registry {
    /// Adds (or replaces) a builtin.
    pub fn register(&mut self, builtin: Builtin) -> FunctionId {
        if let Some(&id) = self.by_name.get(builtin.name) {
            self.functions[id.0 as usize] = builtin;
            return id;
        }
        let id = FunctionId(self.functions.len() as u32);
        self.by_name.insert(builtin.name, id);
        self.functions.push(builtin);
        id
    }

    pub fn strict(&mut self, name: &'static str, arity: Arity, f: StrictFn) {
        self.register(Builtin { name, arity, implementation: Implementation::Strict(f) });
    }

    pub fn lazy(&mut self, name: &'static str, arity: Arity, f: LazyFn) {
        self.register(Builtin { name, arity, implementation: Implementation::Lazy(f) });
    }

    pub fn special_form(&mut self, name: &'static str) {
        self.register(Builtin { name, arity: Arity::ANY, implementation: Implementation::SpecialForm });
    }

    pub fn lookup(&self, name: &str) -> Option<FunctionId> {
        self.by_name.get(name).copied()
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
    pub values: Vec<Value>,
}

impl Args<'_> {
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
