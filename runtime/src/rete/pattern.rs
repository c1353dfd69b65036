//! Matching one fact against one pattern (the alpha level): constant tests, repeated
//! variables, the pattern's own predicates, and every way multifield constraints can split a
//! sequence of fields.

use super::compile::{AlphaPattern, FieldConstraint, FieldTest};
use crate::env::Environment;
use crate::eval::{literal_value, Frame};
use crate::facts::Fact;
use crate::value::{Multifield, Value};

/// Every match of `fact` against `pattern`: the captured value of each field constraint, in
/// the order CLIPS finds them (longer multifield prefixes first).
pub fn match_fact(env: &mut Environment, pattern: &AlphaPattern, fact: &Fact) -> Vec<Vec<Value>> {
    if fails_a_constant(pattern, fact) {
        return Vec::new();
    }
    let mut results = vec![vec![Value::Void; pattern.captures]];
    for slot in &pattern.slots {
        let Some(value) = fact.fields.get(slot.slot) else {
            return Vec::new();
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
    results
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
                    if literal_value(lit).same(value) == *negated {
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
        FieldTest::Constant(lit, negated) => literal_value(lit).same(value) != *negated,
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
    for (name, c) in &pattern.locals {
        if captures[*c] != Value::Void {
            frame.set_shared(name, captures[*c].clone());
        }
    }
    frame
}
