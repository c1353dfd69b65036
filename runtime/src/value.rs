//! Runtime values, as CLIPS has them: SYMBOL, STRING and INSTANCE-NAME stay distinct types,
//! INTEGER is 64-bit, FLOAT is a double, and multifields are immutable sequences that are
//! cheap to share.

use clipsx_lang::number::{format_float, string_print_form};
use std::fmt;
use std::sync::Arc;

/// Text shared between values without copying.
pub type Atom = clipsx_lang::ast::Text;

#[derive(Debug, PartialEq)]
pub enum Value {
    /// The "no value" result of functions such as `printout`.
    Void,
    Symbol(Atom),
    String(Atom),
    InstanceName(Atom),
    Integer(i64),
    Float(f64),
    Multifield(Multifield),
    /// A fact address, `<Fact-3>` (it stays valid as a value after the fact is retracted).
    Fact(crate::facts::FactId),
    /// The placeholder fact address a FACT-ADDRESS slot gets by default, `<Dummy Fact>`.
    DummyFact,
    /// The placeholder instance address an INSTANCE-ADDRESS slot gets by default,
    /// `<Dummy Instance>` (clipsx has no instances otherwise).
    DummyInstance,
    /// The external address an EXTERNAL-ADDRESS slot gets by default: C's NULL pointer,
    /// `<Pointer-C-(nil)>` as CLIPS 6.4 prints it on Linux.
    NullPointer,
}

impl Clone for Value {
    /// The copy is made whole, two words at once, after the shared text or multifield (if
    /// any) counts one more owner. The derived clone wrote the tag and the payload apart, and
    /// the caller, reading the value back as one 16-byte word, then waited for both stores to
    /// finish (a store-forwarding stall on every evaluated argument).
    #[inline]
    fn clone(&self) -> Value {
        match self {
            Value::Symbol(a) | Value::String(a) | Value::InstanceName(a) => {
                std::mem::forget(a.clone())
            }
            Value::Multifield(m) => std::mem::forget(m.clone()),
            Value::Void
            | Value::Integer(_)
            | Value::Float(_)
            | Value::Fact(_)
            | Value::DummyFact
            | Value::DummyInstance
            | Value::NullPointer => {}
        }
        // SAFETY: the other variants hold plain data, and the reference counts of these were
        // raised just above for the owner this copy becomes.
        unsafe { std::ptr::read(self) }
    }
}

/// An immutable sequence of single-field values. The values are behind one thin pointer (a
/// value holding a multifield is two words), and making one moves the vector in without
/// copying its values.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Multifield(Arc<Vec<Value>>);

impl Multifield {
    pub fn new(values: Vec<Value>) -> Multifield {
        Multifield(Arc::new(values))
    }

    pub fn as_slice(&self) -> &[Value] {
        &self.0
    }

    pub fn len(&self) -> usize {
        self.0.len()
    }

    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

impl Value {
    pub fn symbol(s: &str) -> Value {
        Value::Symbol(Atom::from(s))
    }

    pub fn string(s: &str) -> Value {
        Value::String(Atom::from(s))
    }

    pub fn boolean(b: bool) -> Value {
        // Every test and predicate answers one of these two: static text, which no clone or
        // drop counts.
        Value::Symbol(if b {
            arcstr::literal!("TRUE")
        } else {
            arcstr::literal!("FALSE")
        })
    }

    /// CLIPS truth: everything but the symbol FALSE is true.
    pub fn is_true(&self) -> bool {
        !matches!(self, Value::Symbol(s) if &**s == "FALSE")
    }

    /// The CLIPS type name, as `(type ...)` returns it.
    pub fn type_name(&self) -> &'static str {
        match self {
            Value::Void => "VOID",
            Value::Symbol(_) => "SYMBOL",
            Value::String(_) => "STRING",
            Value::InstanceName(_) => "INSTANCE-NAME",
            Value::Integer(_) => "INTEGER",
            Value::Float(_) => "FLOAT",
            Value::Multifield(_) => "MULTIFIELD",
            Value::Fact(_) | Value::DummyFact => "FACT-ADDRESS",
            Value::DummyInstance => "INSTANCE-ADDRESS",
            Value::NullPointer => "EXTERNAL-ADDRESS",
        }
    }

    /// Exact identity, as the duplicate-fact check needs: same type and same value, floats
    /// compared by their bits.
    pub fn same(&self, other: &Value) -> bool {
        match (self, other) {
            (Value::Float(a), Value::Float(b)) => a.to_bits() == b.to_bits(),
            (Value::Multifield(a), Value::Multifield(b)) => {
                a.len() == b.len()
                    && a.as_slice()
                        .iter()
                        .zip(b.as_slice())
                        .all(|(x, y)| x.same(y))
            }
            (a, b) => a == b,
        }
    }

    /// Feeds the value to a hasher, consistently with [`Value::same`].
    pub fn hash_into<H: std::hash::Hasher>(&self, state: &mut H) {
        use std::hash::Hash;
        std::mem::discriminant(self).hash(state);
        match self {
            Value::Symbol(s) | Value::String(s) | Value::InstanceName(s) => s.hash(state),
            Value::Integer(i) => i.hash(state),
            Value::Float(f) => f.to_bits().hash(state),
            Value::Multifield(m) => m.as_slice().iter().for_each(|v| v.hash_into(state)),
            Value::Fact(id) => id.hash(state),
            Value::Void | Value::DummyFact | Value::DummyInstance | Value::NullPointer => {}
        }
    }

    /// The text of a symbol, string or instance name.
    pub fn lexeme(&self) -> Option<&str> {
        match self {
            Value::Symbol(s) | Value::String(s) | Value::InstanceName(s) => Some(s),
            _ => None,
        }
    }

    /// The value as `printout` writes it: strings and symbols bare (a multifield's strings
    /// quoted as in [`Value::listing_form`]).
    pub fn display(&self) -> Display<'_> {
        Display {
            value: self,
            style: Style::Raw,
        }
    }

    /// The value as CLIPS lists it in `(facts)`, watch traces and messages: strings in quotes
    /// but not escaped (`"a"b"`), multifields parenthesised.
    pub fn listing_form(&self) -> Display<'_> {
        Display {
            value: self,
            style: Style::Listing,
        }
    }

    /// The value as the console prints a result: strings quoted, multifields parenthesised.
    pub fn print_form(&self) -> Display<'_> {
        Display {
            value: self,
            style: Style::PrintForm,
        }
    }
}

#[derive(Clone, Copy)]
enum Style {
    Raw,
    Listing,
    PrintForm,
}

/// A value formatted in one of CLIPS's two styles.
pub struct Display<'a> {
    value: &'a Value,
    style: Style,
}

impl fmt::Display for Display<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.value, self.style) {
            (Value::Void, _) => Ok(()),
            (Value::Symbol(s), _) => f.write_str(s),
            (Value::String(s), Style::Raw) => f.write_str(s),
            (Value::String(s), Style::Listing) => write!(f, "\"{s}\""),
            (Value::String(s), Style::PrintForm) => f.write_str(&string_print_form(s)),
            (Value::InstanceName(s), _) => write!(f, "[{s}]"),
            (Value::Integer(i), _) => write!(f, "{i}"),
            (Value::Float(x), _) => f.write_str(&format_float(*x)),
            (Value::Fact(id), _) => write!(f, "<Fact-{}>", id.0),
            (Value::DummyFact, _) => f.write_str("<Dummy Fact>"),
            (Value::DummyInstance, _) => f.write_str("<Dummy Instance>"),
            (Value::NullPointer, _) => f.write_str("<Pointer-C-(nil)>"),
            (Value::Multifield(m), Style::PrintForm) => {
                f.write_str("(")?;
                write_fields(f, m.as_slice())?;
                f.write_str(")")
            }
            (Value::Multifield(m), _) => {
                f.write_str("(")?;
                for (i, v) in m.as_slice().iter().enumerate() {
                    if i > 0 {
                        f.write_str(" ")?;
                    }
                    write!(f, "{}", v.listing_form())?;
                }
                f.write_str(")")
            }
        }
    }
}

/// The fields of a multifield separated by spaces, strings quoted (`implode$`'s form).
pub fn write_fields(f: &mut impl fmt::Write, values: &[Value]) -> fmt::Result {
    for (i, v) in values.iter().enumerate() {
        if i > 0 {
            f.write_str(" ")?;
        }
        write!(f, "{}", v.print_form())?;
    }
    Ok(())
}

/// A value usable as a hash-map key, compared exactly ([`Value::same`]).
#[derive(Clone, Debug)]
pub struct ValueKey(pub Value);

impl PartialEq for ValueKey {
    fn eq(&self, other: &ValueKey) -> bool {
        self.0.same(&other.0)
    }
}

impl Eq for ValueKey {}

impl std::hash::Hash for ValueKey {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        self.0.hash_into(state);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_value_is_two_words() {
        // Facts, captures, argument vectors and frames are vectors of values: a third more
        // room per value if text or multifields went back to fat pointers.
        assert_eq!(
            std::mem::size_of::<Value>(),
            2 * std::mem::size_of::<usize>()
        );
    }

    #[test]
    fn printout_and_print_forms_differ_for_strings() {
        let mf = Value::Multifield(Multifield::new(vec![
            Value::symbol("a"),
            Value::string("b c"),
            Value::Float(2.0),
            Value::Integer(-3),
        ]));
        assert_eq!(mf.display().to_string(), "(a \"b c\" 2.0 -3)");
        assert_eq!(mf.print_form().to_string(), "(a \"b c\" 2.0 -3)");
        assert_eq!(Value::string("x\"y").print_form().to_string(), "\"x\\\"y\"");
        assert_eq!(Value::string("x\"y").display().to_string(), "x\"y");
    }

    #[test]
    fn a_clone_owns_its_share_of_text_and_multifields() {
        let fields = Arc::new(vec![Value::symbol("x"), Value::Integer(1)]);
        let mf = Value::Multifield(Multifield(Arc::clone(&fields)));
        let copies: Vec<Value> = (0..3).map(|_| mf.clone()).collect();
        assert_eq!(Arc::strong_count(&fields), 5);
        drop(mf);
        drop(copies);
        assert_eq!(Arc::strong_count(&fields), 1);
        // Text outlives the value it was cloned from, whatever its type.
        for original in [
            Value::symbol("sym"),
            Value::string("a string"),
            Value::InstanceName(Atom::from("inst")),
        ] {
            let copy = original.clone();
            drop(original);
            assert!(
                matches!(&copy, Value::Symbol(t) | Value::String(t) | Value::InstanceName(t) if t.len() > 2)
            );
            assert_eq!(copy.clone(), copy);
        }
        for plain in [
            Value::Void,
            Value::Integer(-7),
            Value::Float(2.5),
            Value::Fact(crate::facts::FactId(3)),
            Value::DummyFact,
            Value::DummyInstance,
            Value::NullPointer,
        ] {
            assert_eq!(plain.clone(), plain);
        }
    }

    #[test]
    fn only_false_is_false() {
        assert!(!Value::boolean(false).is_true());
        assert!(Value::symbol("nil").is_true());
        assert!(Value::Integer(0).is_true());
    }
}
