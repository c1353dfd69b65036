//! The matcher: alpha memories (facts matched against single patterns) shared between rules,
//! and for each rule (each `or` disjunct) a chain of joins whose partial matches (tokens)
//! refer to facts, never copy them. Retracting a fact walks the tokens built from its
//! matches.
//!
//! Every rule has a root token, so a rule whose left-hand side starts with `not` or `test`, or
//! is empty, is matched like any other.

pub mod compile;
mod order;
pub mod pattern;

use order::InsertionOrder;

use crate::agenda::{ActivationId, Agenda};
use crate::env::Environment;
use crate::eval::Frame;
use crate::facts::{Fact, FactId};
use crate::value::{Value, ValueKey};
use clipsx_lang::ast::{Expr, Term, TermKind};
use compile::{AlphaPattern, JoinTest, PatternStep, Step};
use std::collections::HashMap;
use std::sync::Arc;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct AlphaId(u32);

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct NetId(u32);

impl NetId {
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct TokenId(u32);

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct MatchId(u32);

/// One match of a fact against an alpha pattern.
struct AlphaMatch {
    fact: FactId,
    captures: Arc<[Value]>,
    alpha: AlphaId,
    /// Tokens built on this match (positive steps).
    tokens: Vec<TokenId>,
    /// Tokens whose not/exists step this match satisfies.
    blocking: Vec<TokenId>,
}

struct Alpha {
    pattern: Arc<AlphaPattern>,
    matches: InsertionOrder<MatchId>,
    /// The rule steps fed by this memory: (net, step index).
    users: Vec<(NetId, usize)>,
}

/// A partial match: the root (no step matched), or a step's match on top of its parent.
struct Token {
    parent: Option<TokenId>,
    /// The step this token completes (`None` for the root).
    step: Option<usize>,
    matched: Option<MatchId>,
    net: NetId,
    children: Vec<TokenId>,
    /// For the token a not/exists step tests: how many matches satisfy the step.
    blockers: u32,
    /// The matches counted in `blockers`.
    blocked_by: Vec<MatchId>,
    activation: Option<ActivationId>,
    /// For a complete match of a negated conjunction's sub-chain: the token it blocks and
    /// the index of the conjunction's closing step.
    counts_for: Option<(TokenId, usize)>,
    /// For a token entering negated conjunctions: for each (by the index of its opening
    /// step), how many complete matches its sub-chain has.
    conjunction_matches: Vec<(usize, u32)>,
}

impl Token {
    fn conjunction_count(&mut self, begin: usize) -> &mut u32 {
        if let Some(i) = self.conjunction_matches.iter().position(|(b, _)| *b == begin) {
            return &mut self.conjunction_matches[i].1;
        }
        self.conjunction_matches.push((begin, 0));
        &mut self.conjunction_matches.last_mut().expect("just pushed").1
    }
}

/// The compiled form of one rule disjunct.
pub struct Net {
    pub rule: Arc<str>,
    pub salience: i64,
    pub actions: Arc<Vec<Expr>>,
    steps: Arc<Vec<Step>>,
    /// For each step with a pattern, its alpha memory.
    alphas: Vec<Option<AlphaId>>,
    root: TokenId,
    /// Tokens that completed each step, in creation order.
    level: Vec<InsertionOrder<TokenId>>,
    /// Undefined or redefined: kept so ids stay valid, never matched again.
    removed: bool,
    /// For pattern steps joined on an equality with an earlier variable: the step's alpha
    /// matches by the value of that capture, so a partial match finds its partners directly.
    index: Vec<Option<StepIndex>>,
}

/// Alpha matches by the value they captured for an equality join.
struct StepIndex {
    capture: usize,
    var: String,
    by_value: HashMap<ValueKey, InsertionOrder<MatchId>>,
}

impl StepIndex {
    fn for_step(step: &Step) -> Option<StepIndex> {
        let Step::Pattern(p) = step else { return None };
        p.joins.iter().find_map(|j| match j {
            JoinTest::Equal { capture, var, negated: false } => {
                Some(StepIndex { capture: *capture, var: var.clone(), by_value: HashMap::new() })
            }
            _ => None,
        })
    }
}

#[derive(Default)]
pub struct Matcher {
    alphas: Vec<Alpha>,
    alpha_by_pattern: HashMap<String, AlphaId>,
    alphas_by_relation: HashMap<String, Vec<AlphaId>>,
    matches: Vec<Option<AlphaMatch>>,
    free_matches: Vec<MatchId>,
    matches_by_fact: HashMap<FactId, Vec<MatchId>>,
    tokens: Vec<Option<Token>>,
    free_tokens: Vec<TokenId>,
    pub(crate) nets: Vec<Net>,
    pub(crate) agenda: Agenda,
    /// While whole subtrees are dropped (reset, rule removal), a negated conjunction that
    /// loses its matches must not pass again.
    dropping: bool,
}

impl Matcher {
    fn token(&self, id: TokenId) -> &Token {
        self.tokens[id.0 as usize].as_ref().expect("live token")
    }

    fn token_mut(&mut self, id: TokenId) -> &mut Token {
        self.tokens[id.0 as usize].as_mut().expect("live token")
    }

    fn new_token(&mut self, t: Token) -> TokenId {
        match self.free_tokens.pop() {
            Some(id) => {
                self.tokens[id.0 as usize] = Some(t);
                id
            }
            None => {
                self.tokens.push(Some(t));
                TokenId(self.tokens.len() as u32 - 1)
            }
        }
    }

    fn alpha_match(&self, id: MatchId) -> &AlphaMatch {
        self.matches[id.0 as usize].as_ref().expect("live match")
    }

    /// The alpha memory for `pattern`, shared with every identical pattern.
    fn alpha_for(&mut self, pattern: &AlphaPattern) -> (AlphaId, bool) {
        let key = format!("{pattern:?}");
        if let Some(&id) = self.alpha_by_pattern.get(&key) {
            return (id, false);
        }
        let id = AlphaId(self.alphas.len() as u32);
        self.alphas.push(Alpha {
            pattern: Arc::new(pattern.clone()),
            matches: InsertionOrder::default(),
            users: Vec::new(),
        });
        self.alpha_by_pattern.insert(key, id);
        self.alphas_by_relation.entry(pattern.relation.clone()).or_default().push(id);
        (id, true)
    }

    fn index_insert(&mut self, net: NetId, step: usize, m: MatchId) {
        let value = match (&self.nets[net.0 as usize].index[step], &self.matches[m.0 as usize]) {
            (Some(ix), Some(record)) => record.captures[ix.capture].clone(),
            _ => return,
        };
        if let Some(ix) = self.nets[net.0 as usize].index[step].as_mut() {
            ix.by_value.entry(ValueKey(value)).or_default().push(m);
        }
    }

    fn index_remove(&mut self, net: NetId, step: usize, m: MatchId, captures: &[Value]) {
        if let Some(ix) = self.nets[net.0 as usize].index[step].as_mut() {
            let key = ValueKey(captures[ix.capture].clone());
            if let Some(set) = ix.by_value.get_mut(&key) {
                set.remove(m);
                if set.is_empty() {
                    ix.by_value.remove(&key);
                }
            }
        }
    }

    /// The names of the rules the matcher holds, in definition order.
    pub fn rule_names(&self) -> Vec<Arc<str>> {
        let mut seen: Vec<Arc<str>> = Vec::new();
        for n in self.nets.iter().filter(|n| !n.removed) {
            if !seen.contains(&n.rule) {
                seen.push(Arc::clone(&n.rule));
            }
        }
        seen
    }
}

impl Environment {
    /// The activation field of a token that is about to fire (cleared so that removing the
    /// token later does not touch the agenda).
    pub(crate) fn matcher_token_mut(&mut self, token: TokenId) -> Option<&mut Option<ActivationId>> {
        self.matcher.tokens[token.0 as usize].as_mut().map(|t| &mut t.activation)
    }

    /// Adds a rule's disjuncts to the matcher and matches them against the facts present.
    pub(crate) fn add_rule_nets(&mut self, rule: Arc<str>, salience: i64, actions: Arc<Vec<Expr>>, disjuncts: Vec<Vec<Step>>) {
        for steps in disjuncts {
            let mut m = std::mem::take(&mut self.matcher);
            let net = NetId(m.nets.len() as u32);
            let mut alphas = Vec::with_capacity(steps.len());
            let mut new_alphas = Vec::new();
            for (i, step) in steps.iter().enumerate() {
                let pattern = match step {
                    Step::Pattern(p) | Step::Not(p) | Step::Exists(p) => Some(&p.alpha),
                    _ => None,
                };
                alphas.push(pattern.map(|p| {
                    let (id, new) = m.alpha_for(p);
                    // A new rule's steps are tried before the older rules' of the same memory.
                    m.alphas[id.0 as usize].users.insert(0, (net, i));
                    if new {
                        new_alphas.push(id);
                    }
                    id
                }));
            }
            let root = m.new_token(Token {
                parent: None,
                step: None,
                matched: None,
                net,
                children: Vec::new(),
                blockers: 0,
                blocked_by: Vec::new(),
                activation: None,
                counts_for: None,
                conjunction_matches: Vec::new(),
            });
            let levels = steps.len();
            let index = steps.iter().map(StepIndex::for_step).collect();
            m.nets.push(Net {
                rule: Arc::clone(&rule),
                salience,
                actions: Arc::clone(&actions),
                steps: Arc::new(steps),
                alphas,
                root,
                level: vec![InsertionOrder::default(); levels],
                removed: false,
                index,
            });
            // An index of a step whose memory already holds matches starts from them.
            let n = m.nets.len() - 1;
            for (step, alpha) in m.nets[n].alphas.clone().into_iter().enumerate() {
                let Some(alpha) = alpha else { continue };
                let existing: Vec<MatchId> = m.alphas[alpha.0 as usize].matches.iter().collect();
                for id in existing {
                    m.index_insert(NetId(n as u32), step, id);
                }
            }
            self.matcher = m;
            // Fill new alpha memories from the facts already present.
            for alpha in new_alphas {
                let facts: Vec<Arc<Fact>> = self.facts.iter().cloned().collect();
                for fact in facts {
                    self.alpha_insert(alpha, &fact, false);
                }
            }
            self.left_activate(root, 0);
        }
    }

    /// Matches a new fact against every alpha memory of its relation and propagates.
    pub(crate) fn match_assert(&mut self, fact: &Fact) {
        let relation = self.templates.get(fact.template).name.clone();
        let alphas = self.matcher.alphas_by_relation.get(&relation).cloned().unwrap_or_default();
        // Newer pattern nodes are visited first.
        for alpha in alphas.into_iter().rev() {
            self.alpha_insert(alpha, fact, true);
        }
    }

    /// Adds `fact`'s matches to an alpha memory; with `propagate`, sends them to the rules.
    fn alpha_insert(&mut self, alpha: AlphaId, fact: &Fact, propagate: bool) {
        let pattern = Arc::clone(&self.matcher.alphas[alpha.0 as usize].pattern);
        for captures in pattern::match_fact(self, &pattern, fact) {
            let m = &mut self.matcher;
            let record = AlphaMatch { fact: fact.id, captures: captures.into(), alpha, tokens: Vec::new(), blocking: Vec::new() };
            let id = match m.free_matches.pop() {
                Some(id) => {
                    m.matches[id.0 as usize] = Some(record);
                    id
                }
                None => {
                    m.matches.push(Some(record));
                    MatchId(m.matches.len() as u32 - 1)
                }
            };
            m.alphas[alpha.0 as usize].matches.push(id);
            m.matches_by_fact.entry(fact.id).or_default().push(id);
            let users = m.alphas[alpha.0 as usize].users.clone();
            for &(net, step) in &users {
                m.index_insert(net, step, id);
            }
            if propagate {
                for (net, step) in users {
                    self.right_activate(net, step, id);
                }
            }
        }
    }

    /// Removes a retracted fact's matches, the tokens built on them, and lets the tokens
    /// they blocked through.
    pub(crate) fn match_retract(&mut self, fact: FactId) {
        let Some(ids) = self.matcher.matches_by_fact.remove(&fact) else { return };
        for id in ids {
            let record = self.matcher.matches[id.0 as usize].take().expect("live match");
            self.matcher.free_matches.push(id);
            let alpha = &mut self.matcher.alphas[record.alpha.0 as usize];
            alpha.matches.remove(id);
            let users = alpha.users.clone();
            for (net, step) in users {
                self.matcher.index_remove(net, step, id, &record.captures);
            }
            for token in record.tokens {
                self.remove_token(token);
            }
            for token in record.blocking {
                self.unblock(token, id);
            }
        }
    }

    /// The tokens that feed `step` of `net`: those of the step before it (skipping the
    /// opening of a negated conjunction), or the root.
    fn left_tokens(&self, net: NetId, step: usize) -> Vec<TokenId> {
        let n = &self.matcher.nets[net.0 as usize];
        match feeding_level(&n.steps, step) {
            None => vec![n.root],
            // Left memories are walked newest partial match first, as CLIPS does.
            Some(level) => n.level[level].iter().rev().collect(),
        }
    }

    /// A new match reaches step `step` of `net` from its alpha memory.
    fn right_activate(&mut self, net: NetId, step: usize, m: MatchId) {
        let steps = Arc::clone(&self.matcher.nets[net.0 as usize].steps);
        let kind = &steps[step];
        for parent in self.left_tokens(net, step) {
            if self.matcher.tokens[parent.0 as usize].is_none() {
                continue;
            }
            match kind {
                Step::Pattern(p) => {
                    if self.joins(parent, p, m) {
                        self.extend(parent, step, Some(m));
                    }
                }
                Step::Not(p) | Step::Exists(p) => {
                    if self.joins(parent, p, m) {
                        self.matcher.matches[m.0 as usize].as_mut().expect("live").blocking.push(parent);
                        let t = self.matcher.token_mut(parent);
                        t.blocked_by.push(m);
                        t.blockers += 1;
                        if t.blockers == 1 {
                            match kind {
                                Step::Not(_) => self.remove_child_at(parent, step),
                                _ => {
                                    self.extend(parent, step, None);
                                }
                            }
                        }
                    }
                }
                _ => {}
            }
        }
    }

    /// Removes the root-level matches of the rules CLIPS primes at `(reset)` (no pattern, a
    /// leading `test`, a leading `not`), as the first step of a reset.
    pub(crate) fn unprime_roots(&mut self) {
        for i in 0..self.matcher.nets.len() {
            let n = &self.matcher.nets[i];
            if n.removed || !primed_at_reset(&n.steps) {
                continue;
            }
            let root = n.root;
            self.drop_children(root);
        }
    }

    /// Removes every descendant of `token` without letting negated conjunctions pass again.
    fn drop_children(&mut self, token: TokenId) {
        self.matcher.dropping = true;
        let children = self.matcher.token(token).children.clone();
        for c in children {
            self.remove_token(c);
        }
        let t = self.matcher.token_mut(token);
        t.conjunction_matches.clear();
        // A rule with no steps is activated by its root itself.
        if let Some(a) = t.activation.take() {
            self.deactivate(a);
        }
        self.matcher.dropping = false;
    }

    /// Takes an activation off the agenda, with the watch trace.
    fn deactivate(&mut self, a: ActivationId) {
        if let Some(activation) = self.matcher.agenda.remove(a) {
            if self.watch.activations {
                let line = format!("<== Activation {}\n", activation.line());
                self.write("wtrace", &line);
            }
        }
    }

    /// A token that completed step `step - 1` (or the root) tries step `step`.
    fn left_activate(&mut self, token: TokenId, step: usize) {
        let net = self.matcher.token(token).net;
        let n = &self.matcher.nets[net.0 as usize];
        if step == n.steps.len() {
            self.activate(net, token);
            return;
        }
        let steps = Arc::clone(&n.steps);
        let kind = &steps[step];
        let alpha = n.alphas[step];
        match kind {
            Step::Pattern(p) => {
                let indexed = self.matcher.nets[net.0 as usize].index[step].as_ref().map(|ix| ix.var.clone());
                let candidates: Vec<MatchId> = match indexed {
                    Some(var) => match self.binding(token, &var) {
                        Some(v) => {
                            let ix = self.matcher.nets[net.0 as usize].index[step].as_ref().expect("indexed");
                            ix.by_value.get(&ValueKey(v)).map(|s| s.iter().collect()).unwrap_or_default()
                        }
                        None => Vec::new(),
                    },
                    None => self.matcher.alphas[alpha.expect("pattern step").0 as usize].matches.iter().collect(),
                };
                for m in candidates {
                    if self.matcher.matches[m.0 as usize].is_some() && self.joins(token, p, m) {
                        self.extend(token, step, Some(m));
                    }
                }
            }
            Step::Not(p) | Step::Exists(p) => {
                let candidates: Vec<MatchId> =
                    self.matcher.alphas[alpha.expect("pattern step").0 as usize].matches.iter().collect();
                let mut count = 0;
                let mut blocked_by = Vec::new();
                for m in candidates {
                    if self.joins(token, p, m) {
                        self.matcher.matches[m.0 as usize].as_mut().expect("live").blocking.push(token);
                        blocked_by.push(m);
                        count += 1;
                    }
                }
                let t = self.matcher.token_mut(token);
                t.blockers = count;
                t.blocked_by = blocked_by;
                let passes = match kind {
                    Step::Not(_) => count == 0,
                    _ => count > 0,
                };
                if passes {
                    self.extend(token, step, None);
                }
            }
            Step::Test(expr) => {
                let mut frame = self.token_frame(token, None);
                if self.eval(expr, &mut frame).map(|v| v.is_true()).unwrap_or(false) {
                    self.extend(token, step, None);
                }
            }
            Step::NotAllBegin { end } => {
                // The sub-chain runs first; the token passes if it found no complete match.
                let end = *end;
                self.left_activate(token, step + 1);
                let unmatched = self.matcher.tokens[token.0 as usize]
                    .as_mut()
                    .is_some_and(|t| *t.conjunction_count(step) == 0);
                if unmatched {
                    self.extend(token, end, None);
                }
            }
            Step::NotAllEnd { begin } => {
                // `token` is a complete match of the sub-chain: it blocks its owner.
                let owner = self.owner(token, *begin);
                self.matcher.token_mut(token).counts_for = Some((owner, *begin));
                let count = self.matcher.token_mut(owner).conjunction_count(*begin);
                *count += 1;
                if *count == 1 {
                    self.remove_child_at(owner, step);
                }
            }
        }
    }

    /// The token that entered the negated conjunction opened at `begin`, above `token`.
    fn owner(&self, token: TokenId, begin: usize) -> TokenId {
        let net = self.matcher.token(token).net;
        let level = feeding_level(&self.matcher.nets[net.0 as usize].steps, begin);
        let mut current = token;
        loop {
            let t = self.matcher.token(current);
            if t.step == level {
                return current;
            }
            current = t.parent.expect("the owner is an ancestor");
        }
    }

    /// Creates the token for `step` on top of `parent` and passes it on.
    fn extend(&mut self, parent: TokenId, step: usize, matched: Option<MatchId>) -> TokenId {
        let net = self.matcher.token(parent).net;
        let child = self.matcher.new_token(Token {
            parent: Some(parent),
            step: Some(step),
            matched,
            net,
            children: Vec::new(),
            blockers: 0,
            blocked_by: Vec::new(),
            activation: None,
            counts_for: None,
            conjunction_matches: Vec::new(),
        });
        self.matcher.token_mut(parent).children.push(child);
        self.matcher.nets[net.0 as usize].level[step].push(child);
        if let Some(m) = matched {
            self.matcher.matches[m.0 as usize].as_mut().expect("live").tokens.push(child);
        }
        self.left_activate(child, step + 1);
        child
    }

    /// Removes `parent`'s child for step `step` (a not step that became blocked, an exists
    /// step that lost its last match).
    fn remove_child_at(&mut self, parent: TokenId, step: usize) {
        let children = self.matcher.token(parent).children.clone();
        for c in children {
            if self.matcher.tokens[c.0 as usize].as_ref().is_some_and(|t| t.step == Some(step)) {
                self.remove_token(c);
            }
        }
    }

    /// Match `m`, which satisfied `token`'s not/exists step, is gone.
    fn unblock(&mut self, token: TokenId, m: MatchId) {
        let Some(t) = self.matcher.tokens[token.0 as usize].as_mut() else { return };
        t.blocked_by.retain(|b| *b != m);
        t.blockers = t.blockers.saturating_sub(1);
        if t.blockers > 0 {
            return;
        }
        let net = t.net;
        let step = t.step.map_or(0, |s| s + 1);
        match self.matcher.nets[net.0 as usize].steps[step] {
            Step::Not(_) => {
                self.extend(token, step, None);
            }
            Step::Exists(_) => self.remove_child_at(token, step),
            _ => {}
        }
    }

    /// Removes a token, its descendants and their activations.
    fn remove_token(&mut self, id: TokenId) {
        let Some(token) = self.matcher.tokens[id.0 as usize].take() else { return };
        self.matcher.free_tokens.push(id);
        if let (Some((owner, begin)), false) = (token.counts_for, self.matcher.dropping) {
            // A complete match of a negated conjunction is gone: its owner may pass again.
            if let Some(o) = self.matcher.tokens[owner.0 as usize].as_mut() {
                let count = o.conjunction_count(begin);
                *count = count.saturating_sub(1);
                if *count == 0 {
                    let end = match self.matcher.nets[token.net.0 as usize].steps[begin] {
                        Step::NotAllBegin { end } => end,
                        _ => unreachable!("counts_for names an opening step"),
                    };
                    self.extend(owner, end, None);
                }
            }
        }
        for child in token.children {
            self.remove_token(child);
        }
        if let Some(a) = token.activation {
            self.deactivate(a);
        }
        let n = &mut self.matcher.nets[token.net.0 as usize];
        if let Some(step) = token.step {
            n.level[step].remove(id);
        }
        if let Some(parent) = token.parent {
            if let Some(p) = self.matcher.tokens[parent.0 as usize].as_mut() {
                p.children.retain(|c| *c != id);
            }
        }
        if let Some(m) = token.matched {
            if let Some(record) = self.matcher.matches[m.0 as usize].as_mut() {
                record.tokens.retain(|t| *t != id);
            }
        }
        for m in token.blocked_by {
            if let Some(record) = self.matcher.matches[m.0 as usize].as_mut() {
                record.blocking.retain(|t| *t != id);
            }
        }
    }

    /// Whether match `m` passes the join tests of pattern step `p` against `token`.
    fn joins(&mut self, token: TokenId, p: &PatternStep, m: MatchId) -> bool {
        if p.joins.is_empty() {
            return true;
        }
        let captures = Arc::clone(&self.matcher.alpha_match(m).captures);
        let mut frame: Option<Frame> = None;
        for test in &p.joins {
            match test {
                JoinTest::Equal { capture, var, negated } => {
                    let earlier = self.binding(token, var);
                    if earlier.is_some_and(|v| v.same(&captures[*capture])) == *negated {
                        return false;
                    }
                }
                JoinTest::Field { capture, alternatives, .. } => {
                    let frame = frame.get_or_insert_with(|| {
                        let mut f = self.token_frame(token, None);
                        for (name, c) in &p.alpha.locals {
                            f.set(name, captures[*c].clone());
                        }
                        f
                    });
                    let value = &captures[*capture];
                    let mut ok = false;
                    for alt in alternatives {
                        let mut all = true;
                        for term in alt {
                            if !term_matches(self, term, value, frame) {
                                all = false;
                                break;
                            }
                        }
                        if all {
                            ok = true;
                            break;
                        }
                    }
                    if !ok {
                        return false;
                    }
                }
            }
        }
        true
    }

    /// The value of variable `var` bound by the steps of `token`'s chain.
    fn binding(&self, token: TokenId, var: &str) -> Option<Value> {
        let mut current = Some(token);
        while let Some(id) = current {
            let t = self.matcher.token(id);
            if let (Some(step), Some(m)) = (t.step, t.matched) {
                let net = &self.matcher.nets[t.net.0 as usize];
                if let Step::Pattern(p) = &net.steps[step] {
                    let record = self.matcher.alpha_match(m);
                    if p.address.as_deref() == Some(var) {
                        return Some(Value::Fact(record.fact));
                    }
                    if let Some((_, c)) = p.binds.iter().find(|(n, _)| n == var) {
                        return Some(record.captures[*c].clone());
                    }
                }
            }
            current = t.parent;
        }
        None
    }

    /// A frame with every variable `token`'s chain binds (for tests and the actions).
    pub(crate) fn token_frame(&self, token: TokenId, _extra: Option<()>) -> Frame {
        let mut frame = Frame::new();
        let mut chain = Vec::new();
        let mut current = Some(token);
        while let Some(id) = current {
            chain.push(id);
            current = self.matcher.token(id).parent;
        }
        for id in chain.into_iter().rev() {
            let t = self.matcher.token(id);
            if let (Some(step), Some(m)) = (t.step, t.matched) {
                let net = &self.matcher.nets[t.net.0 as usize];
                if let Step::Pattern(p) = &net.steps[step] {
                    let record = self.matcher.alpha_match(m);
                    for (name, c) in &p.binds {
                        if frame.get(name).is_none() {
                            frame.set(name, record.captures[*c].clone());
                        }
                    }
                    if let Some(a) = &p.address {
                        frame.set(a, Value::Fact(record.fact));
                    }
                }
            }
        }
        frame
    }

    /// A complete match: an activation on the agenda.
    fn activate(&mut self, net: NetId, token: TokenId) {
        let basis = self.basis(token);
        let n = &self.matcher.nets[net.0 as usize];
        let (rule, salience) = (Arc::clone(&n.rule), n.salience);
        let activation = self.matcher.agenda.add(net, token, rule, salience, basis);
        self.matcher.token_mut(token).activation = Some(activation.id);
        if self.watch.activations {
            let line = format!("==> Activation {}\n", activation.line());
            self.write("wtrace", &line);
        }
    }

    /// `f-1,f-2,*`: the facts of a match in step order, `*` for not and exists steps.
    fn basis(&self, token: TokenId) -> String {
        let mut parts = Vec::new();
        let mut current = Some(token);
        while let Some(id) = current {
            let t = self.matcher.token(id);
            if let Some(step) = t.step {
                match (&self.matcher.nets[t.net.0 as usize].steps[step], t.matched) {
                    (Step::Pattern(_), Some(m)) => parts.push(format!("f-{}", self.matcher.alpha_match(m).fact.0)),
                    (Step::Not(_) | Step::Exists(_) | Step::NotAllEnd { .. }, _) => parts.push("*".to_string()),
                    _ => {}
                }
            }
            current = t.parent;
        }
        if parts.is_empty() {
            return "*".to_string();
        }
        parts.reverse();
        parts.join(",")
    }

    /// Takes a rule out of the matcher (before it is redefined or undefined).
    pub(crate) fn remove_rule_nets(&mut self, rule: &str) {
        let nets: Vec<usize> = (0..self.matcher.nets.len()).filter(|&i| &*self.matcher.nets[i].rule == rule && !self.matcher.nets[i].removed).collect();
        for i in nets {
            let root = self.matcher.nets[i].root;
            self.drop_children(root);
            let net = NetId(i as u32);
            for alpha in &mut self.matcher.alphas {
                alpha.users.retain(|(n, _)| *n != net);
            }
            self.matcher.nets[i].removed = true;
        }
    }

    /// Drops every token and activation and matches every rule again from its root (after
    /// the fact base was emptied by `reset` or `clear`).
    pub(crate) fn rematch_roots(&mut self) {
        let roots: Vec<TokenId> = self.matcher.nets.iter().filter(|n| !n.removed).map(|n| n.root).collect();
        for root in &roots {
            self.drop_children(*root);
            let r = self.matcher.token_mut(*root);
            r.blockers = 0;
            r.conjunction_matches.clear();
            for m in std::mem::take(&mut r.blocked_by) {
                if let Some(record) = self.matcher.matches[m.0 as usize].as_mut() {
                    record.blocking.retain(|t| t != root);
                }
            }
        }
        // CLIPS primes rules with no pattern (or a leading test) first, then rules that start
        // with `not`, each group newest rule first; the others wait for facts.
        let nets = &self.matcher.nets;
        let live = || (0..nets.len()).rev().filter(|&i| !nets[i].removed);
        let no_pattern: Vec<usize> =
            live().filter(|&i| matches!(nets[i].steps.first(), None | Some(Step::Test(_)))).collect();
        let leading_not: Vec<usize> = live()
            .filter(|&i| matches!(nets[i].steps.first(), Some(Step::Not(_) | Step::NotAllBegin { .. })))
            .collect();
        for i in no_pattern.into_iter().chain(leading_not) {
            let root = self.matcher.nets[i].root;
            self.left_activate(root, 0);
        }
        let _ = roots;
    }
}

/// Rules with no pattern, a leading `test` or a leading `not`: matched from their root when
/// defined and at every `(reset)`.
fn primed_at_reset(steps: &[Step]) -> bool {
    matches!(steps.first(), None | Some(Step::Test(_) | Step::Not(_) | Step::NotAllBegin { .. }))
}

/// The level whose tokens feed `step` (`None`: the root), skipping the openings of negated
/// conjunctions, whose first sub-step is fed by the token entering them.
fn feeding_level(steps: &[Step], step: usize) -> Option<usize> {
    let mut s = step;
    loop {
        if s == 0 {
            return None;
        }
        match steps[s - 1] {
            Step::NotAllBegin { .. } => s -= 1,
            _ => return Some(s - 1),
        }
    }
}

/// Whether `value` satisfies one constraint term, with the variables of `frame`.
fn term_matches(env: &mut Environment, term: &Term, value: &Value, frame: &mut Frame) -> bool {
    let ok = match &term.kind {
        TermKind::Literal(l) => crate::eval::literal_value(l).same(value),
        TermKind::Wildcard | TermKind::MultiWildcard => true,
        TermKind::Variable(v) | TermKind::MultiVariable(v) => frame.get(v).is_none_or(|b| b.same(value)),
        TermKind::Predicate(e) => env.eval(e, frame).map(|v| v.is_true()).unwrap_or(false),
        TermKind::ReturnValue(e) => env.eval(e, frame).map(|v| v.same(value)).unwrap_or(false),
    };
    ok != term.negated
}
