//! The fact-set query functions (`any-factp`, `find-fact`, `find-all-facts`, `do-for-fact`,
//! `do-for-all-facts`, `delayed-do-for-all-facts`): their template restrictions, evaluated
//! when the query runs, and the combinations of facts tried against the query.

use crate::env::Environment;
use crate::eval::{Eval, Frame, Unwind};
use crate::facts::{FactId, TemplateId};
use crate::value::{Multifield, Value};
use clipsx_lang::ast::*;
use clipsx_lang::diagnostic::ErrorId;
use rustc_hash::FxHashMap;

/// A query tries this many combinations or more before its `?member:slot` references are
/// looked up once for the whole query ([`MemberSlots`]); a smaller one reads them by name.
const MEMBER_SLOTS_FROM: usize = 32;

/// The `?member:slot` references a running query makes to its own members, found once per
/// query call: each is then read from the member's fact by the slot's index, instead of
/// splitting the name and searching the template for every combination tried. References
/// inside a nested query, or in a deffunction the query calls, are not listed and are read
/// by name as before.
#[derive(Default)]
pub(crate) struct MemberSlots {
    /// By the address of the reference's expression: its place in `refs`. Only made for a
    /// query with more than [`MemberSlots::SCANNED`] references; fewer are looked for in
    /// `refs` directly, which costs less than hashing.
    by_expr: FxHashMap<usize, usize>,
    refs: Vec<MemberSlot>,
    /// The combination being tried, a fact per member.
    facts: Vec<FactId>,
}

struct MemberSlot {
    /// The address of the reference's expression.
    expr: usize,
    member: usize,
    /// Where the slot's name starts in the reference's variable name.
    slot_from: usize,
    /// The slot's index in the template of the fact it was last read from.
    resolved: Option<(TemplateId, usize)>,
}

impl MemberSlots {
    /// Up to this many references are found by a scan of the list.
    const SCANNED: usize = 8;

    /// Where reference `expr` is in `refs`.
    #[inline]
    fn position(&self, expr: &Expr) -> Option<usize> {
        let address = expr as *const Expr as usize;
        match self.by_expr.is_empty() {
            true => self.refs.iter().position(|r| r.expr == address),
            false => self.by_expr.get(&address).copied(),
        }
    }

    /// Forgets every slot index resolved so far (the templates are gone: `(clear)`).
    pub(crate) fn forget_resolved(&mut self) {
        for r in &mut self.refs {
            r.resolved = None;
        }
    }

    /// The references to `names` (the members) in `query`'s test and actions.
    fn of(query: &Query, names: &[&str]) -> MemberSlots {
        let mut out = MemberSlots::default();
        for e in std::iter::once(&query.query).chain(&query.actions) {
            clipsx_lang::parser::visit_while(e, &mut |x| match &x.kind {
                ExprKind::Variable(name) | ExprKind::MultiVariable(name) => {
                    if let Some((var, _)) = name.split_once(':') {
                        if let Some(member) = names.iter().position(|n| *n == var) {
                            out.refs.push(MemberSlot {
                                expr: x as *const Expr as usize,
                                member,
                                slot_from: var.len() + 1,
                                resolved: None,
                            });
                        }
                    }
                    false
                }
                // A nested query's members may take the same names.
                ExprKind::Query(_) => false,
                _ => true,
            });
        }
        if out.refs.len() > Self::SCANNED {
            out.by_expr = (out.refs.iter().enumerate())
                .map(|(i, r)| (r.expr, i))
                .collect();
        }
        out
    }
}

impl Environment {
    /// The fact-set queries: every combination of facts of the member variables' templates
    /// (the first variable varying slowest, facts in index order) is tried against the query.
    pub(crate) fn query(&mut self, query: &Query, frame: &mut Frame) -> Eval {
        let mut candidates: Vec<Vec<FactId>> = Vec::with_capacity(query.templates.len());
        for member in &query.templates {
            let mut ids = Vec::new();
            for t in &member.templates {
                // A restriction is a template name, or a multifield of them (a call or a
                // global can give either); the facts come in the order the names are given.
                let names = match self.eval(t, frame)? {
                    Value::Multifield(m) => m.as_slice().to_vec(),
                    other => vec![other],
                };
                for name in names {
                    let template = match &name {
                        Value::Symbol(s) => match self.find_template(s) {
                            Some(template) => template,
                            None => {
                                let message = format!(
                                    "Unable to find deftemplate '{s}' in function '{}'.",
                                    query.kind.clips_name()
                                );
                                self.error(ErrorId::new("PRNTUTIL", 1), message);
                                return Err(self.query_restriction_error());
                            }
                        },
                        _ => return Err(self.query_restriction_error()),
                    };
                    ids.extend(self.facts.ids_of_template(template));
                }
            }
            candidates.push(ids);
        }
        let names: Vec<&str> = query
            .templates
            .iter()
            .map(|t| t.variable.text.as_str())
            .collect();
        let saved: Vec<Option<Value>> = names.iter().map(|n| frame.get(n).cloned()).collect();
        let combinations = candidates
            .iter()
            .try_fold(1usize, |n, c| n.checked_mul(c.len()))
            .unwrap_or(usize::MAX);
        let mut scoped = false;
        if combinations >= MEMBER_SLOTS_FROM {
            let mut scope = MemberSlots::of(query, &names);
            if !scope.refs.is_empty() {
                scope.facts = vec![FactId(0); names.len()];
                self.query_scopes.push(scope);
                scoped = true;
            }
        }
        self.queries_running += 1;
        let result = self.query_combinations(query, &names, &candidates, frame, scoped);
        self.queries_running -= 1;
        if scoped {
            self.query_scopes.pop();
        }
        for (name, old) in names.iter().zip(saved) {
            match old {
                Some(v) => frame.set(name, v),
                None => frame.unset(name),
            }
        }
        result
    }

    /// The syntax error for a fact-set query restriction that names no template.
    fn query_restriction_error(&mut self) -> Unwind {
        let diag = clipsx_lang::Diagnostic::syntax(
            "fact-set query class restrictions",
            clipsx_lang::Span::default(),
        );
        self.report(&diag);
        Unwind::Error
    }

    fn query_combinations(
        &mut self,
        query: &Query,
        names: &[&str],
        candidates: &[Vec<FactId>],
        frame: &mut Frame,
        scoped: bool,
    ) -> Eval {
        let mut found: Vec<Vec<FactId>> = Vec::new();
        let mut last = Value::boolean(false);
        let mut choice = vec![0usize; candidates.len()];
        if candidates.iter().any(|c| c.is_empty()) {
            return Ok(query_result(query.kind, &found, last));
        }
        // One buffer for every combination tried; only the ones kept are copied.
        let mut combination: Vec<FactId> = Vec::with_capacity(candidates.len());
        // Where each member is bound in the frame, found once (see `Frame::set_hinted`).
        let mut hints = vec![usize::MAX; names.len()];
        'combinations: loop {
            combination.clear();
            combination.extend(choice.iter().zip(candidates).map(|(&i, c)| c[i]));
            if combination.iter().all(|id| self.facts.get(*id).is_some()) {
                for ((name, id), hint) in names.iter().zip(&combination).zip(&mut hints) {
                    frame.set_hinted(hint, name, Value::Fact(*id));
                }
                if scoped {
                    self.track_combination(&combination);
                }
                if self.eval(&query.query, frame)?.is_true() {
                    match query.kind {
                        QueryKind::AnyFact | QueryKind::FindFact => {
                            found.push(combination.clone());
                            break 'combinations;
                        }
                        QueryKind::DoForFact => {
                            last = self.eval_actions(&query.actions, frame)?;
                            break 'combinations;
                        }
                        QueryKind::DoForAllFacts => {
                            match self.eval_actions(&query.actions, frame) {
                                Ok(v) => last = v,
                                Err(Unwind::Break) => break 'combinations,
                                Err(e) => return Err(e),
                            }
                        }
                        _ => found.push(combination.clone()),
                    }
                }
            }
            // The next combination: the last variable varies fastest.
            let mut k = choice.len();
            loop {
                if k == 0 {
                    break 'combinations;
                }
                k -= 1;
                choice[k] += 1;
                if choice[k] < candidates[k].len() {
                    break;
                }
                choice[k] = 0;
            }
        }
        if query.kind == QueryKind::DelayedDoForAllFacts {
            for combination in &found {
                // A set one of whose facts an earlier action retracted is passed over.
                if combination.iter().any(|id| self.facts.get(*id).is_none()) {
                    continue;
                }
                for (name, id) in names.iter().zip(combination) {
                    frame.set(name, Value::Fact(*id));
                }
                if scoped {
                    self.track_combination(combination);
                }
                match self.eval_actions(&query.actions, frame) {
                    Ok(v) => last = v,
                    Err(Unwind::Break) => break,
                    Err(e) => return Err(e),
                }
            }
        }
        Ok(query_result(query.kind, &found, last))
    }
}

/// What a query function returns once its combinations have been tried.
fn query_result(kind: QueryKind, found: &[Vec<FactId>], last: Value) -> Value {
    let facts = |sets: &[Vec<FactId>]| {
        Value::Multifield(Multifield::new(
            sets.iter().flatten().map(|id| Value::Fact(*id)).collect(),
        ))
    };
    match kind {
        QueryKind::AnyFact | QueryKind::AnyInstance => Value::boolean(!found.is_empty()),
        QueryKind::FindFact
        | QueryKind::FindAllFacts
        | QueryKind::FindInstance
        | QueryKind::FindAllInstances => facts(found),
        _ => last,
    }
}

impl Environment {
    /// The combination the innermost query's [`MemberSlots`] read from.
    fn track_combination(&mut self, combination: &[FactId]) {
        if let Some(scope) = self.query_scopes.last_mut() {
            // Only what changed (mostly the last member's fact): a plain copy loop would be
            // turned into a call of memcpy, which costs more than this slice's one or two
            // entries.
            for (tracked, id) in scope.facts.iter_mut().zip(combination) {
                if *tracked != *id {
                    *tracked = *id;
                }
            }
        }
    }

    /// The value of `?member:slot` reference `expr` (named `name`) when the innermost
    /// running query listed it and its member's fact is there with that slot; `None` sends
    /// the caller to the lookup by name (which also reports what is wrong).
    pub(crate) fn listed_member_slot(&mut self, expr: &Expr, name: &str) -> Option<Value> {
        let scope = self.query_scopes.last_mut()?;
        let i = scope.position(expr)?;
        let r = &mut scope.refs[i];
        let fact = self.facts.get(scope.facts[r.member])?;
        // A template keeps its id and its slots while it has facts; only `(clear)` hands its
        // id out again, and it makes the scopes forget what they resolved.
        let index = match r.resolved {
            Some((template, index)) if template == fact.template => index,
            _ => {
                let index = self
                    .templates
                    .get(fact.template)
                    .slot_index(name.get(r.slot_from..)?)?;
                r.resolved = Some((fact.template, index));
                index
            }
        };
        fact.fields.get(index).cloned()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clipsx_lang::ast::ConstructKind;

    /// The query of the first expression of deffunction `q`'s body in `source`.
    fn first_query(source: &str) -> Query {
        let file = clipsx_lang::SourceFile::new("test.clp", source);
        let (constructs, diags) = clipsx_lang::parse_file(&file);
        assert!(diags.is_empty(), "{diags:?}");
        let ConstructKind::Deffunction(d) = &constructs[0].kind else {
            panic!("a deffunction");
        };
        let ExprKind::Query(q) = &d.body[0].kind else {
            panic!("a query");
        };
        (**q).clone()
    }

    /// The listed references, as (member, slot name), in the order the query's test and
    /// actions hold them.
    fn listed(query: &Query, names: &[&str]) -> Vec<(usize, String)> {
        let slots = MemberSlots::of(query, names);
        let mut out = Vec::new();
        for e in std::iter::once(&query.query).chain(&query.actions) {
            clipsx_lang::parser::visit(e, &mut |e| {
                if let (Some(i), ExprKind::Variable(name)) = (slots.position(e), &e.kind) {
                    let r = &slots.refs[i];
                    out.push((r.member, name[r.slot_from..].to_string()));
                }
            });
        }
        assert_eq!(
            out.len(),
            slots.refs.len(),
            "every listed reference is in the query"
        );
        out
    }

    #[test]
    fn members_slots_are_listed_in_the_test_and_actions_but_not_in_a_nested_query() {
        let q = first_query(
            "(deffunction q (?x)
               (do-for-all-facts ((?a item) (?b tag)) (and (eq ?a:id ?b:id) (> ?a:weight ?x))
                 (printout t ?b:label ?x crlf)
                 (do-for-all-facts ((?a part)) (eq ?a:id ?b:id) (printout t ?a:weight))))",
        );
        assert_eq!(
            listed(&q, &["a", "b"]),
            vec![
                (0, "id".to_string()),
                (1, "id".to_string()),
                (0, "weight".to_string()),
                (1, "label".to_string()),
            ]
        );
    }

    #[test]
    fn many_references_are_found_by_address_through_the_index() {
        let q = first_query(
            "(deffunction q ()
               (do-for-all-facts ((?a item)) (and (eq ?a:s0 0) (eq ?a:s1 1) (eq ?a:s2 2)
                                                 (eq ?a:s3 3) (eq ?a:s4 4) (eq ?a:s5 5))
                 (printout t ?a:s6 ?a:s7 ?a:s8 ?a:s9 crlf)))",
        );
        assert!(!MemberSlots::of(&q, &["a"]).by_expr.is_empty());
        let slots: Vec<String> = listed(&q, &["a"]).into_iter().map(|(_, s)| s).collect();
        let expected: Vec<String> = (0..10).map(|i| format!("s{i}")).collect();
        assert_eq!(slots, expected);
    }
}
