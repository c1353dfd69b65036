//! One pattern's plan: its field constraints divided between the alpha level (tests of the
//! fact alone, and its own variables) and the join level (equality and other tests against
//! variables of earlier patterns), with the captures each level reads and the names of the
//! variables it binds for later patterns.

use super::*;

/// Variables a pattern can see while it is matched.
struct PatternCx<'b> {
    /// Bound by earlier steps.
    outer: &'b Bound,
    /// Bound by this pattern so far: name and capture.
    local: Vec<(String, usize)>,
    captures: usize,
    joins: Vec<JoinTest>,
}

impl PatternCx<'_> {
    fn local(&self, name: &str) -> Option<usize> {
        self.local.iter().find(|(n, _)| n == name).map(|(_, c)| *c)
    }

    /// True when `expr` uses only variables of this pattern (so the alpha level can test it).
    fn expr_is_local(&self, expr: &Expr) -> bool {
        let mut local = true;
        clipsx_lang::parser::visit(expr, &mut |e| {
            if let ExprKind::Variable(v) | ExprKind::MultiVariable(v) = &e.kind {
                if self.local(v).is_none() {
                    local = false;
                }
            }
        });
        local
    }

    fn field(&mut self, c: &Constraint) -> FieldConstraint {
        let capture = self.captures;
        self.field_at(c, capture)
    }

    /// [`Self::field`], recording the value at `capture`.
    fn field_at(&mut self, c: &Constraint, capture: usize) -> FieldConstraint {
        self.captures = self.captures.max(capture + 1);
        let multi = c
            .alternatives
            .iter()
            .flatten()
            .any(|t| matches!(t.kind, TermKind::MultiVariable(_) | TermKind::MultiWildcard));
        let mut alternatives = c.alternatives.clone();
        let mut require = Vec::new();
        // A leading variable followed by `&` (or alone) binds the whole field; bound before,
        // it is an equality test instead.
        let first = &alternatives[0][0];
        let binding = match (&first.kind, first.negated) {
            (TermKind::Variable(v) | TermKind::MultiVariable(v), false)
                if alternatives.len() == 1 || alternatives[0].len() > 1 =>
            {
                Some(v.clone())
            }
            _ => None,
        };
        if let Some(var) = binding {
            alternatives[0].remove(0);
            if alternatives[0].is_empty() {
                alternatives.remove(0);
            }
            if let Some(earlier) = self.local(&var) {
                require.push(FieldTest::SameAs(earlier, false));
            } else if self.outer.contains(&var) {
                self.joins.push(JoinTest::Equal {
                    capture,
                    var: self.outer.name(&var),
                    negated: false,
                });
            } else {
                self.local.push((var, capture));
            }
        }
        // A conjunction of earlier variables, each maybe negated (`~?x`, `?x&~?y`), is a set
        // of equality tests, compared in place rather than through a frame of the token.
        if let [only] = alternatives.as_slice() {
            let outer_variable = |t: &Term| match &t.kind {
                TermKind::Variable(v) | TermKind::MultiVariable(v) => {
                    self.local(v).is_none() && self.outer.contains(v)
                }
                _ => false,
            };
            if !only.is_empty() && only.iter().all(outer_variable) {
                for t in only {
                    if let TermKind::Variable(v) | TermKind::MultiVariable(v) = &t.kind {
                        self.joins.push(JoinTest::Equal {
                            capture,
                            var: self.outer.name(v),
                            negated: t.negated,
                        });
                    }
                }
                return FieldConstraint {
                    multi,
                    require,
                    alternatives: Vec::new(),
                    capture,
                };
            }
        }
        if alternatives
            .iter()
            .flatten()
            .any(|t| self.term_needs_join(t))
        {
            // The join sees this pattern's captures by their alpha-level names.
            let local = self.planned_locals(local_name);
            let alternatives = alternatives
                .iter()
                .map(|alt| {
                    alt.iter()
                        .map(|t| self.outer.rename_term(t, &local))
                        .collect()
                })
                .collect();
            self.joins.push(JoinTest::Field {
                capture,
                multi,
                alternatives,
            });
            return FieldConstraint {
                multi,
                require,
                alternatives: Vec::new(),
                capture,
            };
        }
        let mut alternatives: Vec<Vec<FieldTest>> = alternatives
            .iter()
            .map(|alt| {
                alt.iter()
                    .map(|t| self.alpha_test(t))
                    .filter(|t| *t != FieldTest::Any)
                    .collect()
            })
            .collect();
        // `?` tests nothing, as a variable that only binds (one pattern node in CLIPS).
        if alternatives.iter().any(|alt| alt.is_empty()) {
            alternatives.clear();
        }
        FieldConstraint {
            multi,
            require,
            alternatives,
            capture,
        }
    }

    fn term_needs_join(&self, t: &Term) -> bool {
        match &t.kind {
            TermKind::Variable(v) | TermKind::MultiVariable(v) => {
                self.local(v).is_none() && self.outer.contains(v)
            }
            TermKind::Predicate(e) | TermKind::ReturnValue(e) => !self.expr_is_local(e),
            _ => false,
        }
    }

    fn alpha_test(&self, t: &Term) -> FieldTest {
        match &t.kind {
            TermKind::Literal(l) => FieldTest::Constant(l.clone(), t.negated),
            TermKind::Wildcard | TermKind::MultiWildcard => FieldTest::Any,
            TermKind::Variable(v) | TermKind::MultiVariable(v) => match self.local(v) {
                Some(c) => FieldTest::SameAs(c, t.negated),
                // A variable neither bound before nor in binding position matches anything.
                None => FieldTest::Any,
            },
            TermKind::Predicate(e) => FieldTest::Predicate(self.alpha_expr(e), t.negated),
            TermKind::ReturnValue(e) => FieldTest::ReturnValue(self.alpha_expr(e), t.negated),
        }
    }

    /// This pattern's variables so far, with the names `planned` gives their captures.
    fn planned_locals(&self, planned: impl Fn(usize) -> String) -> Vec<(String, String)> {
        self.local
            .iter()
            .map(|(n, c)| (n.clone(), planned(*c)))
            .collect()
    }

    /// An alpha-level expression (this pattern's variables only), named as planned.
    fn alpha_expr(&self, e: &Expr) -> Expr {
        self.outer.rename(e, &self.planned_locals(local_name))
    }
}

/// Whether slot constraint `s` only binds a variable (or is `?`): one field, one term, a
/// variable no other slot of the pattern (`others`) names, so that where it is matched
/// makes no difference.
fn binds_only(s: &SlotPattern, others: &[(usize, bool, &SlotPattern)]) -> bool {
    let [c] = s.constraints.as_slice() else {
        return false;
    };
    let [alt] = c.alternatives.as_slice() else {
        return false;
    };
    let [t] = alt.as_slice() else {
        return false;
    };
    if t.negated {
        return false;
    }
    match &t.kind {
        TermKind::Wildcard => true,
        TermKind::Variable(v) => !others.iter().any(|(_, _, b)| {
            b.constraints
                .iter()
                .flat_map(|c| c.alternatives.iter().flatten())
                .any(|t| {
                    let mut named = false;
                    match &t.kind {
                        TermKind::Variable(x) | TermKind::MultiVariable(x) => named = x == v,
                        TermKind::Predicate(e) | TermKind::ReturnValue(e) => {
                            clipsx_lang::parser::visit(e, &mut |x| {
                                if let ExprKind::Variable(x) | ExprKind::MultiVariable(x) = &x.kind
                                {
                                    named |= x == v;
                                }
                            })
                        }
                        _ => {}
                    }
                    named
                })
        }),
        _ => false,
    }
}

/// Plans one pattern; `bound` holds the variables bound by earlier steps and gains this
/// pattern's.
pub(super) fn plan_pattern(
    p: &Pattern,
    step: usize,
    bound: &mut Bound,
    logical: bool,
    slots: &SlotLookup<'_>,
) -> PatternStep {
    let mut cx = PatternCx {
        outer: bound,
        local: Vec::new(),
        captures: 0,
        joins: Vec::new(),
    };
    let mut matches = Vec::new();
    let mut free_from = usize::MAX;
    let template_slots = slots(&p.relation.text);
    if template_slots.is_none() {
        let constraints = p
            .items
            .iter()
            .filter_map(|i| match i {
                PatternItem::Field(c) => Some(cx.field(c)),
                _ => None,
            })
            .collect();
        matches.push(SlotMatch {
            slot: 0,
            multi_slot: true,
            constraints,
        });
    } else {
        let known = template_slots.as_deref().unwrap_or(&[]);
        let written: Vec<(usize, bool, &SlotPattern)> = p
            .items
            .iter()
            .filter_map(|item| match item {
                PatternItem::Slot(s) => {
                    let (slot, multi_slot) = known
                        .iter()
                        .position(|(n, _)| *n == s.name.text)
                        .map_or((0, true), |i| (i, known[i].1));
                    Some((slot, multi_slot, s))
                }
                _ => None,
            })
            .collect();
        // Planned names: the slots that test nothing (a single-field slot that only binds a
        // variable, or is not named at all) come after the tested ones, in slot order, since
        // they make no CLIPS pattern node: `(p (s ?x) (u ?y))`, `(p (u ?b) (s ?a))` and
        // `(p (s ?x))` are one pattern. The slots are still matched in written order.
        let free: Vec<bool> = written
            .iter()
            .enumerate()
            .map(|(k, (_, multi_slot, s))| {
                let others: Vec<_> = written
                    .iter()
                    .enumerate()
                    .filter(|(j, _)| *j != k)
                    .map(|(_, w)| *w)
                    .collect();
                bound.canonical && !multi_slot && binds_only(s, &others)
            })
            .collect();
        // The tested slots as written, numbered from 0, then the free ones in slot order,
        // slot `s` captured at `tested + s` whether or not the pattern names it.
        let order: Vec<usize> = (0..written.len()).filter(|&k| !free[k]).collect();
        let mut first_capture = vec![0; written.len()];
        let mut next = 0;
        for &k in &order {
            first_capture[k] = next;
            next += written[k].2.constraints.len();
        }
        let tested = next;
        let mut frees: Vec<usize> = (0..written.len()).filter(|&k| free[k]).collect();
        frees.sort_by_key(|&k| written[k].0);
        for &k in &frees {
            first_capture[k] = tested + written[k].0;
        }
        let mut planned: Vec<Option<SlotMatch>> = written
            .iter()
            .zip(&first_capture)
            .map(|((slot, multi_slot, s), &first)| {
                let constraints = s
                    .constraints
                    .iter()
                    .enumerate()
                    .map(|(i, c)| cx.field_at(c, first + i))
                    .collect();
                Some(SlotMatch {
                    slot: *slot,
                    multi_slot: *multi_slot,
                    constraints,
                })
            })
            .collect();
        if bound.canonical {
            cx.captures = tested + known.len();
            free_from = tested;
        }
        // A free slot tests nothing, and a match reads its value from the fact: it has no
        // place among the slots matched.
        matches.extend(order.iter().filter_map(|&k| planned[k].take()));
    }
    let PatternCx {
        local,
        captures,
        joins,
        ..
    } = cx;
    for (name, c) in &local {
        bound.insert(name, field_name(step, *c));
    }
    if let Some(b) = &p.binding {
        bound.insert(&b.text, address_name(step));
    }
    // Planned names: only the variables the pattern binds are named (two patterns that
    // name different fields are still one join: see `PatternStep::same_join`).
    let (locals, binds, address) = if bound.canonical {
        let named = |name: &dyn Fn(usize) -> String| -> Vec<(VarName, usize)> {
            local
                .iter()
                .map(|(_, c)| (VarName::from(name(*c).as_str()), *c))
                .collect()
        };
        (
            named(&local_name),
            named(&|c| field_name(step, c)),
            p.binding
                .as_ref()
                .map(|_| VarName::from(address_name(step).as_str())),
        )
    } else {
        (
            shared_names(&local),
            shared_names(&local),
            p.binding.as_ref().map(|b| VarName::from(b.text.as_str())),
        )
    };
    PatternStep {
        alpha: AlphaPattern {
            relation: p.relation.text.clone(),
            slots: matches,
            captures,
            locals,
            free_from: free_from.min(captures),
        },
        joins,
        address,
        binds,
        logical,
        secondary: Vec::new(),
    }
}

fn shared_names(names: &[(String, usize)]) -> Vec<(VarName, usize)> {
    names
        .iter()
        .map(|(n, c)| (VarName::from(n.as_str()), *c))
        .collect()
}
