//! The observation vector and the action mask, read from the current facts.

use crate::facts::{fields, number, TemplateView};
use crate::spaces::{NumericSource, Spaces};
use clipsx_runtime::{Environment, Value};

/// The templates the observation and the mask read, looked up once per episode.
pub struct Observer {
    domain_fact: Option<TemplateView>,
    goal: Option<TemplateView>,
    numeric: Vec<Option<TemplateView>>,
    key: String,
}

const G_ID: usize = 0;
const G_CLASS: usize = 1;
const G_MODE: usize = 2;
const G_EXEC: usize = 3;
const G_PARENT: usize = 4;
const G_PARAMS: usize = 5;
const G_PRIORITY: usize = 6;

/// What a decision sees: the features, which actions are legal, and the goal each legal
/// action stands for.
#[derive(Clone, Debug, Default)]
pub struct Decision {
    pub obs: Vec<f32>,
    pub mask: Vec<bool>,
    /// For each action, the id of the goal it selects (the first asserted of its goals).
    pub goal: Vec<Option<Value>>,
    /// The legal action whose goal has the highest `priority` (the first asserted among
    /// equals): what the library's priority selector (`goal-select-priority`) would
    /// choose among these goals. The trainer's imitation phase learns from it.
    pub highest_priority: Option<usize>,
}

impl Decision {
    pub fn legal(&self) -> usize {
        self.mask.iter().filter(|m| **m).count()
    }
}

impl Observer {
    pub fn new(env: &Environment, spaces: &Spaces) -> Observer {
        Observer {
            domain_fact: TemplateView::new(env, "domain-fact", &["name", "param-values"]),
            goal: TemplateView::new(
                env,
                "goal",
                &[
                    "id",
                    "class",
                    "mode",
                    "is-executable",
                    "parent",
                    "params",
                    "priority",
                ],
            ),
            numeric: spaces
                .numeric
                .iter()
                .map(|n| match &n.source {
                    NumericSource::Slot {
                        template,
                        slot,
                        key,
                    } => match key {
                        None => TemplateView::new(env, template, &[slot.as_str()]),
                        Some((k, _)) => TemplateView::new(env, template, &[slot.as_str(), k]),
                    },
                    NumericSource::Global(_) => None,
                })
                .collect(),
            key: String::new(),
        }
    }

    /// Fills `d` for the current facts. `candidates`, when given, further limits the legal
    /// goals to those ids.
    pub fn observe(
        &mut self,
        env: &Environment,
        spaces: &Spaces,
        candidates: Option<&[Value]>,
        d: &mut Decision,
    ) {
        d.obs.clear();
        d.obs.resize(spaces.obs_dim(), 0.0);
        d.mask.clear();
        d.mask.resize(spaces.n_actions(), false);
        d.goal.clear();
        d.goal.resize(spaces.n_actions(), None);
        d.highest_priority = None;
        let mut best_priority = f64::NEG_INFINITY;
        for (k, n) in spaces.numeric.iter().enumerate() {
            let value = match &n.source {
                NumericSource::Global(g) => env.global(g).and_then(number),
                NumericSource::Slot { key, .. } => self.numeric[k]
                    .as_ref()
                    .and_then(|v| {
                        let mut facts = v.facts(env);
                        match key {
                            None => facts.next(),
                            Some((_, want)) => facts.find(|f| same_text(v.get(f, 1), want)),
                        }
                        .map(|f| v.get(f, 0))
                    })
                    .and_then(number),
            };
            let x = value.map_or(0.0, |x| ((x - n.min) / (n.max - n.min)).clamp(0.0, 1.0));
            d.obs[spaces.n_predicate + k] = x as f32;
        }
        let key = &mut self.key;
        if let Some(v) = &self.domain_fact {
            for f in v.facts(env) {
                key.clear();
                key.push_str(v.get(f, 0).lexeme().unwrap_or(""));
                key.push('(');
                for (i, x) in fields(v.get(f, 1)).iter().enumerate() {
                    if i > 0 {
                        key.push('#');
                    }
                    push_text(key, x);
                }
                key.push(')');
                if let Some(i) = spaces.feature(key) {
                    d.obs[i] = 1.0;
                }
            }
        }
        let Some(v) = &self.goal else { return };
        for f in v.facts(env) {
            if v.get(f, G_MODE).lexeme() != Some("FORMULATED")
                || v.get(f, G_EXEC).lexeme() != Some("TRUE")
            {
                continue;
            }
            let id = v.get(f, G_ID);
            // The candidates the caller gives (the library's: root goals and sub-goals of
            // dispatched central trees) decide which goals may be chosen; without them,
            // the executable root goals.
            match candidates {
                Some(c) => {
                    if !c.iter().any(|x| x.same(id)) {
                        continue;
                    }
                }
                None => {
                    if v.get(f, G_PARENT).lexeme() != Some("nil") {
                        continue;
                    }
                }
            }
            let Some(class) = spaces.class(v.get(f, G_CLASS).lexeme().unwrap_or("")) else {
                continue;
            };
            let params = fields(v.get(f, G_PARAMS));
            key.clear();
            key.push_str(&class.class);
            let mut complete = true;
            for p in &class.params {
                let value = params
                    .chunks(2)
                    .find(|kv| kv.len() == 2 && kv[0].lexeme() == Some(p.as_str()))
                    .map(|kv| &kv[1]);
                let Some(value) = value else {
                    complete = false;
                    break;
                };
                key.push('#');
                key.push_str(p);
                key.push('#');
                push_text(key, value);
            }
            if !complete {
                continue;
            }
            if let Some(a) = spaces.action(key) {
                if !d.mask[a] {
                    d.mask[a] = true;
                    d.goal[a] = Some(id.clone());
                    let priority = number(v.get(f, G_PRIORITY)).unwrap_or(0.0);
                    if d.highest_priority.is_none() || priority > best_priority {
                        d.highest_priority = Some(a);
                        best_priority = priority;
                    }
                }
            }
        }
    }
}

/// Whether `v` prints as `want` (a symbol or string compared without allocating).
fn same_text(v: &Value, want: &str) -> bool {
    match v.lexeme() {
        Some(s) => s == want,
        None => v.display().to_string() == want,
    }
}

fn push_text(key: &mut String, v: &Value) {
    use std::fmt::Write;
    match v.lexeme() {
        Some(s) => key.push_str(s),
        None => {
            let _ = write!(key, "{}", v.display());
        }
    }
}
