//! From a rule's conditional elements to the matcher's plan: `or` split into disjuncts,
//! `exists` and `forall` rewritten, each pattern's tests divided between the alpha level
//! (this fact alone) and the join level (tests against variables of earlier patterns).

mod pattern;
use clipsx_lang::ast::*;
use pattern::plan_pattern;
use rustc_hash::FxHashMap as HashMap;
use std::cell::Cell;
use std::rc::Rc;

/// One test of a field's value made at the alpha level.
#[derive(Clone, Debug, PartialEq)]
pub enum FieldTest {
    /// The field equals (or, negated, differs from) the constant.
    Constant(Literal, bool),
    /// Any value.
    Any,
    /// The field equals (negated: differs from) the value captured at `capture`.
    SameAs(usize, bool),
    /// `:(expr)`, using only this pattern's own variables.
    Predicate(Expr, bool),
    /// `=(expr)`, using only this pattern's own variables.
    ReturnValue(Expr, bool),
}

/// One field constraint: tests that must all pass, then alternatives (`|`) of conjunctions
/// (`&`) of tests, one of which must pass (none: no further test). The matched value is
/// recorded at `capture`.
#[derive(Clone, Debug, PartialEq)]
pub struct FieldConstraint {
    pub multi: bool,
    pub require: Vec<FieldTest>,
    pub alternatives: Vec<Vec<FieldTest>>,
    pub capture: usize,
}

/// The constraints on one slot of a template fact (slot 0 for an ordered fact's fields).
#[derive(Clone, Debug, PartialEq)]
pub struct SlotMatch {
    pub slot: usize,
    /// A multislot (or an ordered fact's fields): constraints match a sequence of fields.
    pub multi_slot: bool,
    pub constraints: Vec<FieldConstraint>,
}

impl AlphaPattern {
    /// What CLIPS's pattern network would make of this pattern: its tests in written order,
    /// without the variables that only bind. Patterns with the same signature share one CLIPS
    /// pattern node, which decides the order facts reach rules in.
    pub fn signature(&self) -> String {
        self.signature_path().concat()
    }

    /// [`Self::signature`] cut into the nodes of CLIPS's pattern tree: the relation (its
    /// network), then the nodes of each tested field. A field of a multislot (or of an
    /// ordered fact) is a node even when it tests nothing (it counts the fields), and the
    /// last one says so; a field tested only against one constant is two nodes, as CLIPS
    /// files constants under a selector node for the field, shared by every constant.
    pub fn signature_path(&self) -> Vec<String> {
        let mut sig = vec![self.relation.clone()];
        for slot in &self.slots {
            let last = slot.constraints.len().saturating_sub(1);
            for (i, c) in slot.constraints.iter().enumerate() {
                let tests: Vec<&FieldTest> = c
                    .require
                    .iter()
                    .chain(c.alternatives.iter().flatten())
                    .filter(|t| **t != FieldTest::Any)
                    .collect();
                let field = match slot.multi_slot {
                    true => format!("{}:{}{}", slot.slot, i, if c.multi { "$" } else { "" }),
                    false if tests.is_empty() => continue,
                    false => format!("{}", slot.slot),
                };
                let end = if slot.multi_slot && i == last {
                    " end"
                } else {
                    ""
                };
                match tests.as_slice() {
                    [FieldTest::Constant(value, false)] if c.alternatives.len() <= 1 => {
                        sig.push(format!(" ({field} selector)"));
                        sig.push(format!(" ={value:?}{end}"));
                    }
                    _ => {
                        let text: String = tests.iter().map(|t| format!("{t:?}")).collect();
                        sig.push(format!(" ({field}:{text}{end})"));
                    }
                }
            }
            if slot.multi_slot && slot.constraints.is_empty() {
                sig.push(format!(" ({}: empty)", slot.slot));
            }
        }
        sig
    }
}

/// A pattern as the alpha level matches it.
#[derive(Clone, Debug, PartialEq)]
pub struct AlphaPattern {
    pub relation: String,
    pub slots: Vec<SlotMatch>,
    /// How many capture positions the pattern numbers; a match records the first
    /// `free_from` of them and reads the rest from its fact.
    pub captures: usize,
    /// Names of this pattern's own variables and where they are captured, for alpha-level
    /// predicates.
    pub locals: Vec<(VarName, usize)>,
    /// Captures from here on are template slots that test nothing, slot `s` at
    /// `free_from + s` (see `plan_pattern`), so that patterns naming different ones share
    /// an alpha memory. They are not among `slots` (there is nothing to test) and not copied
    /// into a match: [`super::AlphaMatch::capture`] reads slot `s` of the match's fact.
    pub free_from: usize,
}

/// A test made when a match joins the partial match before it.
#[derive(Clone, Debug, PartialEq)]
pub enum JoinTest {
    /// Capture `capture` equals (negated: differs from) the earlier variable `var`.
    Equal {
        capture: usize,
        var: String,
        negated: bool,
    },
    /// The whole field constraint at `capture`, which uses earlier variables.
    Field {
        capture: usize,
        multi: bool,
        alternatives: Vec<Vec<Term>>,
    },
    /// A `test` CE that follows the pattern: CLIPS makes it part of the pattern's join.
    Expr(Expr),
}

#[derive(Clone, Debug, PartialEq)]
pub struct PatternStep {
    pub alpha: AlphaPattern,
    pub joins: Vec<JoinTest>,
    /// `?f <-`.
    pub address: Option<VarName>,
    /// The variables this pattern binds for later steps and the actions.
    pub binds: Vec<(VarName, usize)>,
    /// Inside a `logical` CE.
    pub logical: bool,
    /// For a not or exists: the tests of `test` CEs right after it, which CLIPS makes the
    /// join's secondary test: the join passes a partial match only if they hold for it
    /// (they do not count in the rule's complexity).
    pub secondary: Vec<Expr>,
}

impl AlphaPattern {
    /// A hash of what [`AlphaPattern::same_tests`] compares. It is coarse (predicates count
    /// by kind only): patterns with the same tests hash alike, and a finder confirms a hit
    /// with `same_tests`.
    pub fn tests_hash(&self) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut h = rustc_hash::FxHasher::default();
        self.relation.hash(&mut h);
        (self.captures, self.free_from).hash(&mut h);
        for s in &self.slots {
            (s.slot, s.multi_slot, s.constraints.len()).hash(&mut h);
            for c in &s.constraints {
                (c.multi, c.capture, c.require.len(), c.alternatives.len()).hash(&mut h);
                let alternatives = c.alternatives.iter().flatten();
                for test in c.require.iter().chain(alternatives) {
                    std::mem::discriminant(test).hash(&mut h);
                    match test {
                        FieldTest::Constant(literal, negated) => {
                            crate::eval::literal_value(literal).hash_into(&mut h);
                            negated.hash(&mut h);
                        }
                        FieldTest::SameAs(capture, negated) => (capture, negated).hash(&mut h),
                        FieldTest::Any | FieldTest::Predicate(..) | FieldTest::ReturnValue(..) => {}
                    }
                }
            }
        }
        h.finish()
    }

    /// Whether `other` makes the same tests and captures: the names of the variables left
    /// out, what decides which facts a pattern matches and what it captures (patterns that
    /// agree share an alpha memory).
    pub fn same_tests(&self, other: &AlphaPattern) -> bool {
        self.relation == other.relation
            && self.captures == other.captures
            && self.free_from == other.free_from
            && self.slots == other.slots
    }
}

impl PatternStep {
    /// Whether a join made for `self` serves `other` too: the same tests (of the alpha
    /// pattern and against earlier variables), whatever variables each binds for later;
    /// with planned names, two such steps bind different fields under different names.
    pub fn same_join(&self, other: &PatternStep) -> bool {
        // Written names (a plan that kept them) may mean different fields in two rules.
        let planned = |s: &PatternStep| {
            s.binds.iter().all(|(n, _)| n.starts_with(' '))
                && s.address.as_ref().is_none_or(|a| a.starts_with(' '))
        };
        if !planned(self) || !planned(other) {
            let mut same = self.clone();
            same.logical = other.logical;
            return same == *other;
        }
        self.alpha.same_tests(&other.alpha)
            && self.joins == other.joins
            && self.secondary == other.secondary
    }

    /// `self` also binding what `other` binds (a join shared by both).
    pub fn with_names_of(&self, other: &PatternStep) -> PatternStep {
        let mut merged = self.clone();
        for b in &other.binds {
            if !merged.binds.contains(b) {
                merged.binds.push(b.clone());
            }
        }
        for l in &other.alpha.locals {
            if !merged.alpha.locals.contains(l) {
                merged.alpha.locals.push(l.clone());
            }
        }
        if merged.address.is_none() {
            merged.address = other.address.clone();
        }
        merged
    }
}

/// One step of a rule's plan, in the order the rule's CEs are written.
#[derive(Clone, Debug, PartialEq)]
pub enum Step {
    Pattern(PatternStep),
    /// `(not <pattern>)`: passes while no fact matches.
    Not(PatternStep),
    /// `(exists <pattern>)`: passes once while some fact matches.
    Exists(PatternStep),
    /// `(test <expr>)`.
    Test(Expr),
    /// Opens a negated conjunction (`not (and ...)`, `forall`, `exists (and ...)`): the steps
    /// up to `end` form a sub-chain, and the partial match passes while the sub-chain has no
    /// complete match.
    NotAllBegin {
        end: usize,
        /// `exists` of several CEs: CLIPS's exists conjunction, which passes while the
        /// sub-chain has some complete match instead.
        exists: bool,
    },
    /// Closes the negated conjunction opened at `begin`.
    NotAllEnd {
        begin: usize,
    },
}

/// Why a rule cannot be planned yet.
#[derive(Clone, Debug, PartialEq)]
pub struct Unsupported(pub &'static str);

/// The slots (name, multislot?) of the deftemplate `relation`; `None` for an ordered relation.
pub type SlotLookup<'a> = dyn Fn(&str) -> Option<Vec<(String, bool)>> + 'a;

/// One disjunct's plan.
#[derive(Clone, Debug, PartialEq)]
pub struct Disjunct {
    pub steps: Vec<Step>,
    /// The rule's variables (as written) and the names the plan gives them (see [`Bound`]);
    /// `None` when the plan keeps the written names.
    pub vars: Option<Vec<(VarName, VarName)>>,
}

/// Splits the LHS into disjuncts (one per combination of `or` alternatives) and plans each.
pub fn plan(conditions: &[CondElem], slots: &SlotLookup<'_>) -> Result<Vec<Disjunct>, Unsupported> {
    // Most rules have nothing to rewrite; they are not copied.
    let rewritten: Vec<CondElem>;
    let conditions = if conditions.iter().any(|ce| needs_rewrite(ce, false)) {
        rewritten = conditions.iter().map(without_negated_ors).collect();
        &rewritten[..]
    } else {
        conditions
    };
    disjuncts(conditions)
        .into_iter()
        .map(|ces| {
            // Named by position, so that rules writing the same tests with other variable
            // names share pattern nodes and joins, as in CLIPS; an LHS expression the
            // renaming cannot reach keeps the written names (and shares only with itself).
            for canonical in [true, false] {
                let mut bound = Bound::new(canonical);
                let mut steps = Vec::new();
                plan_ces(&ces, &mut bound, false, slots, &mut steps)?;
                if bound.failed.get() {
                    continue;
                }
                let vars = canonical.then(|| {
                    let mut vars: Vec<(VarName, VarName)> = bound
                        .names
                        .iter()
                        .map(|(user, planned)| (VarName::from(user.as_str()), planned.clone()))
                        .collect();
                    vars.sort();
                    vars
                });
                return Ok(Disjunct { steps, vars });
            }
            unreachable!("the written names always plan")
        })
        .collect()
}

/// The variables bound by earlier steps, by their written name, with the name the plan
/// gives each. With `canonical`, a variable is named after where it is first bound (step,
/// field): CLIPS compares tests by the positions their variables refer to, never by name, so
/// `(a ?x)` and `(a ?)` are one pattern and one join. Without, the written name is kept.
#[derive(Clone)]
struct Bound {
    names: HashMap<String, VarName>,
    canonical: bool,
    /// An expression held a variable inside a form the renaming does not enter.
    failed: Rc<Cell<bool>>,
}

impl Bound {
    fn new(canonical: bool) -> Bound {
        Bound {
            names: HashMap::default(),
            canonical,
            failed: Rc::new(Cell::new(false)),
        }
    }

    fn contains(&self, name: &str) -> bool {
        self.names.contains_key(name)
    }

    fn insert(&mut self, user: &str, planned: String) {
        let planned = if self.canonical {
            planned
        } else {
            user.to_string()
        };
        self.names
            .insert(user.to_string(), VarName::from(planned.as_str()));
    }

    /// The planned name of an earlier variable (its written name if it has none).
    fn name(&self, user: &str) -> String {
        self.names
            .get(user)
            .map_or_else(|| user.to_string(), |n| n.to_string())
    }

    /// `e` with its variables named as planned: `local` names this pattern's own (written
    /// name, planned name), the others are earlier ones.
    fn rename(&self, e: &Expr, local: &[(String, String)]) -> Expr {
        if !self.canonical {
            return e.clone();
        }
        let planned = |v: &str| {
            local
                .iter()
                .find(|(n, _)| n == v)
                .map(|(_, p)| p.clone())
                .or_else(|| self.names.get(v).map(|n| n.to_string()))
        };
        let kind = match &e.kind {
            ExprKind::Variable(v) => ExprKind::Variable(planned(v).unwrap_or_else(|| v.clone())),
            ExprKind::MultiVariable(v) => {
                ExprKind::MultiVariable(planned(v).unwrap_or_else(|| v.clone()))
            }
            ExprKind::Call(c) => ExprKind::Call(Call::new(
                c.name.clone(),
                c.args.iter().map(|a| self.rename(a, local)).collect(),
                c.builtin,
            )),
            ExprKind::Literal(_) | ExprKind::Global(_) | ExprKind::MultiGlobal(_) => e.kind.clone(),
            _ => {
                let mut reached = false;
                clipsx_lang::parser::visit(e, &mut |x| {
                    if let ExprKind::Variable(v) | ExprKind::MultiVariable(v) = &x.kind {
                        reached |= planned(v).is_some();
                    }
                });
                if reached {
                    self.failed.set(true);
                }
                e.kind.clone()
            }
        };
        Expr { kind, span: e.span }
    }

    /// A constraint term with its variables named as planned.
    fn rename_term(&self, t: &Term, local: &[(String, String)]) -> Term {
        let mut t = t.clone();
        t.kind = match &t.kind {
            TermKind::Variable(v) | TermKind::MultiVariable(v) if self.canonical => {
                let name = local
                    .iter()
                    .find(|(n, _)| n == v)
                    .map(|(_, p)| p.clone())
                    .unwrap_or_else(|| self.name(v));
                match &t.kind {
                    TermKind::Variable(_) => TermKind::Variable(name),
                    _ => TermKind::MultiVariable(name),
                }
            }
            TermKind::Predicate(e) => TermKind::Predicate(self.rename(e, local)),
            TermKind::ReturnValue(e) => TermKind::ReturnValue(self.rename(e, local)),
            other => other.clone(),
        };
        t
    }
}

/// How many joins a partial match passes before the next step's: its place in the chain of
/// tokens. A closed negated conjunction counts as its closing join; the steps of an open one
/// continue from where it opened, as its sub-chain hangs from the same join.
pub fn chain_depth(steps: &[Step]) -> usize {
    let mut depth = 0;
    let mut i = 0;
    while i < steps.len() {
        match &steps[i] {
            Step::NotAllBegin { end, .. } if *end > i => {
                depth += 1;
                i = end + 1;
            }
            Step::NotAllBegin { .. } | Step::NotAllEnd { .. } => i += 1,
            _ => {
                depth += 1;
                i += 1;
            }
        }
    }
    depth
}

/// The planned name of capture `capture` of the pattern whose join is at depth `step` of
/// the chain (see [`chain_depth`]): the token's view, the same for every rule sharing it.
fn field_name(step: usize, capture: usize) -> String {
    let mut name = String::with_capacity(8);
    name.push(' ');
    push_decimal(&mut name, step);
    name.push(':');
    push_decimal(&mut name, capture);
    name
}

/// The planned name of the fact address of the pattern at depth `step`.
fn address_name(step: usize) -> String {
    let mut name = String::with_capacity(8);
    name.push(' ');
    push_decimal(&mut name, step);
    name.push_str(":f");
    name
}

/// Appends `n` in decimal. (The planned names are made for every variable of every rule;
/// `format!` took a tenth of loading 10,000 rules.)
fn push_decimal(out: &mut String, n: usize) {
    if n >= 10 {
        push_decimal(out, n / 10);
    }
    out.push(char::from(b'0' + (n % 10) as u8));
}

/// The planned name of capture `capture` of a pattern, as the pattern's own tests see it
/// (the same wherever the pattern stands, so identical patterns share one alpha memory).
fn local_name(capture: usize) -> String {
    let mut name = String::with_capacity(4);
    name.push(' ');
    push_decimal(&mut name, capture);
    name
}

/// Whether [`without_negated_ors`] changes `ce`: an `or` under a `not`, `exists` or
/// `forall` (`negated`: `ce` is itself under one), or a `(not (not ...))`.
fn needs_rewrite(ce: &CondElem, negated: bool) -> bool {
    match &ce.kind {
        CondElemKind::Or(inner) => negated || inner.iter().any(|c| needs_rewrite(c, negated)),
        CondElemKind::Not(inner) => {
            matches!(inner.kind, CondElemKind::Not(_)) || needs_rewrite(inner, true)
        }
        CondElemKind::Exists(inner) | CondElemKind::Forall(inner) => {
            inner.iter().any(|c| needs_rewrite(c, true))
        }
        CondElemKind::And(inner) | CondElemKind::Logical(inner) => {
            inner.iter().any(|c| needs_rewrite(c, negated))
        }
        CondElemKind::Pattern(_) | CondElemKind::Test(_) => false,
    }
}

/// `ce` with every `or` under a `not`, `exists` or `forall` moved out of it, as CLIPS does
/// (De Morgan): `(not (or A B))` is `(not A) (not B)`, `(exists (or A B))` is
/// `(not (and (not A) (not B)))`, and a `forall` holding an `or` is first written as the
/// `(not (and A (not (and B...))))` it stands for. What is left has `or`s only where
/// [`disjuncts`] splits the rule.
fn without_negated_ors(ce: &CondElem) -> CondElem {
    let at = |kind| CondElem {
        kind,
        span: ce.span,
    };
    let conjunction = |mut ces: Vec<CondElem>| {
        if ces.len() == 1 {
            ces.pop().expect("one")
        } else {
            at(CondElemKind::And(ces))
        }
    };
    let all = |ces: &[CondElem]| ces.iter().map(without_negated_ors).collect::<Vec<_>>();
    let negated_each = |alternatives: Vec<Vec<CondElem>>| {
        alternatives
            .into_iter()
            .map(|d| at(CondElemKind::Not(Box::new(conjunction(d)))))
            .collect::<Vec<_>>()
    };
    match &ce.kind {
        CondElemKind::Not(inner) => {
            let inner = without_negated_ors(inner);
            // (not (not X)) is (exists X), as CLIPS reads it: one join.
            if let CondElemKind::Not(x) = &inner.kind {
                let ces = match &x.kind {
                    CondElemKind::And(v) => v.clone(),
                    _ => vec![(**x).clone()],
                };
                return at(CondElemKind::Exists(ces));
            }
            let alternatives = disjuncts(std::slice::from_ref(&inner));
            if alternatives.len() <= 1 {
                at(CondElemKind::Not(Box::new(inner)))
            } else {
                at(CondElemKind::And(negated_each(alternatives)))
            }
        }
        CondElemKind::Exists(inner) => {
            let inner = all(inner);
            let alternatives = disjuncts(&inner);
            if alternatives.len() <= 1 {
                at(CondElemKind::Exists(inner))
            } else {
                let none = at(CondElemKind::And(negated_each(alternatives)));
                at(CondElemKind::Not(Box::new(none)))
            }
        }
        CondElemKind::Forall(inner) => {
            let inner = all(inner);
            let has_or = |ces: &[CondElem]| disjuncts(ces).len() > 1;
            if inner.is_empty() || (!has_or(&inner[..1]) && !has_or(&inner[1..])) {
                return at(CondElemKind::Forall(inner));
            }
            let rest = at(CondElemKind::Not(Box::new(conjunction(
                inner[1..].to_vec(),
            ))));
            let counter = conjunction(vec![inner[0].clone(), rest]);
            without_negated_ors(&at(CondElemKind::Not(Box::new(counter))))
        }
        CondElemKind::And(inner) => at(CondElemKind::And(all(inner))),
        CondElemKind::Or(inner) => at(CondElemKind::Or(all(inner))),
        CondElemKind::Logical(inner) => at(CondElemKind::Logical(all(inner))),
        CondElemKind::Pattern(_) | CondElemKind::Test(_) => ce.clone(),
    }
}

/// Every way of choosing one alternative of each `or`, as flat CE lists.
fn disjuncts(ces: &[CondElem]) -> Vec<Vec<CondElem>> {
    let mut out: Vec<Vec<CondElem>> = vec![Vec::new()];
    for ce in ces {
        let options: Vec<Vec<CondElem>> = match &ce.kind {
            CondElemKind::Or(alts) => alts
                .iter()
                .flat_map(|a| disjuncts(std::slice::from_ref(a)))
                .collect(),
            CondElemKind::And(inner) => disjuncts(inner),
            CondElemKind::Logical(inner) => disjuncts(inner)
                .into_iter()
                .map(|d| {
                    vec![CondElem {
                        kind: CondElemKind::Logical(d),
                        span: ce.span,
                    }]
                })
                .collect(),
            _ => {
                for prefix in &mut out {
                    prefix.push(ce.clone());
                }
                continue;
            }
        };
        if let [only] = options.as_slice() {
            // No alternatives here (most CEs): every disjunct grows in place, instead of
            // being copied whole for each CE of the rule.
            for prefix in &mut out {
                prefix.extend(only.iter().cloned());
            }
            continue;
        }
        out = out
            .into_iter()
            .flat_map(|prefix| {
                options.iter().map(move |o| {
                    let mut p = prefix.clone();
                    p.extend(o.iter().cloned());
                    p
                })
            })
            .collect();
    }
    out
}

fn plan_ces(
    ces: &[CondElem],
    bound: &mut Bound,
    logical: bool,
    slots: &SlotLookup<'_>,
    steps: &mut Vec<Step>,
) -> Result<(), Unsupported> {
    for ce in ces {
        match &ce.kind {
            CondElemKind::Pattern(p) => {
                let step = chain_depth(steps);
                steps.push(Step::Pattern(plan_pattern(p, step, bound, logical, slots)))
            }
            CondElemKind::Logical(inner) => plan_ces(inner, bound, true, slots, steps)?,
            CondElemKind::And(inner) => plan_ces(inner, bound, logical, slots, steps)?,
            CondElemKind::Test(e) => {
                let e = bound.rename(e, &[]);
                match steps.last_mut() {
                    // A test after a pattern becomes part of that pattern's join, as in
                    // CLIPS; after a not or exists, that join's secondary test.
                    Some(Step::Pattern(p)) => p.joins.push(JoinTest::Expr(e)),
                    Some(Step::Not(p) | Step::Exists(p)) => p.secondary.push(e),
                    _ => steps.push(Step::Test(e)),
                }
            }
            // A not or exists of tests alone is one test, as in CLIPS: it adds no partial
            // match of its own (no `*` in an activation's basis).
            CondElemKind::Not(_) | CondElemKind::Exists(_) | CondElemKind::Forall(_)
                if tests_only(ce).is_some() =>
            {
                let e = bound.rename(&tests_only(ce).expect("checked"), &[]);
                match steps.last_mut() {
                    Some(Step::Pattern(p)) => p.joins.push(JoinTest::Expr(e)),
                    Some(Step::Not(p) | Step::Exists(p)) => p.secondary.push(e),
                    _ => steps.push(Step::Test(e)),
                }
            }
            CondElemKind::Not(inner) => match &inner.kind {
                CondElemKind::Pattern(p) => {
                    let mut local = bound.clone();
                    let step = chain_depth(steps);
                    steps.push(Step::Not(plan_pattern(p, step, &mut local, logical, slots)));
                }
                _ => {
                    let mut local = bound.clone();
                    conjunction(steps, false, |s| {
                        plan_ces(std::slice::from_ref(inner), &mut local, logical, slots, s)
                    })?;
                }
            },
            CondElemKind::Exists(inner) => match inner.as_slice() {
                [CondElem {
                    kind: CondElemKind::Pattern(p),
                    ..
                }] => {
                    let mut local = bound.clone();
                    let step = chain_depth(steps);
                    steps.push(Step::Exists(plan_pattern(
                        p, step, &mut local, logical, slots,
                    )));
                }
                _ => {
                    // One join over the conjunction, as CLIPS's exists of several CEs.
                    let mut local = bound.clone();
                    conjunction(steps, true, |s| {
                        plan_ces(inner, &mut local, logical, slots, s)
                    })?;
                }
            },
            CondElemKind::Forall(inner) => {
                // (forall A B...) is (not (and A (not (and B...)))).
                let mut local = bound.clone();
                conjunction(steps, false, |s| {
                    plan_ces(&inner[..1], &mut local, logical, slots, s)?;
                    conjunction(s, false, |s2| {
                        plan_ces(&inner[1..], &mut local, logical, slots, s2)
                    })
                })?;
            }
            CondElemKind::Or(_) => unreachable!("disjuncts() removed every or"),
        }
    }
    Ok(())
}

/// The one expression a CE made only of tests stands for (`(not (test X))` is
/// `(test (not X))`, `(exists (test X) (test Y))` is `(test (and X Y))`, a `forall` of
/// tests the test it stands for); `None` when it holds a pattern.
fn tests_only(ce: &CondElem) -> Option<Expr> {
    let call = |name: &str, args: Vec<Expr>| Expr {
        kind: clipsx_lang::ast::ExprKind::Call(clipsx_lang::ast::Call::new(
            clipsx_lang::ast::Name {
                text: name.to_string(),
                span: ce.span,
            },
            args,
            true,
        )),
        span: ce.span,
    };
    let all = |ces: &[CondElem]| -> Option<Expr> {
        let mut exprs = ces.iter().map(tests_only).collect::<Option<Vec<_>>>()?;
        match exprs.len() {
            0 => None,
            1 => exprs.pop(),
            _ => Some(call("and", exprs)),
        }
    };
    match &ce.kind {
        CondElemKind::Test(e) => Some(e.clone()),
        CondElemKind::And(inner) | CondElemKind::Exists(inner) => all(inner),
        CondElemKind::Not(inner) => Some(call("not", vec![tests_only(inner)?])),
        // (forall A B...) is (not (and A (not (and B...)))).
        CondElemKind::Forall(inner) if !inner.is_empty() => {
            let first = tests_only(&inner[0])?;
            let rest = all(&inner[1..])?;
            Some(call(
                "not",
                vec![call("and", vec![first, call("not", vec![rest])])],
            ))
        }
        _ => None,
    }
}

/// How many of a disjunct's joins, from the first, its `logical` CEs span: one per pattern
/// step, and one per negated or exists conjunction (its closing join; the sub-chain's joins
/// are off the rule's chain).
pub fn logical_joins(steps: &[Step]) -> usize {
    let is_logical =
        |s: &Step| matches!(s, Step::Pattern(p) | Step::Not(p) | Step::Exists(p) if p.logical);
    let mut joins = 0;
    let mut i = 0;
    while i < steps.len() {
        match &steps[i] {
            s if is_logical(s) => i += 1,
            Step::NotAllBegin { end, .. } if steps[i + 1..*end].iter().any(is_logical) => {
                i = end + 1;
            }
            _ => break,
        }
        joins += 1;
    }
    joins
}

/// A rule disjunct's complexity, as the complexity, simplicity and lex strategies use it: one
/// per pattern, constant test, compared variable and top-level call in a test.
pub fn complexity(steps: &[Step]) -> u32 {
    let mut total = 0;
    for (i, step) in steps.iter().enumerate() {
        match step {
            Step::Pattern(p) | Step::Not(p) | Step::Exists(p) => total += pattern_complexity(p),
            Step::Test(e) => total += calls(e) + u32::from(i == 0),
            Step::NotAllBegin { .. } | Step::NotAllEnd { .. } => {}
        }
    }
    total
}

fn pattern_complexity(p: &PatternStep) -> u32 {
    let mut total = 1;
    for slot in &p.alpha.slots {
        for c in &slot.constraints {
            for t in c.require.iter().chain(c.alternatives.iter().flatten()) {
                total += match t {
                    FieldTest::Constant(..) | FieldTest::SameAs(..) => 1,
                    FieldTest::Predicate(e, _) | FieldTest::ReturnValue(e, _) => calls(e),
                    FieldTest::Any => 0,
                };
            }
        }
    }
    for j in &p.joins {
        total += match j {
            JoinTest::Equal { .. } => 1,
            JoinTest::Field { alternatives, .. } => alternatives
                .iter()
                .flatten()
                .map(|t| match &t.kind {
                    TermKind::Literal(_) | TermKind::Variable(_) | TermKind::MultiVariable(_) => 1,
                    TermKind::Predicate(e) | TermKind::ReturnValue(e) => calls(e),
                    _ => 0,
                })
                .sum(),
            JoinTest::Expr(e) => calls(e),
        };
    }
    total
}

/// Top-level calls of an expression; `and`, `or` and `not` count their arguments instead.
fn calls(e: &Expr) -> u32 {
    match &e.kind {
        ExprKind::Call(c) if matches!(c.name.text.as_str(), "and" | "or" | "not") => {
            c.args.iter().map(calls).sum()
        }
        ExprKind::Literal(_)
        | ExprKind::Variable(_)
        | ExprKind::MultiVariable(_)
        | ExprKind::Global(_)
        | ExprKind::MultiGlobal(_) => 0,
        _ => 1,
    }
}

/// Emits a negated conjunction (or, with `exists`, an exists conjunction) whose sub-chain
/// `inner` plans.
fn conjunction(
    steps: &mut Vec<Step>,
    exists: bool,
    inner: impl FnOnce(&mut Vec<Step>) -> Result<(), Unsupported>,
) -> Result<(), Unsupported> {
    let begin = steps.len();
    steps.push(Step::NotAllBegin { end: 0, exists });
    inner(steps)?;
    let end = steps.len();
    if end == begin + 2 && matches!(steps[begin + 1], Step::Pattern(_)) {
        // A conjunction of one pattern (and the tests CLIPS attaches to it) is that pattern
        // negated, as CLIPS reads it: one not (or exists) join, no sub-chain.
        if let Some(Step::Pattern(p)) = steps.pop() {
            steps.pop();
            steps.push(match exists {
                false => Step::Not(p),
                true => Step::Exists(p),
            });
        }
        return Ok(());
    }
    steps.push(Step::NotAllEnd { begin });
    steps[begin] = Step::NotAllBegin { end, exists };
    Ok(())
}

/// A variable's name as the matcher keeps it: shared, so that building a frame of the
/// variables a token binds copies no text.
pub type VarName = std::sync::Arc<str>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn planned_names_spell_their_numbers() {
        assert_eq!(field_name(0, 0), " 0:0");
        assert_eq!(field_name(12, 305), " 12:305");
        assert_eq!(address_name(9), " 9:f");
        assert_eq!(address_name(10), " 10:f");
        assert_eq!(local_name(7), " 7");
        assert_eq!(local_name(1_000_000), " 1000000");
    }
}
