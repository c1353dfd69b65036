//! The fact base: templates (explicit and implied), facts with their indices and time tags,
//! and CLIPS's printed forms of both.

mod default_check;
mod ops;
mod store;
pub mod template;

pub use store::{FactStore, Modified};
pub use template::{Constraints, Slot, SlotDefault, Template, TemplateId, Templates};

use crate::value::Value;
use std::fmt::Write;

/// A fact's index, as CLIPS shows it (`f-3`, `<Fact-3>`). Indices start at 1 after each
/// `(reset)` or `(clear)` and are never reused before that.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FactId(pub u64);

impl std::fmt::Display for FactId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "f-{}", self.0)
    }
}

/// One fact. Ordered facts have a single (multifield) field; template facts one per slot.
#[derive(Clone, Debug, PartialEq)]
pub struct Fact {
    pub id: FactId,
    pub template: TemplateId,
    pub fields: Vec<Value>,
    /// Increases with every assertion and modification; recency for the agenda.
    pub timetag: u64,
}

impl Fact {
    /// `(person (name bob) (kids))` or `(list a b c)`; with `only`, the slots not in it are
    /// shown as `...` (CLIPS's watch output for `modify`).
    /// Strings are quoted but not escaped, as CLIPS lists them.
    pub fn print(&self, template: &Template, only: Option<&[usize]>) -> String {
        self.print_with(template, only, |v| v.listing_form().to_string())
    }

    /// The fact as `save-facts` writes it: strings escaped, so that it reads back.
    pub fn save_form(&self, template: &Template) -> String {
        self.print_with(template, None, |v| v.print_form().to_string())
    }

    fn print_with(
        &self,
        template: &Template,
        only: Option<&[usize]>,
        field: impl Fn(&Value) -> String,
    ) -> String {
        let mut out = String::from("(");
        out.push_str(&template.name);
        if template.implied {
            if let Some(Value::Multifield(m)) = self.fields.first() {
                for v in m.as_slice() {
                    let _ = write!(out, " {}", field(v));
                }
            }
        } else {
            // With `only`, each run of slots left out shows as one ` ...`, where it is.
            let mut in_elision = false;
            for (i, (slot, value)) in template.slots.iter().zip(&self.fields).enumerate() {
                if only.is_some_and(|o| !o.contains(&i)) {
                    if !in_elision {
                        out.push_str(" ...");
                        in_elision = true;
                    }
                    continue;
                }
                in_elision = false;
                out.push(' ');
                slot_text(&mut out, &slot.name, value, &field);
            }
        }
        out.push(')');
        out
    }

    /// The fact as `ppfact` prints it: one slot per line; with `ignore_defaults`, the slots
    /// holding their static default are left out. An ordered fact prints as in `(facts)`.
    pub fn pretty(&self, template: &Template, ignore_defaults: bool) -> String {
        if template.implied {
            return self.print(template, None);
        }
        let mut out = format!("({}", template.name);
        for (slot, value) in template.slots.iter().zip(&self.fields) {
            let is_default = matches!(&slot.default, SlotDefault::Value(d) if d.same(value));
            if ignore_defaults && is_default {
                continue;
            }
            out.push_str(" \n   ");
            slot_text(&mut out, &slot.name, value, &|v: &Value| {
                v.listing_form().to_string()
            });
        }
        out.push(')');
        out
    }

    /// The line `(facts)` and the watch trace print: `f-1     (a b)`.
    pub fn listing(&self, template: &Template, only: Option<&[usize]>) -> String {
        format!("f-{:<5} {}", self.id.0, self.print(template, only))
    }
}

/// `(name v1 v2)`: one slot of a template fact, its values written by `field`.
fn slot_text(out: &mut String, name: &str, value: &Value, field: &impl Fn(&Value) -> String) {
    out.push('(');
    out.push_str(name);
    match value {
        Value::Multifield(m) => {
            for v in m.as_slice() {
                let _ = write!(out, " {}", field(v));
            }
        }
        v => {
            let _ = write!(out, " {}", field(v));
        }
    }
    out.push(')');
}
