//! Templates at run time: slots with their defaults and constraints, resolved from a
//! deftemplate, or implied by an ordered fact's relation name.

use crate::modules::ModuleId;
use crate::value::{Multifield, Value};
use clipsx_lang::ast::{AllowedKind, Deftemplate, Expr, Literal, SlotAttributeKind};
use rustc_hash::FxHashMap as HashMap;
use std::sync::Arc;

/// Index of a template in its environment's [`Templates`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct TemplateId(pub u32);

/// What a slot gets when an assert does not give it a value.
#[derive(Clone, Debug, PartialEq)]
pub enum SlotDefault {
    /// A value fixed when the template was defined (given, or derived from the constraints).
    Value(Value),
    /// `(default-dynamic ...)`: evaluated at each assert.
    Dynamic(Vec<Expr>),
    /// `(default ?NONE)`: the assert must give a value.
    Required,
}

/// The type bits used by [`Constraints::types`] (0 means any type).
pub mod type_bits {
    pub const SYMBOL: u16 = 1;
    pub const STRING: u16 = 2;
    pub const INTEGER: u16 = 4;
    pub const FLOAT: u16 = 8;
    pub const INSTANCE_NAME: u16 = 16;
    pub const INSTANCE_ADDRESS: u16 = 32;
    pub const EXTERNAL_ADDRESS: u16 = 64;
    pub const FACT_ADDRESS: u16 = 128;

    /// The slot type bits of the single-field types in a set of function types (what a
    /// function returns or accepts, against what a slot allows).
    pub fn of_types(types: crate::function::Types) -> u16 {
        use crate::function::Types;
        [
            (Types::SYMBOL, SYMBOL),
            (Types::STRING, STRING),
            (Types::INTEGER, INTEGER),
            (Types::FLOAT, FLOAT),
            (Types::INSTANCE_NAME, INSTANCE_NAME),
            (Types::INSTANCE_ADDRESS, INSTANCE_ADDRESS),
            (Types::EXTERNAL_ADDRESS, EXTERNAL_ADDRESS),
            (Types::FACT_ADDRESS, FACT_ADDRESS),
        ]
        .into_iter()
        .filter(|(t, _)| types.contains(*t))
        .fold(0, |bits, (_, b)| bits | b)
    }
}

/// A slot's constraint attributes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Constraints {
    pub types: u16,
    pub allowed: Vec<(AllowedKind, Vec<Value>)>,
    pub range: (Option<Value>, Option<Value>),
    pub cardinality: (Option<i64>, Option<i64>),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Slot {
    pub name: String,
    pub multi: bool,
    pub default: SlotDefault,
    pub constraints: Constraints,
}

#[derive(Clone, Debug)]
pub struct Template {
    pub id: TemplateId,
    /// The bare name, as facts print it.
    pub name: String,
    /// The module it belongs to, and the key it is filed under (`name` in MAIN, `MOD::name`
    /// elsewhere); the matcher tells relations apart by key.
    pub module: ModuleId,
    pub key: String,
    /// True for the template an ordered fact's relation implies: one multifield slot.
    pub implied: bool,
    pub slots: Vec<Slot>,
    /// The deftemplate it was defined from (none for implied templates).
    pub def: Option<Arc<Deftemplate>>,
    pub pretty: String,
}

impl Template {
    pub fn slot_index(&self, name: &str) -> Option<usize> {
        self.slots.iter().position(|s| s.name == name)
    }
}

fn literal(lit: &Literal) -> Value {
    crate::eval::literal_value(lit)
}

/// Reads a slot's constraints from its attributes.
pub fn constraints_of(attributes: &[clipsx_lang::ast::SlotAttribute]) -> Constraints {
    let mut c = Constraints::default();
    for a in attributes {
        match &a.kind {
            SlotAttributeKind::Type(names) => {
                for n in names {
                    c.types |= match n.text.as_str() {
                        "SYMBOL" => type_bits::SYMBOL,
                        "STRING" => type_bits::STRING,
                        "LEXEME" => type_bits::SYMBOL | type_bits::STRING,
                        "INTEGER" => type_bits::INTEGER,
                        "FLOAT" => type_bits::FLOAT,
                        "NUMBER" => type_bits::INTEGER | type_bits::FLOAT,
                        "INSTANCE-NAME" => type_bits::INSTANCE_NAME,
                        "INSTANCE-ADDRESS" => type_bits::INSTANCE_ADDRESS,
                        "INSTANCE" => type_bits::INSTANCE_NAME | type_bits::INSTANCE_ADDRESS,
                        "EXTERNAL-ADDRESS" => type_bits::EXTERNAL_ADDRESS,
                        "FACT-ADDRESS" => type_bits::FACT_ADDRESS,
                        _ => 0,
                    }
                }
            }
            SlotAttributeKind::Allowed {
                kind,
                values: Some(values),
            } => c
                .allowed
                .push((*kind, values.iter().map(literal).collect())),
            SlotAttributeKind::Range { low, high } => {
                c.range = (low.as_ref().map(literal), high.as_ref().map(literal))
            }
            SlotAttributeKind::Cardinality { low, high } => c.cardinality = (*low, *high),
            _ => {}
        }
    }
    c
}

/// The default CLIPS derives from a slot's constraints when it gives none: the first allowed
/// value, else the range's low end (its high end if the low one is ?VARIABLE), else the "zero"
/// of the first allowed type (`nil`, `""`, `0`, `0.0`, `[nil]`, `<Dummy Instance>`,
/// `<Dummy Fact>`, `<Pointer-C-(nil)>`). A multislot gets its minimum cardinality of such values.
pub fn derived_default(slot_multi: bool, c: &Constraints) -> Value {
    let single = derived_single(c);
    if slot_multi {
        let n = c.cardinality.0.unwrap_or(0).max(0) as usize;
        Value::Multifield(Multifield::new(vec![single; n]))
    } else {
        single
    }
}

fn derived_single(c: &Constraints) -> Value {
    use type_bits::*;
    let types = if c.types == 0 { u16::MAX } else { c.types };
    let applies = |kind: AllowedKind| -> bool {
        match kind {
            AllowedKind::Values | AllowedKind::Classes => true,
            AllowedKind::Symbols => types & SYMBOL != 0,
            AllowedKind::Strings => types & STRING != 0,
            AllowedKind::Lexemes => types & (SYMBOL | STRING) != 0,
            AllowedKind::Integers => types & INTEGER != 0,
            AllowedKind::Floats => types & FLOAT != 0,
            AllowedKind::Numbers => types & (INTEGER | FLOAT) != 0,
            AllowedKind::InstanceNames => types & INSTANCE_NAME != 0,
        }
    };
    // The first type CLIPS considers, in its order of preference.
    let first = [
        SYMBOL,
        STRING,
        INTEGER,
        FLOAT,
        INSTANCE_NAME,
        INSTANCE_ADDRESS,
        FACT_ADDRESS,
        EXTERNAL_ADDRESS,
    ]
    .into_iter()
    .find(|t| types & t != 0)
    .unwrap_or(SYMBOL);
    for (kind, values) in &c.allowed {
        let of_first_type = values.iter().find(|v| value_type_bit(v) == first);
        if applies(*kind) {
            if let Some(v) = of_first_type.or(values.first()) {
                if value_type_bit(v) & types != 0 {
                    return v.clone();
                }
            }
        }
    }
    if first == INTEGER || first == FLOAT {
        // The range's low end, else (`?VARIABLE` there) its high end.
        if let Some(lo) = c.range.0.as_ref().or(c.range.1.as_ref()) {
            return match (first, lo) {
                (INTEGER, Value::Float(f)) => Value::Integer(*f as i64),
                (FLOAT, Value::Integer(i)) => Value::Float(*i as f64),
                (_, v) => v.clone(),
            };
        }
    }
    match first {
        STRING => Value::string(""),
        INTEGER => Value::Integer(0),
        FLOAT => Value::Float(0.0),
        INSTANCE_NAME => Value::InstanceName("nil".into()),
        INSTANCE_ADDRESS => Value::DummyInstance,
        FACT_ADDRESS => Value::DummyFact,
        EXTERNAL_ADDRESS => Value::NullPointer,
        _ => Value::symbol("nil"),
    }
}

/// How `value` breaks `c`, in CLIPS's words ("does not match the allowed types", ...), or
/// `None` when it satisfies the constraints.
pub fn violation(c: &Constraints, value: &Value) -> Option<String> {
    let bit = value_type_bit(value);
    if c.types != 0 && c.types & bit == 0 {
        return Some("does not match the allowed types".into());
    }
    for (kind, values) in &c.allowed {
        let applies = match kind {
            AllowedKind::Values => true,
            AllowedKind::Symbols => bit == type_bits::SYMBOL,
            AllowedKind::Strings => bit == type_bits::STRING,
            AllowedKind::Lexemes => bit & (type_bits::SYMBOL | type_bits::STRING) != 0,
            AllowedKind::Integers => bit == type_bits::INTEGER,
            AllowedKind::Floats => bit == type_bits::FLOAT,
            AllowedKind::Numbers => bit & (type_bits::INTEGER | type_bits::FLOAT) != 0,
            AllowedKind::InstanceNames => bit == type_bits::INSTANCE_NAME,
            AllowedKind::Classes => false,
        };
        if applies && !values.iter().any(|v| v.same(value)) {
            return Some("does not match the allowed values".into());
        }
    }
    let number = |v: &Value| match v {
        Value::Integer(i) => Some(*i as f64),
        Value::Float(f) => Some(*f),
        _ => None,
    };
    if let Some(x) = number(value) {
        let (lo, hi) = (&c.range.0, &c.range.1);
        let below = lo.as_ref().and_then(number).is_some_and(|l| x < l);
        let above = hi.as_ref().and_then(number).is_some_and(|h| x > h);
        if below || above {
            let show = |b: &Option<Value>, inf: &str| {
                b.as_ref()
                    .map_or(inf.to_string(), |v| v.print_form().to_string())
            };
            return Some(format!(
                "does not fall in the allowed range {} to {}",
                show(lo, "-oo"),
                show(hi, "+oo")
            ));
        }
    }
    None
}

/// The type bit of a value.
pub fn value_type_bit(v: &Value) -> u16 {
    use type_bits::*;
    match v {
        Value::Symbol(_) => SYMBOL,
        Value::String(_) => STRING,
        Value::Integer(_) => INTEGER,
        Value::Float(_) => FLOAT,
        Value::InstanceName(_) => INSTANCE_NAME,
        Value::Fact(_) | Value::DummyFact => FACT_ADDRESS,
        Value::DummyInstance => INSTANCE_ADDRESS,
        Value::NullPointer => EXTERNAL_ADDRESS,
        Value::Multifield(_) | Value::Void => 0,
    }
}

/// The templates of an environment, by id and by name.
#[derive(Default)]
pub struct Templates {
    list: Vec<Template>,
    by_name: HashMap<String, TemplateId>,
}

impl Templates {
    pub fn get(&self, id: TemplateId) -> &Template {
        &self.list[id.0 as usize]
    }

    /// The template filed under `key` (see [`crate::modules`]); names as written are
    /// resolved by `Environment::find_template`.
    pub fn lookup(&self, key: &str) -> Option<TemplateId> {
        self.by_name.get(key).copied()
    }

    pub fn by_name(&self, key: &str) -> Option<&Template> {
        self.lookup(key).map(|id| self.get(id))
    }

    /// Adds a template, or replaces the one with the same key (keeping its id).
    pub fn define(&mut self, mut template: Template) -> TemplateId {
        match self.by_name.get(&template.key) {
            Some(&id) => {
                template.id = id;
                self.list[id.0 as usize] = template;
                id
            }
            None => {
                let id = TemplateId(self.list.len() as u32);
                template.id = id;
                self.by_name.insert(template.key.clone(), id);
                self.list.push(template);
                id
            }
        }
    }

    /// The implied template of an ordered relation (by key, in `module`), created on first
    /// use.
    pub fn implied(&mut self, key: &str, module: ModuleId) -> TemplateId {
        if let Some(id) = self.lookup(key) {
            return id;
        }
        self.define(Template {
            id: TemplateId(0),
            name: crate::modules::bare_name(key).to_string(),
            module,
            key: key.to_string(),
            implied: true,
            slots: vec![Slot {
                name: "implied".into(),
                multi: true,
                default: SlotDefault::Value(Value::Multifield(Multifield::default())),
                constraints: Constraints::default(),
            }],
            def: None,
            pretty: String::new(),
        })
    }

    /// Every template, explicit and implied, in definition order.
    pub fn all(&self) -> impl Iterator<Item = &Template> {
        self.list.iter()
    }

    /// Explicit templates, in definition order.
    pub fn explicit(&self) -> impl Iterator<Item = &Template> {
        self.list.iter().filter(|t| !t.implied)
    }

    pub fn clear(&mut self) {
        self.list.clear();
        self.by_name.clear();
    }

    /// Gives back the room the table keeps beyond what it holds (`release-mem`).
    pub(crate) fn shrink_to_fit(&mut self) {
        self.list.shrink_to_fit();
        self.by_name.shrink_to_fit();
    }
}
