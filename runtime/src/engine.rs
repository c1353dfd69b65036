//! Rules at run time: defining a rule into the matcher, the agenda, and firing (`run`).

use crate::agenda::{ActivationId, SalienceEvaluation};
use crate::define::DefineFailed;
use crate::env::Environment;
use crate::eval::{Frame, Unwind};
use crate::modules::ModuleId;
use crate::rete::compile::{self, Unsupported};
use crate::rete::{NetId, RuleHead};
use crate::value::Value;
use clipsx_lang::ast::{Defrule, Expr, ExprKind};
use clipsx_lang::diagnostic::{Diagnostic, ErrorId};
use std::sync::Arc;

impl Environment {
    /// Defines (or redefines) a rule: its disjuncts go into the matcher, which matches them
    /// against the facts present.
    pub(crate) fn define_rule(
        &mut self,
        rule: Defrule,
        pretty: String,
    ) -> Result<(), DefineFailed> {
        let name = self.defining_key(&rule.name);
        let lookup = |relation: &str| {
            self.find_template(relation)
                .map(|id| self.templates.get(id))
                .filter(|t| !t.implied)
                .map(|t| t.slots.iter().map(|s| (s.name.clone(), s.multi)).collect())
        };
        let mut plan = match compile::plan(&rule.conditions, &lookup) {
            Ok(p) => p,
            Err(Unsupported(what)) => {
                let diag = Diagnostic::error(
                    Some(ErrorId::CLIPSX_UNSUPPORTED_RULE),
                    format!("Rule '{name}' uses {what}, which the matcher does not support yet."),
                    rule.name.span,
                );
                self.report(&diag);
                return Err(DefineFailed);
            }
        };
        let salience = match &rule.salience {
            None => 0,
            Some(expr) => match self.eval(expr, &mut Frame::new()) {
                Ok(Value::Integer(i)) => i,
                _ => 0,
            },
        };
        // Patterns on relations no deftemplate declares imply ordered templates.
        // Relations are matched by template key.
        for disjunct in &mut plan {
            for step in &mut disjunct.steps {
                if let compile::Step::Pattern(p)
                | compile::Step::Not(p)
                | compile::Step::Exists(p) = step
                {
                    p.alpha.relation = self.template_key(&p.alpha.relation);
                    if self.templates.lookup(&p.alpha.relation).is_none() {
                        self.implied_template(&p.alpha.relation);
                    }
                }
            }
        }
        let salience_expr = rule
            .salience
            .as_ref()
            .filter(|e| !matches!(e.kind, ExprKind::Literal(_)))
            .map(|e| Arc::new(e.clone()));
        self.remove_rule_nets(&name);
        let actions = Arc::new(rule.actions.clone());
        let auto_focus = rule.auto_focus.unwrap_or(false);
        self.rules.define(&name, rule, pretty);
        let head = RuleHead {
            rule: Arc::from(name.as_str()),
            module: self.modules.current,
            salience,
            salience_expr,
            auto_focus,
            actions,
        };
        self.add_rule_nets(head, plan);
        Ok(())
    }

    /// The salience of a new activation of `net`: its expression's value when salience is
    /// evaluated on activation or every cycle, else the value it had when defined.
    pub(crate) fn activation_salience(&mut self, net: NetId) -> i64 {
        let n = &self.matcher.nets[net.index()];
        let fixed = n.salience;
        if self.salience_evaluation == SalienceEvaluation::WhenDefined {
            return fixed;
        }
        let Some(expr) = n.salience_expr.clone() else {
            return fixed;
        };
        match self.eval(&expr, &mut Frame::new()) {
            Ok(Value::Integer(i)) => i,
            _ => fixed,
        }
    }

    /// `(refresh-agenda)`: evaluates the salience of every activation whose rule has a
    /// salience expression, and reorders the agenda.
    pub fn refresh_agenda(&mut self) {
        let dynamic: Vec<(ActivationId, Arc<Expr>)> = self
            .matcher
            .agenda
            .iter()
            .filter_map(|a| {
                let expr = self.matcher.nets[a.net.index()].salience_expr.clone()?;
                Some((a.id, expr))
            })
            .collect();
        if dynamic.is_empty() {
            return;
        }
        let mut values = rustc_hash::FxHashMap::default();
        for (id, expr) in dynamic {
            if let Ok(Value::Integer(i)) = self.eval(&expr, &mut Frame::new()) {
                values.insert(id, i);
            }
        }
        self.matcher.agenda.reorder(|a| values.get(&a.id).copied());
    }

    /// `(run [limit])`: fires the focus module's activations; a module whose agenda is
    /// empty loses the focus, and the run ends when the focus stack is empty, `limit` rules
    /// have fired, or on `(halt)`. Returns how many fired.
    pub fn run(&mut self, limit: Option<i64>) -> i64 {
        self.halted = false;
        self.interrupt_noticed_at = None;
        self.matcher.run_started();
        let mut fired = 0i64;
        if self.modules.focus().is_none() {
            self.focus(ModuleId::MAIN);
        }
        let mut statistics = self
            .watch
            .statistics
            .then(|| crate::statistics::RunStatistics::start(self));
        loop {
            if self.salience_evaluation == SalienceEvaluation::EveryCycle {
                self.refresh_agenda();
            }
            let Some(module) = self.next_focus_with_activations() else {
                break;
            };
            if limit.is_some_and(|l| l >= 0 && fired >= l)
                || self.interrupted()
                || self.firing_limit_reached(fired)
            {
                break;
            }
            let Some(activation) = self.matcher.agenda.pop(module) else {
                break;
            };
            self.modules.current = module;
            fired += 1;
            self.fired(activation.token, activation.id);
            if self.watch.rules {
                let line = format!(
                    "FIRE {fired:>4} {}: {}\n",
                    activation.rule_name(),
                    self.activation_basis_text(&activation)
                );
                self.write("wtrace", &line);
            }
            let mut frame = self.token_frame(activation.token);
            self.tms.current = self.logical_support(activation.net, activation.token);
            let net = &self.matcher.nets[net_index(&activation)];
            if let Some(vars) = &net.vars {
                // The actions know the variables by the names the rule wrote (a planned
                // name left over starts with a space, which no written name can).
                for (user, planned) in vars {
                    frame.rename(planned, user);
                }
            }
            let actions: Arc<Vec<Expr>> = Arc::clone(&net.actions);
            let outer = std::mem::replace(&mut self.in_actions, true);
            self.eval_depth += 1;
            self.unbound_context.push(crate::env::Running::Actions);
            self.halt_warning = None;
            let outcome = self.eval_actions(&actions, &mut frame);
            self.unbound_context.pop();
            self.eval_depth -= 1;
            self.in_actions = outer;
            match outcome {
                // A (halt) in the actions of a watched rule says so, as in CLIPS.
                Ok(_) | Err(Unwind::Break) if self.halted && self.watch.rules => {
                    self.halt_warning = Some(false);
                    self.execution_halted(&format!("defrule '{}'", activation.rule_name()));
                }
                Ok(_) | Err(Unwind::Break) => {}
                // `(return)` in a rule's actions also ends its module's focus.
                Err(Unwind::Return(_)) => {
                    self.pop_focus();
                }
                Err(Unwind::Error) => {
                    self.execution_halted(&format!("defrule '{}'", activation.rule_name()));
                    self.halted = true;
                }
            }
            self.tms.current = None;
            if let Some(statistics) = statistics.as_mut() {
                statistics.sample(self);
            }
            if self.halted || self.exit_code.is_some() {
                break;
            }
        }
        if let Some(statistics) = statistics {
            let report = statistics.finish(fired);
            self.write("stdout", &report);
        }
        // The agenda and the left indexes keep their room while rules fire (waves of
        // activations and tokens come and go); what a wave left unused is given back once
        // the run is over.
        self.matcher.agenda.release_spare();
        self.matcher.runs_ended();
        fired
    }

    /// Pops modules whose agendas are empty off the focus stack; the focus left, if any.
    fn next_focus_with_activations(&mut self) -> Option<ModuleId> {
        loop {
            let module = self.modules.focus()?;
            if self.matcher.agenda.module_has_activations(module) {
                return Some(module);
            }
            self.pop_focus();
        }
    }

    /// The key of the rule a name written in the current module means (rules are not
    /// imported: a bare name is the current module's rule).
    pub fn rule_key(&self, written: &str) -> Option<String> {
        let (module, name) = self.modules.split(written)?;
        let key = self.modules.key(module, name);
        self.rules.get(&key).map(|r| r.name.clone())
    }

    /// `(undefrule name)`: removes the rule and its activations; false if there is none.
    pub fn undefine_rule(&mut self, name: &str) -> bool {
        let Some(key) = self.rule_key(name) else {
            return false;
        };
        self.rules.remove(&key);
        self.remove_rule_nets(&key);
        true
    }

    /// `(refresh name)`: the rule's complete matches that already fired are activated again.
    pub fn refresh_rule(&mut self, name: &str) -> bool {
        let Some(key) = self.rule_key(name) else {
            return false;
        };
        self.reactivate(&key);
        true
    }

    /// `(halt)`: the current `run` stops after this rule.
    pub fn halt(&mut self) {
        self.halted = true;
    }

    /// `(agenda [module])`: `module`'s activations in firing order; every module's, each
    /// under its name, for `None` (`(agenda *)`).
    pub fn print_agenda(&mut self, module: Option<ModuleId>) {
        let mut text = String::new();
        let mut count = 0;
        match module {
            Some(m) => {
                for a in self.matcher.agenda.of_module(m) {
                    text.push_str(&self.activation_line(a));
                    text.push('\n');
                    count += 1;
                }
            }
            None => {
                for (id, m) in self.modules.iter() {
                    text.push_str(&format!("{}:\n", m.name));
                    for a in self.matcher.agenda.of_module(id) {
                        text.push_str(&format!("   {}\n", self.activation_line(a)));
                        count += 1;
                    }
                }
            }
        }
        if count > 0 {
            let plural = if count == 1 { "" } else { "s" };
            text.push_str(&format!("For a total of {count} activation{plural}.\n"));
        }
        self.write("stdout", &text);
    }

    pub fn agenda(&self) -> &crate::agenda::Agenda {
        &self.matcher.agenda
    }

    pub fn agenda_mut(&mut self) -> &mut crate::agenda::Agenda {
        &mut self.matcher.agenda
    }
}

fn net_index(a: &crate::agenda::Activation) -> usize {
    a.net.index()
}
