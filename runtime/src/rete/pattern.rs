//! Matching one fact against one pattern (the alpha level): constant tests, repeated
//! variables, the pattern's own predicates, and every way multifield constraints can split a
//! sequence of fields.

use super::compile::{AlphaPattern, FieldConstraint, FieldTest};
use crate::env::Environment;
use crate::eval::Frame;
use crate::facts::Fact;
use crate::value::{Atom, Multifield, Value};
use clipsx_lang::ast::Literal;
use smallvec::{smallvec, SmallVec};
use std::sync::Arc;

/// The matches of one fact against one pattern: almost always none or one.
pub type Matches = SmallVec<[Arc<[Value]>; 1]>;

/// Every match of `fact` against `pattern`: the captured value of each field constraint, in
/// the order CLIPS finds them (longer multifield prefixes first).
///
/// Most patterns can match a fact in one way only (every slot is a single field, a lone
/// `$?x` taking a whole multislot, or single fields filling one), so those slots are matched
/// into one capture list in place; only a slot that can split its fields in several ways
/// goes through [`sequence`], which makes a list per way.
pub fn match_fact(env: &mut Environment, pattern: &AlphaPattern, fact: &Fact) -> Matches {
    if fails_a_constant(pattern, fact) {
        return Matches::new();
    }
    // Free slots (which test nothing) are not copied: a match reads them from its fact.
    let mut captures = vec![Value::Void; pattern.free_from];
    match match_in_place(env, pattern, fact, &mut captures) {
        Some(true) => smallvec![captures.into()],
        Some(false) => Matches::new(),
        None => several_ways(env, pattern, fact, captures),
    }
}

/// Matches the pattern's slots into `captures` as long as each can match in one way only:
/// whether they matched, or `None` at the first slot that can split its fields in several
/// ways (`captures` then holds what the slots before it captured).
fn match_in_place(
    env: &mut Environment,
    pattern: &AlphaPattern,
    fact: &Fact,
    captures: &mut [Value],
) -> Option<bool> {
    for slot in &pattern.slots {
        let Some(value) = fact.fields.get(slot.slot) else {
            return Some(false);
        };
        let matched = if !slot.multi_slot {
            match slot.constraints.first() {
                Some(c) => field_matches(env, pattern, c, value, captures),
                None => true,
            }
        } else {
            match one_way(&slot.constraints) {
                Some(OneWay::Whole(c)) => {
                    let whole = match value {
                        Value::Multifield(_) => value.clone(),
                        other => Value::Multifield(Multifield::new(vec![other.clone()])),
                    };
                    field_matches(env, pattern, c, &whole, captures)
                }
                Some(OneWay::Singles) => singles(env, pattern, &slot.constraints, value, captures),
                None => return None,
            }
        };
        if !matched {
            return Some(false);
        }
    }
    Some(true)
}

/// How a multislot's constraints can match its fields when there is only one way.
enum OneWay<'p> {
    /// One multifield constraint takes every field.
    Whole(&'p FieldConstraint),
    /// Single-field constraints only: one per field.
    Singles,
}

fn one_way(constraints: &[FieldConstraint]) -> Option<OneWay<'_>> {
    match constraints {
        [c] if c.multi => Some(OneWay::Whole(c)),
        _ if constraints.iter().all(|c| !c.multi) => Some(OneWay::Singles),
        _ => None,
    }
}

/// Single-field constraints against a multislot's fields, one each, as [`sequence`] would
/// match them: in order, stopping at the first that fails or finds no field left.
fn singles(
    env: &mut Environment,
    pattern: &AlphaPattern,
    constraints: &[FieldConstraint],
    value: &Value,
    captures: &mut [Value],
) -> bool {
    let fields: &[Value] = match value {
        Value::Multifield(m) => m.as_slice(),
        other => std::slice::from_ref(other),
    };
    let mut fields = fields.iter();
    for c in constraints {
        let Some(field) = fields.next() else {
            return false;
        };
        if !field_matches(env, pattern, c, field, captures) {
            return false;
        }
    }
    fields.next().is_none()
}

/// The matches of the pattern's slots from the first one whose fields can split in several
/// ways, given what the slots before it captured.
fn several_ways(
    env: &mut Environment,
    pattern: &AlphaPattern,
    fact: &Fact,
    captures: Vec<Value>,
) -> Matches {
    let from = pattern
        .slots
        .iter()
        .position(|s| s.multi_slot && one_way(&s.constraints).is_none())
        .expect("a slot that splits in several ways");
    let mut results = vec![captures];
    for slot in &pattern.slots[from..] {
        let Some(value) = fact.fields.get(slot.slot) else {
            return Matches::new();
        };
        if !slot.multi_slot {
            // One field: each way of matching so far either goes on or stops, in place.
            if let Some(c) = slot.constraints.first() {
                results.retain_mut(|captures| field_matches(env, pattern, c, value, captures));
            }
            if results.is_empty() {
                break;
            }
            continue;
        }
        // A multislot: every way of splitting its fields.
        let fields: &[Value] = match value {
            Value::Multifield(m) => m.as_slice(),
            other => std::slice::from_ref(other),
        };
        let mut next = Vec::new();
        for captures in results {
            sequence(env, pattern, &slot.constraints, fields, captures, &mut next);
        }
        results = next;
        if results.is_empty() {
            break;
        }
    }
    results.into_iter().map(Arc::from).collect()
}

/// Whether one of the pattern's leading constant tests fails on `fact`, found without
/// making captures (most facts tried against a pattern fail this way). Only tests before the
/// first one that could have an effect (a predicate, a return-value test, a multifield slot)
/// are looked at, so what runs when the full match runs is the same.
fn fails_a_constant(pattern: &AlphaPattern, fact: &Fact) -> bool {
    for slot in &pattern.slots {
        let ([c], false) = (slot.constraints.as_slice(), slot.multi_slot) else {
            return false;
        };
        let Some(value) = fact.fields.get(slot.slot) else {
            return false;
        };
        let alternative = match c.alternatives.as_slice() {
            [] => &[][..],
            [only] => only.as_slice(),
            _ => return false,
        };
        for t in c.require.iter().chain(alternative) {
            match t {
                FieldTest::Constant(lit, negated) => {
                    if literal_same(lit, value) == *negated {
                        return true;
                    }
                }
                FieldTest::Any | FieldTest::SameAs(..) => {}
                FieldTest::Predicate(..) | FieldTest::ReturnValue(..) => return false,
            }
        }
    }
    false
}

/// Whether `value` is the constant `lit` (as [`Value::same`] compares them), without making a
/// value of the constant: that would count a reference to its name up and down again for
/// every test of every fact.
pub(super) fn literal_same(lit: &Literal, value: &Value) -> bool {
    match (lit, value) {
        (Literal::Symbol(a), Value::Symbol(b))
        | (Literal::String(a), Value::String(b))
        | (Literal::InstanceName(a), Value::InstanceName(b)) => Atom::ptr_eq(a, b) || a == b,
        (Literal::Integer(a), Value::Integer(b)) => a == b,
        (Literal::Float(a), Value::Float(b)) => a.to_bits() == b.to_bits(),
        _ => false,
    }
}

/// Matches `constraints` against exactly the whole of `fields`.
fn sequence(
    env: &mut Environment,
    pattern: &AlphaPattern,
    constraints: &[FieldConstraint],
    fields: &[Value],
    captures: Vec<Value>,
    out: &mut Vec<Vec<Value>>,
) {
    let Some((first, rest)) = constraints.split_first() else {
        if fields.is_empty() {
            out.push(captures);
        }
        return;
    };
    let singles_after = rest.iter().filter(|c| !c.multi).count();
    if !first.multi {
        let Some((field, remaining)) = fields.split_first() else {
            return;
        };
        let mut captures = captures;
        if field_matches(env, pattern, first, field, &mut captures) {
            sequence(env, pattern, rest, remaining, captures, out);
        }
        return;
    }
    // The longest prefix first, as CLIPS tries them; the last constraint takes all the rest.
    let lengths: Vec<usize> = if rest.is_empty() {
        vec![fields.len()]
    } else {
        (0..=fields.len().saturating_sub(singles_after))
            .rev()
            .collect()
    };
    for len in lengths {
        let value = Value::Multifield(Multifield::new(fields[..len].to_vec()));
        let mut captures = captures.clone();
        if field_matches(env, pattern, first, &value, &mut captures) {
            sequence(env, pattern, rest, &fields[len..], captures, out);
        }
    }
}

/// Whether `value` satisfies the field constraint; records it at the constraint's capture.
fn field_matches(
    env: &mut Environment,
    pattern: &AlphaPattern,
    c: &FieldConstraint,
    value: &Value,
    captures: &mut [Value],
) -> bool {
    captures[c.capture] = value.clone();
    if !c
        .require
        .iter()
        .all(|t| test(env, pattern, t, value, captures))
    {
        return false;
    }
    c.alternatives.is_empty()
        || c.alternatives
            .iter()
            .any(|alt| alt.iter().all(|t| test(env, pattern, t, value, captures)))
}

fn test(
    env: &mut Environment,
    pattern: &AlphaPattern,
    t: &FieldTest,
    value: &Value,
    captures: &[Value],
) -> bool {
    match t {
        FieldTest::Any => true,
        FieldTest::Constant(lit, negated) => literal_same(lit, value) != *negated,
        FieldTest::SameAs(c, negated) => captures[*c].same(value) != *negated,
        FieldTest::Predicate(expr, negated) => {
            let mut frame = local_frame(pattern, captures);
            let ok = env
                .eval(expr, &mut frame)
                .map(|v| v.is_true())
                .unwrap_or(false);
            ok != *negated
        }
        FieldTest::ReturnValue(expr, negated) => {
            let mut frame = local_frame(pattern, captures);
            let ok = env
                .eval(expr, &mut frame)
                .map(|v| v.same(value))
                .unwrap_or(false);
            ok != *negated
        }
    }
}

/// A frame with the pattern's own variables captured so far.
fn local_frame(pattern: &AlphaPattern, captures: &[Value]) -> Frame {
    let mut frame = Frame::new();
    // The pattern's predicates name none of its free slots' variables (those would not be
    // free), which are not captured.
    for (name, c) in &pattern.locals {
        if let Some(v) = captures.get(*c).filter(|v| **v != Value::Void) {
            frame.set_shared(name, v.clone());
        }
    }
    frame
}
