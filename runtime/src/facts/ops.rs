//! Fact-base operations of an environment: defining templates, assert, retract, modify,
//! duplicate, `(facts)`, `reset` and `clear`, with CLIPS's watch traces and messages.

use super::template::{constraints_of, derived_default};
use super::{FactId, Modified, Slot, SlotDefault, Template, TemplateId};
use crate::define::DefineFailed;
use crate::env::Environment;
use crate::eval::{Eval, Frame, Unwind};
use crate::modules::{ModuleId, Portable};
use crate::value::{Multifield, Value};
use clipsx_lang::ast::{Call, DefaultValue, Deftemplate, Expr, ExprKind, SlotAttributeKind};
use clipsx_lang::diagnostic::{Diagnostic, ErrorId};
use smallvec::SmallVec;
use std::sync::Arc;

impl Environment {
    /// Defines (or redefines) a deftemplate, evaluating its static defaults.
    pub(crate) fn define_template(
        &mut self,
        def: Deftemplate,
        pretty: String,
    ) -> Result<(), DefineFailed> {
        let name = def.name.name.clone();
        let key = self.defining_key(&def.name);
        let module = self.modules.current;
        if let Some(id) = self.templates.lookup(&key) {
            if self.facts.iter().any(|f| f.template == id) {
                let diag = Diagnostic::error(
                    Some(ErrorId::new("CSTRCPSR", 4)),
                    format!("Cannot redefine deftemplate '{name}' while it is in use."),
                    def.name.span,
                );
                self.report(&diag);
                return Err(DefineFailed);
            }
        }
        let mut slots = Vec::with_capacity(def.slots.len());
        for s in &def.slots {
            let constraints = constraints_of(&s.attributes);
            let mut default = SlotDefault::Value(derived_default(s.multi, &constraints));
            for a in &s.attributes {
                match &a.kind {
                    SlotAttributeKind::Default(DefaultValue::None) => {
                        default = SlotDefault::Required
                    }
                    SlotAttributeKind::Default(DefaultValue::Exprs(exprs)) => {
                        // Evaluated once, when the slot was read (as CLIPS does).
                        let values = match self.take_read_default(exprs) {
                            Some(values) => values,
                            None => self
                                .eval_args(exprs, &mut Frame::new())
                                .map_err(|_| DefineFailed)?,
                        };
                        default = SlotDefault::Value(slot_value(s.multi, values));
                    }
                    SlotAttributeKind::DefaultDynamic(exprs) => {
                        default = SlotDefault::Dynamic(exprs.clone())
                    }
                    _ => {}
                }
            }
            slots.push(Slot {
                name: s.name.text.clone(),
                multi: s.multi,
                default,
                constraints,
            });
        }
        self.templates.define(Template {
            id: TemplateId(0),
            name,
            module,
            key,
            implied: false,
            slots,
            def: Some(Arc::new(def)),
            pretty,
        });
        Ok(())
    }

    /// Asserts a fact; an identical fact already present is returned instead, unless fact
    /// duplication is on (it is off by default).
    pub fn assert_fact(&mut self, template: TemplateId, fields: Vec<Value>) -> FactId {
        let existing = match self.settings.fact_duplication {
            true => None,
            false => self.facts.find(template, &fields),
        };
        if let Some(existing) = existing {
            self.tms_asserted(existing, false);
            return existing;
        }
        let fact = self.facts.insert(template, fields);
        if self.watch.facts {
            let line = format!("==> {}\n", fact.listing(self.templates.get(template), None));
            self.write("wtrace", &line);
        }
        self.tms_asserted(fact.id, true);
        self.match_assert(&fact);
        self.tms_flush();
        fact.id
    }

    /// Retracts a fact; false if there is none with that index.
    pub fn retract_fact(&mut self, id: FactId) -> bool {
        self.retract_showing(id, None)
    }

    /// [`Environment::retract_fact`], whose `watch facts` line shows only the slots `only`
    /// (a modify that became a retraction shows the slots it changed).
    fn retract_showing(&mut self, id: FactId, only: Option<&[usize]>) -> bool {
        let Some(fact) = self.facts.remove(id) else {
            return false;
        };
        if self.watch.facts {
            let line = format!(
                "<== {}\n",
                fact.listing(self.templates.get(fact.template), only)
            );
            self.write("wtrace", &line);
        }
        self.tms_retracted(id);
        self.match_retract(id);
        self.tms_flush();
        true
    }

    /// Changes slots of a fact in place (CLIPS 6.4: same index, new time tag; nothing happens
    /// when no value changes). `None` if the fact does not exist.
    pub fn modify_fact(&mut self, id: FactId, updates: &[(usize, Value)]) -> Option<FactId> {
        let fact = Arc::clone(self.facts.get(id)?);
        let mut fields = fact.fields.clone();
        for (slot, value) in updates {
            fields[*slot] = value.clone();
        }
        // Without fact duplication, a change that makes the fact equal to another one
        // retracts it and answers the other, as CLIPS's retract-and-assert does.
        let changed: Vec<usize> = (0..fields.len())
            .filter(|&i| !fields[i].same(&fact.fields[i]))
            .collect();
        if !changed.is_empty() && !self.settings.fact_duplication {
            if let Some(existing) = self.facts.find(fact.template, &fields) {
                self.retract_showing(id, Some(&changed));
                return Some(existing);
            }
        }
        if let Modified::Changed { old, slots } = self.facts.modify(id, fields)? {
            let template = old.template;
            if self.watch.facts {
                let line = format!(
                    "<== {}\n",
                    old.listing(self.templates.get(template), Some(&slots))
                );
                self.write("wtrace", &line);
            }
            self.match_retract(id);
            // CLIPS's modify is a retract and an assert: from a rule with logical CEs, the
            // changed fact's support is the rule's partial match alone, and when retracting
            // the fact took that match away (the fact was in the logical CEs), it asserts
            // nothing.
            if let Some(support) = self.tms.current {
                self.tms_retracted(id);
                if !self.matcher.holds(support) {
                    self.facts.remove(id);
                    self.tms_flush();
                    return None;
                }
                self.tms_asserted(id, true);
            }
            let new = Arc::clone(self.facts.get(id).expect("just modified"));
            if self.watch.facts {
                let line = format!(
                    "==> {}\n",
                    new.listing(self.templates.get(template), Some(&slots))
                );
                self.write("wtrace", &line);
            }
            self.match_assert(&new);
            self.tms_flush();
        }
        Some(id)
    }

    /// A copy of a fact with some slots changed, asserted as a new fact.
    pub fn duplicate_fact(&mut self, id: FactId, updates: &[(usize, Value)]) -> Option<FactId> {
        let fact = Arc::clone(self.facts.get(id)?);
        let mut fields = fact.fields.clone();
        for (slot, value) in updates {
            fields[*slot] = value.clone();
        }
        Some(self.assert_fact(fact.template, fields))
    }

    /// `(facts [module] [start [end [max]]])`: the facts `module` sees (its own templates'
    /// and the imported ones'), every fact for `None` (`*`).
    pub fn print_facts(
        &mut self,
        module: Option<ModuleId>,
        start: Option<i64>,
        end: Option<i64>,
        max: Option<i64>,
    ) {
        let mut text = String::new();
        let mut count = 0usize;
        let visible = module.map(|m| self.templates_visible_from(m));
        for fact in self.facts.iter() {
            if visible
                .as_ref()
                .is_some_and(|v| !v.contains(&fact.template))
            {
                continue;
            }
            let index = fact.id.0 as i64;
            if start.is_some_and(|s| index < s) || end.is_some_and(|e| index > e) {
                continue;
            }
            if max.is_some_and(|m| count as i64 >= m) {
                break;
            }
            text.push_str(&fact.listing(self.templates.get(fact.template), None));
            text.push('\n');
            count += 1;
        }
        // CLIPS prints nothing at all when no fact is listed.
        if count > 0 {
            let plural = if count == 1 { "" } else { "s" };
            text.push_str(&format!("For a total of {count} fact{plural}.\n"));
        }
        self.write("stdout", &text);
    }

    /// The templates whose facts `module` sees.
    fn templates_visible_from(&mut self, module: ModuleId) -> Vec<TemplateId> {
        let current = std::mem::replace(&mut self.modules.current, module);
        let exists = |k: &str| self.templates.lookup(k).is_some();
        let visible = self
            .templates
            .all()
            .filter(|t| {
                self.modules
                    .is_visible(Portable::Deftemplate, &t.key, &exists)
            })
            .map(|t| t.id)
            .collect();
        self.modules.current = current;
        visible
    }

    /// `(reset)`: every fact retracted, globals back to their initial values (unless
    /// `set-reset-globals` is off), the deffacts
    /// asserted again in definition order; fact indices start at 1 again.
    pub fn reset(&mut self) {
        // A (reset) evaluated during the reset (in a deffacts or global expression) does
        // nothing, as in CLIPS, instead of starting over without end.
        if self.resetting {
            return;
        }
        self.resets += 1;
        self.resetting = true;
        self.reset_now();
        self.resetting = false;
    }

    fn reset_now(&mut self) {
        self.restart_focus();
        self.unprime_roots();
        self.retract_all_facts();
        self.facts.clear();
        if self.settings.reset_globals {
            self.reset_globals();
        }
        self.rematch_roots();
        // Module by module (in definition order of the modules), then in definition order.
        let mut deffacts: Vec<_> = self
            .deffacts
            .iter()
            .map(|d| (self.modules.module_of_key(&d.name), Arc::clone(&d.def)))
            .collect();
        deffacts.sort_by_key(|(module, _)| *module);
        for (module, d) in deffacts {
            // Relations are resolved in the deffacts' module.
            self.modules.current = module;
            for fact in &d.facts {
                if let Ok((template, fields)) = self.eval_fact_form(fact, &mut Frame::new()) {
                    self.assert_fact(template, fields);
                }
            }
        }
        self.modules.current = crate::modules::ModuleId::MAIN;
    }

    fn reset_globals(&mut self) {
        let initial: Vec<(String, Expr)> = self
            .globals
            .iter()
            .map(|g| (g.name.clone(), g.initial.clone()))
            .collect();
        for (name, expr) in initial {
            if let Ok(v) = self.eval(&expr, &mut Frame::new()) {
                self.set_global(&name, v);
            }
        }
    }

    /// Retracts every fact, oldest first.
    fn retract_all_facts(&mut self) {
        let ids: Vec<FactId> = self.facts.iter().map(|f| f.id).collect();
        for id in ids {
            self.retract_fact(id);
        }
    }

    /// What a `(clear)` that refuses leaves done, as CLIPS's does (measured with clips-ref,
    /// `tests/programs/clips/facts/clear-in-use.clp`): while a rule fires, whatever its
    /// actions call, the facts are cleared first (every fact retracted, without traces, and
    /// the fact index restarted) and the constructs stay; a deffunction, method or query run
    /// from the top level leaves everything as it was.
    pub fn clear_refused(&mut self) {
        if !self.in_actions {
            return;
        }
        let watch = self.watch;
        self.watch.facts = false;
        self.watch.activations = false;
        self.retract_all_facts();
        self.watch = watch;
        self.facts.restart_index();
    }

    /// `(clear)`: every construct, fact and global removed.
    pub fn clear(&mut self) {
        self.tms.clear();
        self.facts.clear();
        // The conflict-resolution strategy is a setting, not content: it survives (clear).
        let strategy = self.matcher.agenda.strategy();
        self.matcher = crate::rete::Matcher::default();
        self.matcher.agenda.set_strategy(strategy, |_| Vec::new());
        self.templates.clear();
        for scope in &mut self.query_scopes {
            scope.forget_resolved();
        }
        self.rules.clear();
        self.deffacts.clear();
        self.deffunctions.clear();
        self.globals.clear();
        self.generics.clear();
        self.methods.clear();
        self.modules.clear();
        // Given back whole: (clear) returns memory to where it started (mem-used).
        self.loaded_sources = Vec::new();
        // CLIPS ends a clear with a reset of the new MAIN's focus, traced.
        self.restart_focus();
    }

    /// Evaluates a fact written in call shape (`(relation field*)` or `(template (slot v*)*)`)
    /// to its template and field values.
    pub fn eval_fact_form(
        &mut self,
        form: &Expr,
        frame: &mut Frame,
    ) -> Eval<(TemplateId, Vec<Value>)> {
        self.fact_form(form, frame, None)
    }

    /// The fact `assert` makes of a form, even when one of its fields fails (the flag says
    /// so), as CLIPS does: a failing single-field slot holds the failed call's value (FALSE
    /// for an unbound variable), a failing multifield slot or ordered fact is left empty.
    pub fn eval_fact_form_for_assert(
        &mut self,
        form: &Expr,
        frame: &mut Frame,
    ) -> Eval<(TemplateId, Vec<Value>, bool)> {
        let mut failed = false;
        let (template, fields) = self.fact_form(form, frame, Some(&mut failed))?;
        Ok((template, fields, failed))
    }

    fn fact_form(
        &mut self,
        form: &Expr,
        frame: &mut Frame,
        mut failed: Option<&mut bool>,
    ) -> Eval<(TemplateId, Vec<Value>)> {
        let ExprKind::Call(call) = &form.kind else {
            return Err(self.error(
                ErrorId::CLIPSX_FACT_FORM,
                "A fact must be written as (relation ...).",
            ));
        };
        let relation = self.template_key_of(&call.name.text);
        match self.templates.lookup(&relation) {
            Some(id) if !self.templates.get(id).implied => {
                let fields = self.template_fields(id, call, frame, failed)?;
                Ok((id, fields))
            }
            _ => {
                let values = match (self.eval_args(&call.args, frame), failed.as_deref_mut()) {
                    (Err(Unwind::Error), Some(flag)) => {
                        *flag = true;
                        Vec::new()
                    }
                    (result, _) => result?,
                };
                let fields = flatten(values);
                let id = self.implied_template(&relation);
                Ok((id, vec![Value::Multifield(Multifield::new(fields))]))
            }
        }
    }

    /// The slot values of a template fact: the given ones, the defaults for the rest.
    fn template_fields(
        &mut self,
        id: TemplateId,
        call: &Call,
        frame: &mut Frame,
        mut failed: Option<&mut bool>,
    ) -> Eval<Vec<Value>> {
        let slot_count = self.templates.get(id).slots.len();
        // On the stack for templates of up to 24 slots (most): a fact form allocates only
        // its fields.
        let mut fields: SmallVec<[Option<Value>; 24]> = smallvec::smallvec![None; slot_count];
        for arg in &call.args {
            let ExprKind::Call(slot) = &arg.kind else {
                continue;
            };
            let template = self.templates.get(id);
            let Some(index) = template.slot_index(&slot.name.text) else {
                let message = format!(
                    "Invalid slot '{}' not defined in corresponding deftemplate '{}'.",
                    slot.name.text, template.name
                );
                let diag =
                    Diagnostic::error(Some(ErrorId::new("TMPLTDEF", 1)), message, slot.name.span);
                self.report(&diag);
                return Err(Unwind::Error);
            };
            let multi = template.slots[index].multi;
            // Once a field has failed, CLIPS leaves every multifield slot empty (and does
            // not evaluate the later ones).
            if multi && failed.as_deref().copied().unwrap_or(false) {
                continue;
            }
            // A single-field slot given one expression (the usual case) takes its value
            // as it is: no argument vector.
            if let (false, [only]) = (multi, slot.args.as_slice()) {
                if !matches!(&only.kind, ExprKind::Call(c) if c.is_expansion()) {
                    let value = match (self.eval(only, frame), failed.as_deref_mut()) {
                        (Err(Unwind::Error), Some(flag)) => {
                            *flag = true;
                            self.error_value.take().unwrap_or(Value::boolean(false))
                        }
                        (result, _) => self.single_slot_value(id, index, result?)?,
                    };
                    fields[index] = Some(value);
                    continue;
                }
            }
            let values = match (self.eval_args(&slot.args, frame), failed.as_deref_mut()) {
                (Err(Unwind::Error), Some(flag)) => {
                    *flag = true;
                    fields[index] = Some(if multi {
                        Value::Multifield(Multifield::new(Vec::new()))
                    } else {
                        self.error_value.take().unwrap_or(Value::boolean(false))
                    });
                    continue;
                }
                (result, _) => result?,
            };
            fields[index] = Some(self.slot_value_for(id, index, multi, values)?);
        }
        let mut out = Vec::with_capacity(slot_count);
        let failed = failed.as_deref().copied().unwrap_or(false);
        for (i, given) in fields.into_iter().enumerate() {
            let value = match given {
                _ if failed && self.templates.get(id).slots[i].multi => {
                    Value::Multifield(Multifield::new(Vec::new()))
                }
                Some(v) => v,
                None => self.slot_default(id, i, frame)?,
            };
            out.push(value);
        }
        Ok(out)
    }

    /// A slot's value from its evaluated expressions; a single-field slot takes exactly one.
    pub fn slot_value_for(
        &mut self,
        id: TemplateId,
        index: usize,
        multi: bool,
        values: Vec<Value>,
    ) -> Eval<Value> {
        if multi {
            return Ok(Value::Multifield(Multifield::new(flatten(values))));
        }
        match <[Value; 1]>::try_from(values) {
            Ok([value]) => self.single_slot_value(id, index, value),
            Err(_) => Err(self.multifield_in_single_slot(id, index)),
        }
    }

    /// The value of single-field slot `index` given one value: a multifield is CLIPS's
    /// `[TMPLTFUN1]`.
    fn single_slot_value(&mut self, id: TemplateId, index: usize, value: Value) -> Eval<Value> {
        match value {
            Value::Multifield(_) => Err(self.multifield_in_single_slot(id, index)),
            value => Ok(value),
        }
    }

    fn multifield_in_single_slot(&mut self, id: TemplateId, index: usize) -> Unwind {
        let template = self.templates.get(id);
        let message = format!(
            "Attempted to assert a multifield value into the single field slot '{}' of deftemplate '{}'.",
            template.slots[index].name, template.name
        );
        self.error(ErrorId::new("TMPLTFUN", 1), message)
    }

    fn slot_default(&mut self, id: TemplateId, index: usize, frame: &mut Frame) -> Eval<Value> {
        let slot = &self.templates.get(id).slots[index];
        let multi = slot.multi;
        match slot.default.clone() {
            SlotDefault::Value(v) => Ok(v),
            SlotDefault::Dynamic(exprs) => {
                let values = self.eval_args(&exprs, frame)?;
                Ok(slot_value(multi, values))
            }
            SlotDefault::Required => {
                let name = slot.name.clone();
                Err(self.error(
                    ErrorId::new("TMPLTRHS", 1),
                    format!(
                        "Slot '{name}' requires a value because of its (default ?NONE) attribute."
                    ),
                ))
            }
        }
    }
}

/// Multifield values spliced into a flat list of fields.
fn flatten(values: Vec<Value>) -> Vec<Value> {
    let mut out = Vec::with_capacity(values.len());
    for v in values {
        match v {
            Value::Multifield(m) => out.extend(m.as_slice().iter().cloned()),
            Value::Void => {}
            other => out.push(other),
        }
    }
    out
}

/// The value a slot holds for these evaluated expressions.
fn slot_value(multi: bool, values: Vec<Value>) -> Value {
    if multi {
        Value::Multifield(Multifield::new(flatten(values)))
    } else {
        values
            .into_iter()
            .next()
            .unwrap_or_else(|| Value::symbol("nil"))
    }
}
