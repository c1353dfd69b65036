//! CLIPS's constraint analysis of a rule once it is read: what each field of each pattern
//! can hold, from its slot's constraints (type, allowed values, range, cardinality), its
//! constants, `|` and `&`, the types of `=(...)` calls, and the variables bound before it
//! (a variable carries what its earlier fields allowed, narrowed by the argument types of
//! the functions it was passed to). A field nothing can match is `[RULECSTR1]`; a variable
//! whose earlier bindings a function argument refuses is `[RULECSTR2]` on the LHS and
//! `[RULECSTR3]` on the RHS; a multislot whose fields cannot add up to its cardinality is
//! `[CSTRNCHK1]` ("The group of restrictions ...").
//!
//! The analysis is conservative where CLIPS's is not obvious: variables bound inside `not`,
//! `exists`, `forall` or an `or` are not carried out of it, a fact-address variable carries
//! nothing, and only calls bound to builtins have known types.

use crate::env::Environment;
use crate::facts::template::{type_bits, Constraints};
use crate::value::Value;
use clipsx_lang::ast::{
    AllowedKind, BindTarget, CondElem, CondElemKind, Constraint, Expr, ExprKind, Pattern,
    PatternItem, Term, TermKind,
};
use clipsx_lang::diagnostic::{Diagnostic, ErrorId};
use clipsx_lang::Span;
use rustc_hash::FxHashMap as HashMap;

const ALL_TYPES: u16 = 0xff;
const NUMBERS: u16 = type_bits::INTEGER | type_bits::FLOAT;
const TYPE_BITS: [u16; 8] = [1, 2, 4, 8, 16, 32, 64, 128];

/// What a field (or a multifield's fields) can hold.
#[derive(Clone, Debug)]
struct Domain {
    types: u16,
    /// Per type bit, the only values of that type allowed (absent: any).
    allowed: HashMap<u16, Vec<Value>>,
    range: (Option<f64>, Option<f64>),
    /// How many fields, for a multifield variable or slot.
    cardinality: (i64, Option<i64>),
}

impl Domain {
    fn any() -> Domain {
        Domain {
            types: ALL_TYPES,
            allowed: HashMap::default(),
            range: (None, None),
            cardinality: (0, None),
        }
    }

    fn of_types(types: u16) -> Domain {
        Domain {
            types,
            ..Domain::any()
        }
    }

    /// A slot's constraints (its cardinality only when `with_cardinality`).
    fn of_slot(c: &Constraints, with_cardinality: bool) -> Domain {
        let mut d = Domain::of_types(if c.types == 0 { ALL_TYPES } else { c.types });
        for (kind, values) in &c.allowed {
            let restricted: u16 = match kind {
                AllowedKind::Values => ALL_TYPES,
                AllowedKind::Symbols => type_bits::SYMBOL,
                AllowedKind::Strings => type_bits::STRING,
                AllowedKind::Lexemes => type_bits::SYMBOL | type_bits::STRING,
                AllowedKind::Integers => type_bits::INTEGER,
                AllowedKind::Floats => type_bits::FLOAT,
                AllowedKind::Numbers => NUMBERS,
                AllowedKind::InstanceNames => type_bits::INSTANCE_NAME,
                AllowedKind::Classes => 0,
            };
            for bit in TYPE_BITS.into_iter().filter(|b| restricted & b != 0) {
                let of_type: Vec<Value> = values
                    .iter()
                    .filter(|v| crate::facts::template::value_type_bit(v) == bit)
                    .cloned()
                    .collect();
                let list = match d.allowed.remove(&bit) {
                    Some(old) => old.into_iter().filter(|v| contains(&of_type, v)).collect(),
                    None => of_type,
                };
                d.allowed.insert(bit, list);
            }
        }
        d.range = (number(&c.range.0), number(&c.range.1));
        if with_cardinality {
            d.cardinality = (c.cardinality.0.unwrap_or(0), c.cardinality.1);
        }
        d
    }

    fn of_value(v: &Value) -> Domain {
        let bit = crate::facts::template::value_type_bit(v);
        let mut d = Domain::of_types(bit);
        d.allowed.insert(bit, vec![v.clone()]);
        if let Some(x) = number(&Some(v.clone())) {
            d.range = (Some(x), Some(x));
        }
        d
    }

    fn intersect(&self, other: &Domain) -> Domain {
        let mut allowed = self.allowed.clone();
        for (bit, list) in &other.allowed {
            let merged = match allowed.remove(bit) {
                Some(mine) => mine.into_iter().filter(|v| contains(list, v)).collect(),
                None => list.clone(),
            };
            allowed.insert(*bit, merged);
        }
        let max = |a: Option<f64>, b: Option<f64>| match (a, b) {
            (Some(x), Some(y)) => Some(x.max(y)),
            (x, y) => x.or(y),
        };
        let min = |a: Option<f64>, b: Option<f64>| match (a, b) {
            (Some(x), Some(y)) => Some(x.min(y)),
            (x, y) => x.or(y),
        };
        Domain {
            types: self.types & other.types,
            allowed,
            range: (
                max(self.range.0, other.range.0),
                min(self.range.1, other.range.1),
            ),
            cardinality: (
                self.cardinality.0.max(other.cardinality.0),
                match (self.cardinality.1, other.cardinality.1) {
                    (Some(a), Some(b)) => Some(a.min(b)),
                    (a, b) => a.or(b),
                },
            ),
        }
    }

    /// What either domain allows (`|`); a side nothing can match adds nothing.
    fn union(&self, other: &Domain) -> Domain {
        let (mine, theirs) = (self.possible_types(), other.possible_types());
        let mut allowed = HashMap::default();
        for bit in TYPE_BITS {
            let side = |d: &Domain, possible: u16| -> Option<Option<Vec<Value>>> {
                (possible & bit != 0).then(|| d.allowed.get(&bit).cloned())
            };
            match (side(self, mine), side(other, theirs)) {
                (Some(Some(a)), Some(Some(b))) => {
                    let mut list = a;
                    let extra: Vec<Value> = b.into_iter().filter(|v| !contains(&list, v)).collect();
                    list.extend(extra);
                    allowed.insert(bit, list);
                }
                (Some(Some(a)), None) | (None, Some(Some(a))) => {
                    allowed.insert(bit, a);
                }
                _ => {}
            }
        }
        let range = match (mine & NUMBERS != 0, theirs & NUMBERS != 0) {
            (true, true) => (
                self.range.0.zip(other.range.0).map(|(a, b)| a.min(b)),
                self.range.1.zip(other.range.1).map(|(a, b)| a.max(b)),
            ),
            (true, false) => self.range,
            (false, true) => other.range,
            (false, false) => (None, None),
        };
        Domain {
            types: mine | theirs,
            allowed,
            range,
            cardinality: (
                self.cardinality.0.min(other.cardinality.0),
                self.cardinality
                    .1
                    .zip(other.cardinality.1)
                    .map(|(a, b)| a.max(b)),
            ),
        }
    }

    /// `~constant`: the constant leaves a list of allowed values (a type without one keeps
    /// every value, as in CLIPS).
    fn remove(&mut self, v: &Value) {
        let bit = crate::facts::template::value_type_bit(v);
        if let Some(list) = self.allowed.get_mut(&bit) {
            list.retain(|x| !x.same(v));
        }
    }

    /// The types some value of this domain can have.
    fn possible_types(&self) -> u16 {
        let mut types = self.types;
        for (bit, list) in &self.allowed {
            if list.is_empty() {
                types &= !bit;
            }
        }
        if let (Some(lo), Some(hi)) = self.range {
            if lo > hi {
                types &= !NUMBERS;
            }
        }
        types
    }

    fn unmatchable(&self) -> bool {
        self.possible_types() == 0
    }

    fn cardinality_unmatchable(&self) -> bool {
        self.cardinality.1.is_some_and(|hi| self.cardinality.0 > hi)
    }
}

fn contains(list: &[Value], v: &Value) -> bool {
    list.iter().any(|x| x.same(v))
}

fn number(v: &Option<Value>) -> Option<f64> {
    match v {
        Some(Value::Integer(i)) => Some(*i as f64),
        Some(Value::Float(f)) => Some(*f),
        _ => None,
    }
}

/// Where in the rule a field is, for the messages.
#[derive(Clone)]
struct Place {
    ce: usize,
    /// The slot's name, or the field's position in an ordered pattern.
    slot: Result<String, usize>,
}

impl Place {
    fn text(&self) -> String {
        use clipsx_lang::parser::Place as At;
        match &self.slot {
            Ok(slot) => At::Slot(self.ce, slot).text(),
            Err(field) => At::Field(self.ce, *field).text(),
        }
    }
}

struct Analysis<'a> {
    env: &'a Environment,
    /// The last conditional element numbered (patterns and tests, as written).
    number: usize,
}

type Vars = HashMap<String, Domain>;

impl Environment {
    /// See [`clipsx_lang::parser::ParseEnv::check_rule_constraints`].
    pub(crate) fn check_rule_constraints(
        &self,
        lhs: &[CondElem],
        actions: &[Expr],
        at: Span,
    ) -> Option<Diagnostic> {
        let mut analysis = Analysis {
            env: self,
            number: 0,
        };
        let mut vars = Vars::default();
        let message = analysis
            .ces(lhs, &mut vars)
            .or_else(|| analysis.actions(actions, &vars))?;
        let (id, text) = message;
        Some(Diagnostic::error(Some(id), text, at))
    }
}

type Found = (ErrorId, String);

impl Analysis<'_> {
    fn ces(&mut self, ces: &[CondElem], vars: &mut Vars) -> Option<Found> {
        ces.iter().find_map(|ce| self.ce(ce, vars))
    }

    fn ce(&mut self, ce: &CondElem, vars: &mut Vars) -> Option<Found> {
        match &ce.kind {
            CondElemKind::Pattern(p) => {
                self.number += 1;
                self.pattern(p, vars)
            }
            CondElemKind::Test(e) => {
                self.number += 1;
                let place = clipsx_lang::parser::Place::Ce(self.number).text();
                self.predicate(e, vars, &place, "\n")
            }
            CondElemKind::And(list) | CondElemKind::Logical(list) => self.ces(list, vars),
            CondElemKind::Not(inner) => self.ce(inner, &mut vars.clone()),
            CondElemKind::Exists(list) | CondElemKind::Forall(list) => {
                self.ces(list, &mut vars.clone())
            }
            CondElemKind::Or(branches) => branches
                .iter()
                .find_map(|branch| self.ce(branch, &mut vars.clone())),
        }
    }

    fn pattern(&mut self, p: &Pattern, vars: &mut Vars) -> Option<Found> {
        if p.relation.text == "object" {
            return None;
        }
        let template = self
            .env
            .find_template(&p.relation.text)
            .map(|id| self.env.templates.get(id))
            .filter(|t| !t.implied);
        for (i, item) in p.items.iter().enumerate() {
            match item {
                PatternItem::Field(c) => {
                    let place = Place {
                        ce: self.number,
                        slot: Err(i + 1),
                    };
                    let field = Domain::any();
                    if let Some(found) = self.field(c, &field, vars, &place) {
                        return Some(found);
                    }
                }
                PatternItem::Slot(s) => {
                    let Some(slot) = template
                        .and_then(|t| t.slot_index(&s.name.text).map(|index| &t.slots[index]))
                    else {
                        continue;
                    };
                    let place = Place {
                        ce: self.number,
                        slot: Ok(s.name.text.clone()),
                    };
                    if let Some(found) = literal_violation(&s.constraints, slot, self.number) {
                        return Some(found);
                    }
                    let found = if slot.multi {
                        self.multislot(&s.constraints, &slot.constraints, vars, &place)
                    } else {
                        let domain = Domain::of_slot(&slot.constraints, false);
                        s.constraints
                            .iter()
                            .find_map(|c| self.field(c, &domain, vars, &place))
                    };
                    if found.is_some() {
                        return found;
                    }
                }
            }
        }
        None
    }

    /// A multislot's constraints: one multifield variable or wildcard stands for the whole
    /// slot; otherwise each is a field of it, and together their numbers of fields must fit
    /// the slot's cardinality.
    fn multislot(
        &mut self,
        items: &[Constraint],
        slot: &Constraints,
        vars: &mut Vars,
        place: &Place,
    ) -> Option<Found> {
        if let [only] = items {
            if is_multi(only) {
                return self.field(only, &Domain::of_slot(slot, true), vars, place);
            }
        }
        let each = Domain::of_slot(slot, false);
        let (mut min, mut max) = (0i64, Some(0i64));
        for c in items {
            if let Some(found) = self.field(c, &each, vars, place) {
                return Some(found);
            }
            if !is_multi(c) {
                min += 1;
                max = max.map(|m| m + 1);
                continue;
            }
            let known = binder(c)
                .and_then(|t| match &t.kind {
                    TermKind::MultiVariable(v) => vars.get(v),
                    _ => None,
                })
                .map(|d| d.cardinality);
            match known {
                Some((lo, hi)) => {
                    min += lo;
                    max = max.zip(hi).map(|(m, h)| m + h);
                }
                None => max = None,
            }
        }
        let group = Domain {
            cardinality: (min, max),
            ..Domain::any()
        };
        if group
            .intersect(&Domain::of_slot(slot, true))
            .cardinality_unmatchable()
        {
            let Ok(name) = &place.slot else { return None };
            return Some((
                ErrorId::new("CSTRNCHK", 1),
                format!(
                    "The group of restrictions found in CE #{} does not satisfy the cardinality restrictions for slot '{name}'.",
                    place.ce
                ),
            ));
        }
        None
    }

    /// One field's connected constraint, against what the field can hold.
    fn field(
        &mut self,
        c: &Constraint,
        field: &Domain,
        vars: &mut Vars,
        place: &Place,
    ) -> Option<Found> {
        let binder = binder(c);
        let mut result: Option<Domain> = None;
        for alternative in &c.alternatives {
            let mut and = field.clone();
            for term in alternative.iter().filter(|t| !t.negated) {
                let narrowed = match &term.kind {
                    TermKind::Literal(lit) => {
                        Some(Domain::of_value(&crate::eval::literal_value(lit)))
                    }
                    TermKind::Variable(v) | TermKind::MultiVariable(v) => vars.get(v).cloned(),
                    TermKind::ReturnValue(e) => Some(Domain::of_types(self.returns(e))),
                    _ => None,
                };
                if let Some(d) = narrowed {
                    and = and.intersect(&d);
                }
            }
            for term in alternative.iter().filter(|t| t.negated) {
                if let TermKind::Literal(lit) = &term.kind {
                    and.remove(&crate::eval::literal_value(lit));
                }
            }
            result = Some(match result {
                None => and,
                Some(r) => r.union(&and),
            });
        }
        let result = result.unwrap_or_else(|| field.clone());
        let variable = binder.and_then(|t| match &t.kind {
            TermKind::Variable(v) | TermKind::MultiVariable(v) => Some(v.clone()),
            _ => None,
        });
        if result.unmatchable() || result.cardinality_unmatchable() {
            let who = match &variable {
                Some(v) => format!("Variable ?{v} in CE #{}", place.ce),
                None => format!("Pattern #{}", place.ce),
            };
            let whereabouts = match &place.slot {
                Ok(slot) => format!("slot '{slot}'"),
                Err(field) => format!("field #{field}"),
            };
            return Some((
                ErrorId::new("RULECSTR", 1),
                format!(
                    "{who} {whereabouts} has constraint conflicts which make the pattern unmatchable."
                ),
            ));
        }
        if let Some(v) = variable {
            vars.insert(v, result);
        }
        // The place's text is made only where a predicate may need it for a message.
        c.alternatives
            .iter()
            .flatten()
            .find_map(|term| match &term.kind {
                TermKind::Predicate(e) => self.predicate(e, vars, &place.text(), "\n"),
                _ => None,
            })
    }

    /// The single-field types an expression can give (all, unless a builtin's call).
    fn returns(&self, e: &Expr) -> u16 {
        match &e.kind {
            ExprKind::Call(call) if call.builtin && !call.expands() => {
                match self.env.functions.lookup(&call.name.text) {
                    Some(id) => {
                        let bits = type_bits::of_types(self.env.functions.get(id).returns);
                        if bits == 0 {
                            ALL_TYPES
                        } else {
                            bits
                        }
                    }
                    None => ALL_TYPES,
                }
            }
            ExprKind::Literal(lit) => {
                crate::facts::template::value_type_bit(&crate::eval::literal_value(lit))
            }
            _ => ALL_TYPES,
        }
    }

    /// The variables passed to builtin `call` as arguments whose types it restricts: each
    /// with its argument's position and the slot type bits the argument takes.
    fn restricted_variables<'c>(
        &self,
        call: &'c clipsx_lang::ast::Call,
    ) -> Vec<(usize, &'c String, u16)> {
        let Some(id) = self.env.functions.lookup(&call.name.text) else {
            return Vec::new();
        };
        let arg_types = self.env.functions.get(id).arg_types;
        call.args
            .iter()
            .enumerate()
            .filter_map(|(i, arg)| match &arg.kind {
                ExprKind::Variable(v) => Some((i, v, type_bits::of_types(arg_types.of(i)))),
                _ => None,
            })
            .filter(|&(_, _, accepted)| accepted != 0 && accepted != ALL_TYPES)
            .collect()
    }

    /// A predicate or test: each builtin call's variable arguments must have types the
    /// argument takes (`[RULECSTR2]`), and are narrowed to them. Calls inside `and` and `not`
    /// count; the alternatives of an `or` narrow nothing.
    fn predicate(&self, e: &Expr, vars: &mut Vars, place: &str, sep: &str) -> Option<Found> {
        let ExprKind::Call(call) = &e.kind else {
            return None;
        };
        if !call.builtin || call.expands() {
            return None;
        }
        if matches!(call.name.text.as_str(), "and" | "not") {
            return call
                .args
                .iter()
                .find_map(|a| self.predicate(a, vars, place, sep));
        }
        for (i, v, accepted) in self.restricted_variables(call) {
            let Some(known) = vars.get(v) else { continue };
            if known.possible_types() & accepted == 0 {
                return Some((
                    ErrorId::new("RULECSTR", 2),
                    format!(
                        "Previous variable bindings of ?{v} caused the type restrictions\nfor argument #{} of the expression {}{sep}found in {place} to be violated.",
                        i + 1,
                        clipsx_lang::parser::expression_text(e)
                    ),
                ));
            }
            let narrowed = known.intersect(&Domain::of_types(accepted));
            vars.insert(v.clone(), narrowed);
        }
        None
    }

    /// The RHS: a variable with one binding (on the LHS, or one `bind` on the RHS) has the
    /// types that binding gives, which the builtins it is passed to must take
    /// (`[RULECSTR3]`).
    fn actions(&self, actions: &[Expr], lhs: &Vars) -> Option<Found> {
        let mut binds: HashMap<String, Vec<Expr>> = HashMap::default();
        let mut loops: Vec<String> = Vec::new();
        for a in actions {
            clipsx_lang::parser::visit(a, &mut |e| match &e.kind {
                ExprKind::Bind(b) => {
                    if let BindTarget::Local(name) = &b.target {
                        binds
                            .entry(name.text.clone())
                            .or_default()
                            .extend(b.values.first().cloned());
                    }
                }
                ExprKind::LoopForCount(l) => {
                    loops.extend(l.variable.iter().map(|n| n.text.clone()))
                }
                ExprKind::Foreach(f) => loops.extend(f.variable.iter().map(|n| n.text.clone())),
                _ => {}
            });
        }
        let known = |v: &str| -> Option<u16> {
            if loops.iter().any(|l| l == v) {
                return None;
            }
            match (lhs.get(v), binds.get(v).map(Vec::as_slice)) {
                (Some(d), None) => Some(d.possible_types()),
                (None, Some([value])) => Some(self.returns(value)),
                _ => None,
            }
        };
        let mut found = None;
        for a in actions {
            clipsx_lang::parser::visit(a, &mut |e| {
                if found.is_some() {
                    return;
                }
                let ExprKind::Call(call) = &e.kind else {
                    return;
                };
                if !call.builtin || call.expands() {
                    return;
                }
                for (i, v, accepted) in self.restricted_variables(call) {
                    if known(v).is_some_and(|types| types & accepted == 0) {
                        found = Some((
                            ErrorId::new("RULECSTR", 3),
                            format!(
                                "Previous variable bindings of ?{v} caused the type restrictions\nfor argument #{} of the expression {} found in the rule's RHS to be violated.",
                                i + 1,
                                clipsx_lang::parser::expression_text(e)
                            ),
                        ));
                        return;
                    }
                }
            });
        }
        found
    }
}

/// `[CSTRNCHK1]` for a constant of a slot's constraints (negated or not) that the slot's
/// type, allowed values or range refuse: CLIPS checks them as the slot is read.
fn literal_violation(
    constraints: &[Constraint],
    slot: &crate::facts::Slot,
    ce: usize,
) -> Option<Found> {
    let problem = constraints
        .iter()
        .flat_map(|c| c.alternatives.iter().flatten())
        .find_map(|term| match &term.kind {
            TermKind::Literal(lit) => crate::facts::template::violation(
                &slot.constraints,
                &crate::eval::literal_value(lit),
            ),
            _ => None,
        })?;
    Some((
        ErrorId::new("CSTRNCHK", 1),
        format!(
            "A literal restriction value found in CE #{ce} {problem} for slot '{}'.",
            slot.name
        ),
    ))
}

/// The term that binds the field: the leading variable when it stands alone or is followed
/// by `&` (CLIPS's rule); `None` when the constraint starts otherwise.
fn binder(c: &Constraint) -> Option<&Term> {
    let first = match c.alternatives.as_slice() {
        [only] => only.first(),
        [first, ..] if first.len() > 1 => first.first(),
        _ => None,
    }?;
    (!first.negated).then_some(first)
}

/// Whether the constraint stands for any number of fields (`$?x`, `$?`).
fn is_multi(c: &Constraint) -> bool {
    c.alternatives
        .first()
        .and_then(|a| a.first())
        .is_some_and(|t| matches!(t.kind, TermKind::MultiVariable(_) | TermKind::MultiWildcard))
}
