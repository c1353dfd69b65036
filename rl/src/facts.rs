//! Reading the library's facts from Rust: the facts of a template, a slot by name.

use clipsx_runtime::facts::{Fact, TemplateId};
use clipsx_runtime::{Environment, Value};
use std::sync::Arc;

/// A template's id and the indices of the slots asked for (None where a slot is missing).
pub struct TemplateView {
    pub id: TemplateId,
    pub slots: Vec<Option<usize>>,
}

impl TemplateView {
    /// The view of template `name` (as written in MAIN), or None when it is not defined.
    pub fn new(env: &Environment, name: &str, slots: &[&str]) -> Option<TemplateView> {
        let id = env.find_template(name)?;
        let t = env.templates().get(id);
        Some(TemplateView {
            id,
            slots: slots.iter().map(|s| t.slot_index(s)).collect(),
        })
    }

    /// Slot `i` (in the order given to `new`) of `fact`; Void when the slot is missing.
    pub fn get<'f>(&self, fact: &'f Fact, i: usize) -> &'f Value {
        static VOID: Value = Value::Void;
        match self.slots.get(i).copied().flatten() {
            Some(k) => fact.fields.get(k).unwrap_or(&VOID),
            None => &VOID,
        }
    }

    /// The facts of this template, in index order.
    pub fn facts<'e>(&self, env: &'e Environment) -> impl Iterator<Item = &'e Arc<Fact>> + 'e {
        env.facts().of_template(self.id)
    }
}

/// The text of a symbol, string or instance name; a number's printed form; "" otherwise.
pub fn text(v: &Value) -> String {
    match v {
        Value::Symbol(_) | Value::String(_) | Value::InstanceName(_) => {
            v.lexeme().unwrap_or("").to_string()
        }
        Value::Void => String::new(),
        other => other.display().to_string(),
    }
}

/// The fields of a multifield (a single field as a list of one).
pub fn fields(v: &Value) -> &[Value] {
    match v {
        Value::Multifield(m) => m.as_slice(),
        Value::Void => &[],
        other => std::slice::from_ref(other),
    }
}

/// A number as f64.
pub fn number(v: &Value) -> Option<f64> {
    match v {
        Value::Integer(i) => Some(*i as f64),
        Value::Float(f) => Some(*f),
        _ => None,
    }
}
