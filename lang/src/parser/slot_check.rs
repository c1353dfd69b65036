//! The check CLIPS makes of a slot's constant default value against the slot's own
//! constraints (`[CSTRNCHK1]`), as soon as the slot has been read.

use crate::ast::*;
use crate::diagnostic::{Diagnostic, ErrorId};
use crate::number::format_float;

/// The type bits of a constant, as the `type` attribute names them.
fn type_bit(lit: &Literal) -> u16 {
    match lit {
        Literal::Symbol(_) => 1,
        Literal::String(_) => 2,
        Literal::Integer(_) => 4,
        Literal::Float(_) => 8,
        Literal::InstanceName(_) => 16,
    }
}

fn allowed_applies(kind: AllowedKind, lit: &Literal) -> bool {
    use AllowedKind::*;
    let bit = type_bit(lit);
    match kind {
        Values => true,
        Symbols => bit == 1,
        Strings => bit == 2,
        Lexemes => bit & 3 != 0,
        Integers => bit == 4,
        Floats => bit == 8,
        Numbers => bit & 12 != 0,
        InstanceNames => bit == 16,
        Classes => false,
    }
}

fn number(lit: &Literal) -> Option<f64> {
    match lit {
        Literal::Integer(i) => Some(*i as f64),
        Literal::Float(f) => Some(*f),
        _ => None,
    }
}

fn bound_text(bound: &Option<Literal>, infinite: &str) -> String {
    match bound {
        Some(Literal::Integer(i)) => i.to_string(),
        Some(Literal::Float(f)) => format_float(*f),
        _ => infinite.to_string(),
    }
}

/// `[CSTRNCHK1]` if the slot's default (or default-dynamic) is made of constants that its
/// type, allowed-values, range or cardinality attributes refuse. Defaults computed by
/// function calls are checked by the runtime, which can evaluate them.
pub(super) fn check_default(slot: &SlotDef, type_bits: u16) -> Option<Diagnostic> {
    let (values, attribute) = slot.attributes.iter().find_map(|a| match &a.kind {
        SlotAttributeKind::Default(DefaultValue::Exprs(v)) => Some((v, "the default attribute")),
        SlotAttributeKind::DefaultDynamic(v) => Some((v, "the default-dynamic attribute")),
        _ => None,
    })?;
    let literals: Vec<&Literal> = values
        .iter()
        .map(|e| match &e.kind {
            ExprKind::Literal(l) => Some(l),
            _ => None,
        })
        .collect::<Option<_>>()?;
    let problem = problem(slot, &literals, type_bits)?;
    Some(Diagnostic::error(
        Some(ErrorId::new("CSTRNCHK", 1)),
        format!(
            "An expression found in {attribute} {problem} for slot '{}'.",
            slot.name.text
        ),
        slot.span,
    ))
}

fn problem(slot: &SlotDef, literals: &[&Literal], type_bits: u16) -> Option<String> {
    for a in &slot.attributes {
        if let SlotAttributeKind::Cardinality { low, high } = &a.kind {
            let n = literals.len() as i64;
            if low.is_some_and(|lo| n < lo) || high.is_some_and(|hi| n > hi) {
                return Some("does not satisfy the cardinality restrictions".into());
            }
        }
    }
    for lit in literals {
        if type_bits != 0 && type_bits & type_bit(lit) == 0 {
            return Some("does not match the allowed types".into());
        }
        for a in &slot.attributes {
            match &a.kind {
                SlotAttributeKind::Allowed {
                    kind,
                    values: Some(values),
                } if allowed_applies(*kind, lit) => {
                    if !values.contains(lit) {
                        return Some("does not match the allowed values".into());
                    }
                }
                SlotAttributeKind::Range { low, high } => {
                    if let Some(x) = number(lit) {
                        let below = low.as_ref().and_then(number).is_some_and(|lo| x < lo);
                        let above = high.as_ref().and_then(number).is_some_and(|hi| x > hi);
                        if below || above {
                            return Some(format!(
                                "does not fall in the allowed range {} to {}",
                                bound_text(low, "-oo"),
                                bound_text(high, "+oo")
                            ));
                        }
                    }
                }
                _ => {}
            }
        }
    }
    None
}

/// `[CSTRNPSR1]`: the slot's `type` admits none of what another attribute restricts
/// (`(type SYMBOL) (range 1 3)`), checked once the slot is read; `types` is the bit set of
/// the `type` attribute (0: any type), `at` where the slot ends.
pub(super) fn type_conflict(
    slot: &SlotDef,
    types: u16,
    at: crate::source::Span,
) -> Option<Diagnostic> {
    if types == 0 {
        return None;
    }
    let mut restricted = 0u16;
    let mut range_ok = true;
    let mut values_ok = true;
    for attribute in &slot.attributes {
        match &attribute.kind {
            SlotAttributeKind::Allowed {
                kind,
                values: Some(values),
            } => {
                use AllowedKind::*;
                restricted |= match kind {
                    Symbols => 1,
                    Strings => 2,
                    Lexemes => 1 | 2,
                    Integers => 4,
                    Floats => 8,
                    Numbers => 4 | 8,
                    InstanceNames => 16,
                    Classes => 0,
                    Values => {
                        values_ok &= values.iter().all(|v| type_bit(v) & types != 0);
                        0
                    }
                };
            }
            SlotAttributeKind::Range { low, high } => {
                range_ok &= [low, high]
                    .into_iter()
                    .flatten()
                    .all(|bound| type_bit(bound) & types != 0);
            }
            _ => {}
        }
    }
    // In the order CLIPS checks them.
    let conflict = [
        (1, "allowed-symbols"),
        (2, "allowed-strings"),
        (4, "allowed-integers/numbers"),
        (8, "allowed-floats/numbers"),
        (16, "allowed-instance-names"),
    ]
    .into_iter()
    .find(|(bit, _)| restricted & bit != 0 && types & bit == 0)
    .map(|(_, name)| name)
    .or((!range_ok).then_some("range"))
    .or((!values_ok).then_some("allowed-values"))?;
    Some(Diagnostic::error(
        Some(ErrorId::new("CSTRNPSR", 1)),
        format!("The 'type' attribute conflicts with the '{conflict}' attribute."),
        at,
    ))
}
