//! The fact-set query functions (`any-factp`, `find-fact`, `find-all-facts`, `do-for-fact`,
//! `do-for-all-facts`, `delayed-do-for-all-facts`): their template restrictions, evaluated
//! when the query runs, and the combinations of facts tried against the query.

use crate::env::Environment;
use crate::eval::{Eval, Frame, Unwind};
use crate::facts::FactId;
use crate::value::{Multifield, Value};
use clipsx_lang::ast::*;
use clipsx_lang::diagnostic::ErrorId;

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
        let result = self.query_combinations(query, &names, &candidates, frame);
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
    ) -> Eval {
        let mut found: Vec<Vec<FactId>> = Vec::new();
        let mut last = Value::boolean(false);
        let mut choice = vec![0usize; candidates.len()];
        if candidates.iter().any(|c| c.is_empty()) {
            return Ok(query_result(query.kind, &found, last));
        }
        // One buffer for every combination tried; only the ones kept are copied.
        let mut combination: Vec<FactId> = Vec::with_capacity(candidates.len());
        'combinations: loop {
            combination.clear();
            combination.extend(choice.iter().zip(candidates).map(|(&i, c)| c[i]));
            if combination.iter().all(|id| self.facts.get(*id).is_some()) {
                for (name, id) in names.iter().zip(&combination) {
                    frame.set(name, Value::Fact(*id));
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
