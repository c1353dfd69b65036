//! The checks CLIPS makes of a slot's `default` and `default-dynamic` expressions while the
//! deftemplate is read (the reader checks defaults made only of constants itself):
//!
//! * `[DEFAULT1]`: a single-field slot's default is a call that can only give a multifield
//!   (`create$`), or a `default` that evaluates to one;
//! * a `default` is evaluated when read, once (its values are kept for the template), and
//!   its values are checked against the slot's type, allowed values, range and cardinality
//!   (`[CSTRNCHK1] An expression found in the default attribute ...`);
//! * a `default-dynamic` is checked as CLIPS checks expressions: how many values it can give
//!   against the cardinality, its constants against the constraints, and the types its calls
//!   can return against the slot's type (`[CSTRNCHK1] The function return value ...`).

use super::template::{constraints_of, type_bits, violation, Constraints};
use crate::env::Environment;
use crate::function::Types;
use crate::value::Value;
use clipsx_lang::ast::{DefaultValue, Expr, ExprKind, SlotAttributeKind, SlotDef};
use clipsx_lang::diagnostic::{Diagnostic, ErrorId};
use clipsx_lang::Span;

/// The values of the `default` expressions read and evaluated since the last deftemplate
/// was defined, for the template to take instead of evaluating them again.
#[derive(Default)]
struct ReadDefaults(Vec<(Vec<Expr>, Vec<Value>)>);

impl Environment {
    /// See [`clipsx_lang::parser::ParseEnv::read_default`].
    pub(crate) fn read_default(
        &mut self,
        exprs: &[Expr],
        dynamic: bool,
        multi: bool,
        at: Span,
    ) -> Result<(), Diagnostic> {
        if !multi && exprs.len() == 1 && self.return_types(&exprs[0]) == Types::MULTIFIELD {
            return Err(single_field_error(at));
        }
        if dynamic || exprs.iter().all(is_literal) {
            return Ok(());
        }
        let values = self
            .eval_args(exprs, &mut crate::Frame::new())
            .map_err(|_| Diagnostic::reported(at))?;
        if !multi && values.iter().any(|v| matches!(v, Value::Multifield(_))) {
            return Err(single_field_error(at));
        }
        self.extension_mut::<ReadDefaults>()
            .0
            .push((exprs.to_vec(), values));
        Ok(())
    }

    /// The values `read_default` computed for these `default` expressions, if it did.
    pub(crate) fn take_read_default(&mut self, exprs: &[Expr]) -> Option<Vec<Value>> {
        let read = &mut self.extension_mut::<ReadDefaults>().0;
        let at = read.iter().rposition(|(e, _)| e == exprs)?;
        Some(read.swap_remove(at).1)
    }

    /// Forgets the values of defaults read (a deftemplate was defined, or failed).
    pub(crate) fn forget_read_defaults(&mut self) {
        drop(self.take_extension::<ReadDefaults>());
    }

    /// The `[CSTRNCHK1]` check of a slot's default expressions that are not all constants,
    /// once the whole slot has been read.
    pub(crate) fn check_slot_default(&mut self, slot: &SlotDef) -> Result<(), Diagnostic> {
        let (exprs, dynamic) = match slot.attributes.iter().find_map(|a| match &a.kind {
            SlotAttributeKind::Default(DefaultValue::Exprs(v)) => Some((v, false)),
            SlotAttributeKind::DefaultDynamic(v) => Some((v, true)),
            _ => None,
        }) {
            Some(found) => found,
            None => return Ok(()),
        };
        if exprs.iter().all(is_literal) {
            return Ok(());
        }
        let c = constraints_of(&slot.attributes);
        let problem = if dynamic {
            self.expression_problem(exprs, &c)
        } else {
            let read = &self.extension_mut::<ReadDefaults>().0;
            let Some((_, values)) = read.iter().rev().find(|(e, _)| e == exprs) else {
                return Ok(());
            };
            values_problem(values, &c).map(|p| ("An expression", p))
        };
        let Some((what, problem)) = problem else {
            return Ok(());
        };
        let attribute = if dynamic {
            "default-dynamic"
        } else {
            "default"
        };
        Err(Diagnostic::error(
            Some(ErrorId::new("CSTRNCHK", 1)),
            format!(
                "{what} found in the {attribute} attribute {problem} for slot '{}'.",
                slot.name.text
            ),
            slot.span,
        ))
    }

    /// The types of value an expression can give: a call bound to a builtin gives the types
    /// the builtin declares; anything else may give anything.
    fn return_types(&self, expr: &Expr) -> Types {
        match &expr.kind {
            ExprKind::Literal(_) => Types::ANY,
            ExprKind::Call(call) if call.builtin && !call.expands() => self
                .functions
                .lookup(&call.name.text)
                .map_or(Types::ANY, |id| self.functions.get(id).returns),
            _ => Types::ANY,
        }
    }

    /// How unevaluated expressions break the constraints, as CLIPS checks an expression
    /// chain: first the number of values they can give, then each constant's value and each
    /// call's return types.
    fn expression_problem(
        &self,
        exprs: &[Expr],
        c: &Constraints,
    ) -> Option<(&'static str, String)> {
        let (mut min, mut unbounded) = (0i64, false);
        for e in exprs {
            match &e.kind {
                ExprKind::Literal(_) => min += 1,
                _ if self.return_types(e).contains(Types::MULTIFIELD) => unbounded = true,
                _ => min += 1,
            }
        }
        let max = (!unbounded).then_some(min);
        let (low, high) = c.cardinality;
        let too_few = low.is_some_and(|lo| max.is_some_and(|m| m < lo));
        let too_many = high.is_some_and(|hi| min > hi);
        if too_few || too_many {
            return Some((
                "An expression",
                "does not satisfy the cardinality restrictions".into(),
            ));
        }
        for e in exprs {
            if let ExprKind::Literal(lit) = &e.kind {
                if let Some(p) = violation(c, &crate::eval::literal_value(lit)) {
                    return Some(("An expression", p));
                }
                continue;
            }
            let singles = type_bits::of_types(self.return_types(e));
            if c.types != 0 && singles != 0 && c.types & singles == 0 {
                return Some((
                    "The function return value",
                    "does not match the allowed types".into(),
                ));
            }
        }
        None
    }
}

/// How evaluated default values break the constraints: cardinality first, then each value.
fn values_problem(values: &[Value], c: &Constraints) -> Option<String> {
    let fields: Vec<&Value> = values
        .iter()
        .flat_map(|v| match v {
            Value::Multifield(m) => m.as_slice().iter().collect::<Vec<_>>(),
            other => vec![other],
        })
        .collect();
    let n = fields.len() as i64;
    let (low, high) = c.cardinality;
    if low.is_some_and(|lo| n < lo) || high.is_some_and(|hi| n > hi) {
        return Some("does not satisfy the cardinality restrictions".into());
    }
    fields.into_iter().find_map(|v| violation(c, v))
}

fn is_literal(e: &Expr) -> bool {
    matches!(e.kind, ExprKind::Literal(_))
}

fn single_field_error(at: Span) -> Diagnostic {
    Diagnostic::error(
        Some(ErrorId::new("DEFAULT", 1)),
        "The default value for a single field slot must be a single field value.",
        at,
    )
}
