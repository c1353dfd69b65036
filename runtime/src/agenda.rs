//! The agenda: activations ordered by salience, then by the conflict-resolution strategy.

use crate::modules::ModuleId;
use crate::rete::{NetId, TokenId};
use crate::spare::ReleaseSpare;
use rustc_hash::FxHashMap;
use std::collections::BTreeMap;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ActivationId(pub u64);

/// CLIPS's conflict-resolution strategies: how activations of equal salience are ordered.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Strategy {
    /// Newest activation first (CLIPS's default).
    #[default]
    Depth,
    /// Oldest activation first.
    Breadth,
    /// By the recency of all the matched facts (OPS5's LEX).
    Lex,
    /// By the recency of the fact matching the first CE, then as LEX (OPS5's MEA).
    Mea,
    /// More complex rules first.
    Complexity,
    /// Simpler rules first.
    Simplicity,
    /// By a random number drawn when the activation was made.
    Random,
}

impl Strategy {
    pub const ALL: [Strategy; 7] = [
        Strategy::Depth,
        Strategy::Breadth,
        Strategy::Lex,
        Strategy::Mea,
        Strategy::Complexity,
        Strategy::Simplicity,
        Strategy::Random,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Strategy::Depth => "depth",
            Strategy::Breadth => "breadth",
            Strategy::Lex => "lex",
            Strategy::Mea => "mea",
            Strategy::Complexity => "complexity",
            Strategy::Simplicity => "simplicity",
            Strategy::Random => "random",
        }
    }

    pub fn from_name(name: &str) -> Option<Strategy> {
        Strategy::ALL.into_iter().find(|s| s.name() == name)
    }
}

/// When a rule's salience expression is evaluated (`set-salience-evaluation`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum SalienceEvaluation {
    /// Once, when the rule is defined (CLIPS's default).
    #[default]
    WhenDefined,
    /// For each activation, when it is made.
    WhenActivated,
    /// For every activation, before each rule fires.
    EveryCycle,
}

impl SalienceEvaluation {
    pub const ALL: [SalienceEvaluation; 3] = [
        SalienceEvaluation::WhenDefined,
        SalienceEvaluation::WhenActivated,
        SalienceEvaluation::EveryCycle,
    ];

    pub fn name(self) -> &'static str {
        match self {
            SalienceEvaluation::WhenDefined => "when-defined",
            SalienceEvaluation::WhenActivated => "when-activated",
            SalienceEvaluation::EveryCycle => "every-cycle",
        }
    }

    pub fn from_name(name: &str) -> Option<SalienceEvaluation> {
        SalienceEvaluation::ALL
            .into_iter()
            .find(|s| s.name() == name)
    }
}

/// A rule instance ready to fire.
#[derive(Clone, Debug)]
pub struct Activation {
    pub id: ActivationId,
    pub net: NetId,
    pub token: TokenId,
    /// The rule's key (`MOD::name` outside MAIN); [`Activation::rule_name`] is what prints.
    pub rule: std::sync::Arc<str>,
    /// The rule's module: each module has its own agenda.
    pub module: ModuleId,
    pub salience: i64,
    /// Order of creation, the strategies' tie-breaker.
    pub timetag: u64,
    /// The facts of the match, CE by CE: the fact index, 0 for a `*` (not, exists, a
    /// leading test). [`Activation::basis_text`] prints it as CLIPS does.
    pub basis: Vec<u64>,
    /// The time tags of the basis facts, CE by CE (0 for a `*` slot): LEX and MEA.
    pub fact_timetags: Vec<u64>,
    /// The rule's complexity: the complexity and simplicity strategies.
    pub complexity: u32,
    /// The C `rand()` drawn when the activation was made: the random strategy.
    pub random_id: i32,
}

/// What an activation is made of, before the agenda gives it its id and time tag.
pub struct NewActivation {
    pub net: NetId,
    pub token: TokenId,
    pub rule: std::sync::Arc<str>,
    pub module: ModuleId,
    pub salience: i64,
    pub basis: Vec<u64>,
    pub fact_timetags: Vec<u64>,
    pub complexity: u32,
    pub random_id: i32,
}

impl Activation {
    /// `0      rule: f-1,f-2`, as `(agenda)` and the activation trace print it.
    pub fn line(&self) -> String {
        format!(
            "{:<7}{}: {}",
            self.salience,
            self.rule_name(),
            self.basis_text()
        )
    }

    /// `f-1,f-2,*`, as CLIPS lists the facts of an activation.
    pub fn basis_text(&self) -> String {
        basis_text(&self.basis)
    }

    /// The rule's name as CLIPS prints it in traces and listings: without its module.
    pub fn rule_name(&self) -> &str {
        crate::modules::bare_name(&self.rule)
    }
}

/// The module, then salience (negated), then the strategy's key: ascending order is firing
/// order within each module's agenda.
type Key = (ModuleId, i64, Rank, u64);

/// A strategy's ordering key. Every activation of the agenda has the same shape at a time
/// (depth and breadth one number, complexity, simplicity and random two, lex and mea a list),
/// so only lex and mea allocate; `Min` sorts before every key (the start of a range).
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Rank {
    Min,
    One(i64),
    Two(i64, i64),
    Many(Vec<i64>),
}

/// The activations in firing order hold only their ids, so that the ordered tree moves small
/// keys around; the activations themselves live by id.
#[derive(Default)]
pub struct Agenda {
    strategy: Strategy,
    ordered: BTreeMap<Key, ActivationId>,
    by_id: FxHashMap<ActivationId, (Key, Activation)>,
    next_id: u64,
    next_timetag: u64,
}

impl Agenda {
    fn key(&self, a: &Activation) -> Key {
        let t = a.timetag as i64;
        let lex = |k: &mut Vec<i64>| {
            // Most recent fact first; a longer key wins over its own prefix.
            let mut tags = a.fact_timetags.clone();
            tags.sort_unstable_by(|x, y| y.cmp(x));
            k.extend(tags.iter().map(|x| -(*x as i64)));
            k.push(i64::MAX);
            k.push(-(a.complexity as i64));
            k.push(t);
        };
        let rank = match self.strategy {
            Strategy::Depth => Rank::One(-t),
            Strategy::Breadth => Rank::One(t),
            Strategy::Lex => {
                let mut k = Vec::new();
                lex(&mut k);
                Rank::Many(k)
            }
            Strategy::Mea => {
                let mut k = vec![-(a.fact_timetags.first().copied().unwrap_or(0) as i64)];
                lex(&mut k);
                Rank::Many(k)
            }
            Strategy::Complexity => Rank::Two(-(a.complexity as i64), t),
            Strategy::Simplicity => Rank::Two(a.complexity as i64, t),
            Strategy::Random => Rank::Two(a.random_id as i64, t),
        };
        (a.module, -a.salience, rank, a.id.0)
    }

    /// Adds an activation; returns its id.
    pub fn add(&mut self, new: NewActivation) -> ActivationId {
        self.next_id += 1;
        self.next_timetag += 1;
        let a = Activation {
            id: ActivationId(self.next_id),
            net: new.net,
            token: new.token,
            rule: new.rule,
            module: new.module,
            salience: new.salience,
            timetag: self.next_timetag,
            basis: new.basis,
            fact_timetags: new.fact_timetags,
            complexity: new.complexity,
            random_id: new.random_id,
        };
        let id = a.id;
        self.insert(a);
        id
    }

    fn insert(&mut self, a: Activation) {
        let key = self.key(&a);
        self.ordered.insert(key.clone(), a.id);
        self.by_id.insert(a.id, (key, a));
    }

    /// The activation `id`, while it is on the agenda.
    pub fn get(&self, id: ActivationId) -> Option<&Activation> {
        self.by_id.get(&id).map(|(_, a)| a)
    }

    pub fn remove(&mut self, id: ActivationId) -> Option<Activation> {
        let (key, a) = self.by_id.remove(&id)?;
        self.by_id.release_spare();
        self.ordered.remove(&key);
        Some(a)
    }

    /// CLIPS's activation time tag counter restarts at `(clear)`.
    pub fn restart_timetags(&mut self) {
        self.next_timetag = 0;
    }

    /// The activation of `module`'s agenda that fires next, removed from the agenda.
    pub fn pop(&mut self, module: ModuleId) -> Option<Activation> {
        let id = *self.module_range(module).next()?.1;
        self.remove(id)
    }

    fn module_range(
        &self,
        module: ModuleId,
    ) -> std::collections::btree_map::Range<'_, Key, ActivationId> {
        let start: Key = (module, i64::MIN, Rank::Min, 0);
        match module.0.checked_add(1) {
            Some(next) => self
                .ordered
                .range(start..(ModuleId(next), i64::MIN, Rank::Min, 0)),
            None => self.ordered.range(start..),
        }
    }

    /// `module`'s agenda, in firing order.
    pub fn of_module(&self, module: ModuleId) -> impl Iterator<Item = &Activation> {
        self.module_range(module).map(|(_, id)| &self.by_id[id].1)
    }

    /// Every module's agenda, module by module.
    pub fn iter(&self) -> impl Iterator<Item = &Activation> {
        self.ordered.values().map(|id| &self.by_id[id].1)
    }

    pub fn len(&self) -> usize {
        self.ordered.len()
    }

    pub fn is_empty(&self) -> bool {
        self.ordered.is_empty()
    }

    pub fn strategy(&self) -> Strategy {
        self.strategy
    }

    /// Changes the strategy and re-sorts the activations already there.
    pub fn set_strategy(&mut self, strategy: Strategy) {
        self.strategy = strategy;
        self.reorder(|_| None);
    }

    /// Gives activations a new salience (`Some`) and puts every activation back in order.
    pub fn reorder(&mut self, mut salience: impl FnMut(&Activation) -> Option<i64>) {
        let order: Vec<ActivationId> = std::mem::take(&mut self.ordered).into_values().collect();
        let mut by_id = std::mem::take(&mut self.by_id);
        for id in order {
            let (_, mut a) = by_id
                .remove(&id)
                .expect("every ordered id has its activation");
            if let Some(s) = salience(&a) {
                a.salience = s;
            }
            self.insert(a);
        }
    }

    pub fn clear(&mut self) {
        self.ordered.clear();
        self.by_id.clear();
    }
}

/// `f-1,f-2,*` for fact indices (0 standing for `*`).
pub fn basis_text(facts: &[u64]) -> String {
    let mut text = String::new();
    for (i, f) in facts.iter().enumerate() {
        if i > 0 {
            text.push(',');
        }
        match f {
            0 => text.push('*'),
            f => {
                use std::fmt::Write;
                let _ = write!(text, "f-{f}");
            }
        }
    }
    text
}
