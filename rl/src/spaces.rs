//! The observation and action spaces of a domain, generated from its facts (the
//! goal-reasoning library's domain model and the `rl-*` declarations of `stdlib/clp/rl.clp`).
//!
//! Naming, which the schema hash covers and which policies record:
//! * a predicate feature is `pred(v1#v2...)` (`pred()` with no parameters); predicates sorted
//!   by name, groundings in lexicographic order of the sorted objects of each parameter type;
//! * numeric features follow, named as declared, in the order of their facts;
//! * an action is `Class#param#value#param#value...` (parameters in the goal-class's order,
//!   values sorted), or `Class` alone; classes sorted by name.

use crate::facts::{fields, number, text, TemplateView};
use clipsx_runtime::Environment;
use rustc_hash::FxHashMap;
use std::collections::{BTreeMap, BTreeSet, HashMap};

/// Where a numeric feature reads its value.
#[derive(Clone, Debug, PartialEq)]
pub enum NumericSource {
    /// Slot `slot` of the first fact of `template` (with `key`: the first whose slot
    /// `key.0` holds the value printed as `key.1`).
    Slot {
        template: String,
        slot: String,
        key: Option<(String, String)>,
    },
    Global(String),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Numeric {
    pub name: String,
    pub source: NumericSource,
    pub min: f64,
    pub max: f64,
}

/// One goal class of the action space and the parameters that identify its goals.
#[derive(Clone, Debug, PartialEq)]
pub struct ActionClass {
    pub class: String,
    pub params: Vec<String>,
}

/// Both spaces, fixed for an episode.
#[derive(Clone, Debug, PartialEq)]
pub struct Spaces {
    /// Every feature's name: the predicate groundings, then the numeric features.
    pub features: Vec<String>,
    /// How many of `features` are predicate groundings (the rest are `numeric`).
    pub n_predicate: usize,
    pub numeric: Vec<Numeric>,
    pub actions: Vec<String>,
    pub classes: Vec<ActionClass>,
    /// FNV-1a 64 of the names (see [`schema_hash`]).
    pub hash: u64,
    feature_index: FxHashMap<String, usize>,
    action_index: FxHashMap<String, usize>,
}

impl Spaces {
    pub fn obs_dim(&self) -> usize {
        self.features.len()
    }

    pub fn n_actions(&self) -> usize {
        self.actions.len()
    }

    /// The hash as printed and stored: 16 lower-case hex digits.
    pub fn hash_hex(&self) -> String {
        format!("{:016x}", self.hash)
    }

    /// The index of feature `pred(v1#v2...)`.
    pub fn feature(&self, name: &str) -> Option<usize> {
        self.feature_index.get(name).copied()
    }

    pub fn action(&self, name: &str) -> Option<usize> {
        self.action_index.get(name).copied()
    }

    /// The class entry for goal class `class`, if its goals are actions.
    pub fn class(&self, class: &str) -> Option<&ActionClass> {
        self.classes.iter().find(|c| c.class == class)
    }

    /// What `clipsx spaces` prints.
    pub fn describe(&self) -> String {
        let mut out = String::new();
        out.push_str(&format!("schema hash {}\n", self.hash_hex()));
        out.push_str(&format!(
            "observation: {} features ({} predicate groundings, {} numeric)\n",
            self.features.len(),
            self.n_predicate,
            self.numeric.len()
        ));
        for (i, f) in self.features.iter().enumerate() {
            out.push_str(&format!("  {i:4} {f}\n"));
        }
        out.push_str(&format!("actions: {}\n", self.actions.len()));
        for (i, a) in self.actions.iter().enumerate() {
            out.push_str(&format!("  {i:4} {a}\n"));
        }
        out
    }

    /// Builds the spaces from the names alone (as a policy file records them).
    pub fn from_names(features: Vec<String>, actions: Vec<String>) -> Spaces {
        let hash = schema_hash(&features, &actions);
        Spaces {
            feature_index: index(&features),
            action_index: index(&actions),
            n_predicate: features.len(),
            features,
            numeric: Vec::new(),
            actions,
            classes: Vec::new(),
            hash,
        }
    }
}

fn index(names: &[String]) -> FxHashMap<String, usize> {
    names
        .iter()
        .enumerate()
        .map(|(i, n)| (n.clone(), i))
        .collect()
}

/// FNV-1a 64 over "features\n", each feature name and "\n", "actions\n", each action name
/// and "\n": stable across runs, platforms and versions.
pub fn schema_hash(features: &[String], actions: &[String]) -> u64 {
    let mut h: u64 = 0xcbf29ce484222325;
    let mut eat = |s: &str| {
        for b in s.bytes().chain(std::iter::once(b'\n')) {
            h ^= b as u64;
            h = h.wrapping_mul(0x100000001b3);
        }
    };
    eat("features");
    for f in features {
        eat(f);
    }
    eat("actions");
    for a in actions {
        eat(a);
    }
    h
}

/// The feature name of a grounded predicate.
pub fn feature_name(predicate: &str, values: &[String]) -> String {
    format!("{predicate}({})", values.join("#"))
}

/// The action name of a goal of `class` with identifying `(param, value)` pairs.
pub fn action_name<'a>(class: &str, pairs: impl Iterator<Item = (&'a str, &'a str)>) -> String {
    let mut s = class.to_string();
    for (p, v) in pairs {
        s.push('#');
        s.push_str(p);
        s.push('#');
        s.push_str(v);
    }
    s
}

/// The domain objects of each type (sub-types included), sorted by name.
fn objects_by_type(env: &Environment) -> Result<BTreeMap<String, Vec<String>>, String> {
    let mut supers: HashMap<String, String> = HashMap::new();
    if let Some(v) = TemplateView::new(env, "domain-object-type", &["name", "super-type"]) {
        for f in v.facts(env) {
            supers.insert(text(v.get(f, 0)), text(v.get(f, 1)));
        }
    }
    let mut out: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    let v = TemplateView::new(env, "domain-object", &["name", "type"])
        .ok_or("the domain model is not loaded: do (require goal-reasoning)")?;
    for f in v.facts(env) {
        let name = text(v.get(f, 0));
        let mut ty = text(v.get(f, 1));
        // The type and its super-types, up the chain (a cycle stops at a repeat).
        let mut seen = BTreeSet::new();
        while !ty.is_empty() && seen.insert(ty.clone()) {
            out.entry(ty.clone()).or_default().insert(name.clone());
            ty = supers.get(&ty).cloned().unwrap_or_default();
        }
    }
    Ok(out
        .into_iter()
        .map(|(k, v)| (k, v.into_iter().collect()))
        .collect())
}

/// Every combination of one value from each list, in lexicographic order.
fn product(lists: &[&[String]], distinct: bool) -> Vec<Vec<String>> {
    let mut out: Vec<Vec<String>> = vec![Vec::new()];
    for list in lists {
        let mut next = Vec::new();
        for prefix in &out {
            for v in list.iter() {
                if distinct && prefix.contains(v) {
                    continue;
                }
                let mut p = prefix.clone();
                p.push(v.clone());
                next.push(p);
            }
        }
        out = next;
    }
    out
}

/// How many combinations `product` makes (saturating: a huge space is refused, not a
/// panic).
fn combinations(lists: &[&[String]]) -> usize {
    lists
        .iter()
        .try_fold(1usize, |a, l| a.checked_mul(l.len()))
        .unwrap_or(usize::MAX)
}

/// More than this many features or actions is refused (a mis-declared type would otherwise
/// make a space too large to hold).
pub const MAX_SPACE: usize = 100_000;

/// Computes the spaces from the environment's facts now. Errors say what is wrong with the
/// declarations.
pub fn compute(env: &Environment) -> Result<Spaces, String> {
    let objects = objects_by_type(env)?;
    let empty: Vec<String> = Vec::new();
    let objects_of = |ty: &str| objects.get(ty).unwrap_or(&empty);

    // Predicates: declared, sorted by name.
    let mut predicates: BTreeMap<String, Vec<String>> = BTreeMap::new();
    if let Some(v) = TemplateView::new(env, "domain-predicate", &["name", "param-types"]) {
        for f in v.facts(env) {
            let types = fields(v.get(f, 1)).iter().map(text).collect();
            predicates.insert(text(v.get(f, 0)), types);
        }
    }
    if let Some(v) = TemplateView::new(env, "rl-predicate-feature", &["predicate"]) {
        let chosen: BTreeSet<String> = v.facts(env).map(|f| text(v.get(f, 0))).collect();
        if !chosen.is_empty() {
            for c in &chosen {
                if !predicates.contains_key(c) {
                    return Err(format!(
                        "rl-predicate-feature names {c}, which is not a domain-predicate"
                    ));
                }
            }
            predicates.retain(|k, _| chosen.contains(k));
        }
    }
    let mut features = Vec::new();
    for (name, types) in &predicates {
        let lists: Vec<&[String]> = types.iter().map(|t| objects_of(t).as_slice()).collect();
        let n = combinations(&lists);
        if features.len().saturating_add(n) > MAX_SPACE {
            return Err(format!(
                "predicate {name} has {n} groundings: the observation would exceed {MAX_SPACE} features"
            ));
        }
        for values in product(&lists, false) {
            features.push(feature_name(name, &values));
        }
    }
    let n_predicate = features.len();

    let mut numeric = Vec::new();
    if let Some(v) = TemplateView::new(
        env,
        "rl-numeric-feature",
        &[
            "name", "template", "slot", "global", "min", "max", "key-slot", "key",
        ],
    ) {
        for f in v.facts(env) {
            let name = text(v.get(f, 0));
            let template = text(v.get(f, 1));
            let slot = text(v.get(f, 2));
            let global = text(v.get(f, 3));
            let min = number(v.get(f, 4)).unwrap_or(0.0);
            let max = number(v.get(f, 5)).unwrap_or(1.0);
            let key_slot = text(v.get(f, 6));
            let key = text(v.get(f, 7));
            if !(max > min) || !min.is_finite() || !max.is_finite() {
                return Err(format!(
                    "numeric feature {name}: max ({max}) must be greater than min ({min})"
                ));
            }
            let source = if global != "nil" && !global.is_empty() {
                if env.global(&global).is_none() {
                    return Err(format!(
                        "numeric feature {name}: there is no global ?*{global}*"
                    ));
                }
                NumericSource::Global(global)
            } else if template != "nil" && slot != "nil" {
                match env.find_template(&template) {
                    None => {
                        return Err(format!(
                            "numeric feature {name}: there is no template {template}"
                        ))
                    }
                    Some(t) if env.templates().get(t).slot_index(&slot).is_none() => {
                        return Err(format!(
                            "numeric feature {name}: template {template} has no slot {slot}"
                        ))
                    }
                    Some(t)
                        if key_slot != "nil"
                            && !key_slot.is_empty()
                            && env.templates().get(t).slot_index(&key_slot).is_none() =>
                    {
                        return Err(format!(
                            "numeric feature {name}: template {template} has no slot {key_slot} (its key-slot)"
                        ))
                    }
                    Some(_) => {}
                }
                let key = (key_slot != "nil" && !key_slot.is_empty()).then(|| (key_slot, key));
                NumericSource::Slot {
                    template,
                    slot,
                    key,
                }
            } else {
                return Err(format!(
                    "numeric feature {name}: give either a global or a template and a slot"
                ));
            };
            if features.contains(&name) {
                return Err(format!("numeric feature {name} is declared twice"));
            }
            features.push(name.clone());
            numeric.push(Numeric {
                name,
                source,
                min,
                max,
            });
        }
    }

    // Actions.
    let mut goal_classes: BTreeMap<String, (Vec<String>, Vec<String>)> = BTreeMap::new();
    if let Some(v) = TemplateView::new(env, "goal-class", &["class", "param-names", "param-types"])
    {
        for f in v.facts(env) {
            let names = fields(v.get(f, 1)).iter().map(text).collect();
            let types = fields(v.get(f, 2)).iter().map(text).collect();
            goal_classes.insert(text(v.get(f, 0)), (names, types));
        }
    }
    // (class, identifying params, distinct)
    let mut chosen: BTreeMap<String, (Vec<String>, bool)> = BTreeMap::new();
    if let Some(v) = TemplateView::new(
        env,
        "rl-action-class",
        &["class", "param-names", "distinct-values"],
    ) {
        for f in v.facts(env) {
            let class = text(v.get(f, 0));
            let Some((names, _)) = goal_classes.get(&class) else {
                return Err(format!(
                    "rl-action-class names {class}, which is not a goal-class"
                ));
            };
            let listed: Vec<String> = fields(v.get(f, 1)).iter().map(text).collect();
            let params = if listed == ["ALL"] {
                names.clone()
            } else {
                for p in &listed {
                    if !names.contains(p) {
                        return Err(format!(
                            "rl-action-class {class}: goal-class {class} has no parameter {p}"
                        ));
                    }
                }
                // In the goal-class's order.
                names
                    .iter()
                    .filter(|n| listed.contains(n))
                    .cloned()
                    .collect()
            };
            chosen.insert(class, (params, text(v.get(f, 2)) == "TRUE"));
        }
    }
    if chosen.is_empty() {
        for (class, (names, _)) in &goal_classes {
            chosen.insert(class.clone(), (names.clone(), false));
        }
    }
    let mut actions = Vec::new();
    let mut classes = Vec::new();
    for (class, (params, distinct)) in &chosen {
        let (names, types) = &goal_classes[class];
        let mut lists: Vec<&[String]> = Vec::new();
        for p in params {
            let i = names.iter().position(|n| n == p).unwrap_or(0);
            let Some(ty) = types.get(i) else {
                return Err(format!(
                    "goal-class {class}: parameter {p} has no type in param-types"
                ));
            };
            lists.push(objects_of(ty));
        }
        let n = combinations(&lists);
        if actions.len().saturating_add(n) > MAX_SPACE {
            return Err(format!(
                "goal class {class} has {n} parameter combinations: the action space would exceed {MAX_SPACE}"
            ));
        }
        for values in product(&lists, *distinct) {
            actions.push(action_name(
                class,
                params
                    .iter()
                    .map(|s| s.as_str())
                    .zip(values.iter().map(|s| s.as_str())),
            ));
        }
        classes.push(ActionClass {
            class: class.clone(),
            params: params.clone(),
        });
    }
    if features.is_empty() {
        return Err("the observation space is empty: declare domain-predicate facts over domain-objects (after reset), or rl-numeric-feature facts".into());
    }
    if actions.is_empty() {
        return Err("the action space is empty: declare goal-class facts whose parameter types have domain-objects (after reset)".into());
    }
    let hash = schema_hash(&features, &actions);
    Ok(Spaces {
        feature_index: index(&features[..n_predicate]),
        action_index: index(&actions),
        n_predicate,
        features,
        numeric,
        actions,
        classes,
        hash,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hash_is_stable_and_order_sensitive() {
        let f = vec!["a()".to_string(), "b(X)".to_string()];
        let a = vec!["G#p#X".to_string()];
        assert_eq!(schema_hash(&f, &a), schema_hash(&f.clone(), &a.clone()));
        let f2 = vec!["b(X)".to_string(), "a()".to_string()];
        assert_ne!(schema_hash(&f, &a), schema_hash(&f2, &a));
        // Moving a name from one list to the other changes the hash too.
        assert_ne!(
            schema_hash(&["x".into()], &["y".into()]),
            schema_hash(&["x".into(), "y".into()], &[])
        );
    }

    #[test]
    fn product_is_lexicographic_and_distinct_drops_repeats() {
        let xs = vec!["A".to_string(), "B".to_string()];
        let all = product(&[&xs, &xs], false);
        assert_eq!(all.len(), 4);
        assert_eq!(all[1], vec!["A".to_string(), "B".to_string()]);
        assert_eq!(product(&[&xs, &xs], true).len(), 2);
        assert_eq!(product(&[], false), vec![Vec::<String>::new()]);
    }
}
