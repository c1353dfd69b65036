//! The agenda: activations ordered by salience, then by the conflict-resolution strategy.

use crate::modules::ModuleId;
use crate::rete::{NetId, TokenId};
use crate::spare::ReleaseSpare;
use rustc_hash::FxHashMap;
use std::collections::BTreeSet;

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
    /// The time tags of the facts of the match, CE by CE (0 for a `*` slot), when the
    /// strategy needs them (LEX and MEA; else empty). The facts themselves are read from
    /// the token when printed (`Environment::activation_line`).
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
    pub fact_timetags: Vec<u64>,
    pub complexity: u32,
    pub random_id: i32,
}

impl Activation {
    /// The rule's name as CLIPS prints it in traces and listings: without its module.
    pub fn rule_name(&self) -> &str {
        crate::modules::bare_name(&self.rule)
    }
}

/// Where an activation stands: ascending order is firing order, module by module. Most
/// comparisons end at the first two words; only LEX and MEA fill `recency` (an empty box
/// allocates nothing).
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
struct Key {
    /// The module (high half) and the salience, highest first (low half).
    group: u64,
    /// The strategy's order within the salience group: depth and breadth the time tag
    /// (negated for depth), complexity and simplicity the complexity then the time tag,
    /// random the drawn number then the time tag.
    rank: (i64, i64),
    /// LEX and MEA: the recency of the matched facts.
    recency: Box<[i64]>,
    id: u64,
}

impl Key {
    /// The group word: salience is clamped to 32 bits (CLIPS allows -10000..10000) and
    /// flipped, so that the highest comes first.
    fn group(module: ModuleId, salience: i64) -> u64 {
        let salience = salience.clamp(i32::MIN as i64, i32::MAX as i64) as i32;
        let highest_first = !((salience as u32) ^ 0x8000_0000);
        (u64::from(module.0) << 32) | u64::from(highest_first)
    }

    /// The first key of `module`'s agenda.
    fn start_of(module: ModuleId) -> Key {
        Key {
            group: u64::from(module.0) << 32,
            rank: (i64::MIN, i64::MIN),
            recency: Box::default(),
            id: 0,
        }
    }
}

/// The activations in firing order are only their keys (which end in their ids), so that
/// the ordered tree moves small keys around; the activations themselves live by id.
#[derive(Default)]
pub struct Agenda {
    strategy: Strategy,
    ordered: BTreeSet<Key>,
    /// The activations by id; an activation's key is computed again to take it out of
    /// `ordered` (only a strategy or salience change alters it, and those re-sort all).
    by_id: FxHashMap<ActivationId, Activation>,
    next_id: u64,
    next_timetag: u64,
}

impl Agenda {
    /// Whether the strategy orders by the recency of the matched facts (the activations
    /// then need their facts' time tags).
    pub fn needs_fact_timetags(strategy: Strategy) -> bool {
        matches!(strategy, Strategy::Lex | Strategy::Mea)
    }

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
        let (rank, recency) = match self.strategy {
            Strategy::Depth => ((-t, 0), Vec::new()),
            Strategy::Breadth => ((t, 0), Vec::new()),
            Strategy::Lex => {
                let mut k = Vec::new();
                lex(&mut k);
                ((0, 0), k)
            }
            Strategy::Mea => {
                let mut k = vec![-(a.fact_timetags.first().copied().unwrap_or(0) as i64)];
                lex(&mut k);
                ((0, 0), k)
            }
            Strategy::Complexity => ((-(a.complexity as i64), t), Vec::new()),
            Strategy::Simplicity => ((a.complexity as i64, t), Vec::new()),
            Strategy::Random => ((a.random_id as i64, t), Vec::new()),
        };
        Key {
            group: Key::group(a.module, a.salience),
            rank,
            recency: recency.into_boxed_slice(),
            id: a.id.0,
        }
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
            fact_timetags: new.fact_timetags,
            complexity: new.complexity,
            random_id: new.random_id,
        };
        let id = a.id;
        self.insert(a);
        id
    }

    fn insert(&mut self, a: Activation) {
        self.ordered.insert(self.key(&a));
        self.by_id.insert(a.id, a);
    }

    /// The activation `id`, while it is on the agenda.
    pub fn get(&self, id: ActivationId) -> Option<&Activation> {
        self.by_id.get(&id)
    }

    pub fn remove(&mut self, id: ActivationId) -> Option<Activation> {
        let a = self.take(id)?;
        self.ordered.remove(&self.key(&a));
        Some(a)
    }

    /// Takes activation `id` from the activations by id (its key is the caller's to drop).
    fn take(&mut self, id: ActivationId) -> Option<Activation> {
        let a = self.by_id.remove(&id)?;
        self.by_id.release_spare();
        Some(a)
    }

    /// CLIPS's activation time tag counter restarts at `(clear)`.
    pub fn restart_timetags(&mut self) {
        self.next_timetag = 0;
    }

    /// The activation of `module`'s agenda that fires next, removed from the agenda.
    pub fn pop(&mut self, module: ModuleId) -> Option<Activation> {
        // Mostly the module's agenda comes first (always when MAIN is the only module):
        // one walk down the tree takes its first key out.
        let first = self.ordered.first()?;
        let key = if first.group >> 32 == u64::from(module.0) {
            self.ordered.pop_first().expect("the tree has a first key")
        } else {
            let key = self.module_range(module).next()?.clone();
            self.ordered.take(&key).expect("the key is in the tree")
        };
        let a = self.take(ActivationId(key.id));
        Some(a.expect("every ordered id has its activation"))
    }

    fn module_range(&self, module: ModuleId) -> std::collections::btree_set::Range<'_, Key> {
        let start = Key::start_of(module);
        match module.0.checked_add(1) {
            Some(next) => self.ordered.range(start..Key::start_of(ModuleId(next))),
            None => self.ordered.range(start..),
        }
    }

    /// `module`'s agenda, in firing order.
    pub fn of_module(&self, module: ModuleId) -> impl Iterator<Item = &Activation> {
        self.module_range(module)
            .map(|k| &self.by_id[&ActivationId(k.id)])
    }

    /// Every module's agenda, module by module.
    pub fn iter(&self) -> impl Iterator<Item = &Activation> {
        self.ordered
            .iter()
            .map(|k| &self.by_id[&ActivationId(k.id)])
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

    /// Changes the strategy and re-sorts the activations already there. A strategy that
    /// [needs fact time tags](Agenda::needs_fact_timetags) gets them from `timetags` for
    /// each activation that has none.
    pub fn set_strategy(
        &mut self,
        strategy: Strategy,
        mut timetags: impl FnMut(&Activation) -> Vec<u64>,
    ) {
        self.strategy = strategy;
        if Agenda::needs_fact_timetags(strategy) {
            for a in self.by_id.values_mut() {
                if a.fact_timetags.is_empty() {
                    a.fact_timetags = timetags(a);
                }
            }
        }
        self.reorder(|_| None);
    }

    /// Gives activations a new salience (`Some`) and puts every activation back in order.
    pub fn reorder(&mut self, mut salience: impl FnMut(&Activation) -> Option<i64>) {
        let order = std::mem::take(&mut self.ordered);
        let mut by_id = std::mem::take(&mut self.by_id);
        for key in order {
            let mut a = by_id
                .remove(&ActivationId(key.id))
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
