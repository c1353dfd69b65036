//! The agenda: activations ordered by salience, then by the conflict-resolution strategy.

use crate::id_hash::IdMap;
use crate::modules::ModuleId;
use crate::rete::{NetId, TokenId};
use crate::spare::ReleaseSpare;
use std::collections::{BTreeMap, BTreeSet, VecDeque};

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
    /// Its place in its salience group's [`Arrivals`] (depth and breadth).
    arrival: u64,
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

    /// Where `a` stands under `strategy`.
    fn of(strategy: Strategy, a: &Activation) -> Key {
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
        let (rank, recency) = match strategy {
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

/// Where the activations stand in firing order.
///
/// Depth and breadth order a salience group by time tag alone, and an activation arrives
/// with the newest time tag there is: each group is a queue in arrival order, which depth
/// takes from the back and breadth from the front, so adding, removing and firing compare
/// no keys (the ordered tree was a sixth of Manners-128's instructions). The other strategies
/// order by what the activation carries (its rule's complexity, its drawn number, its facts'
/// time tags), so they keep its key in an ordered tree.
enum Order {
    /// Depth and breadth: the salience groups by [`Key::group`], each in arrival order.
    Arrival(BTreeMap<u64, Arrivals>),
    /// The keys of every activation, in firing order.
    Keys(BTreeSet<Key>),
}

/// One module's activations of one salience, in the order they arrived: a slot for each,
/// emptied when it leaves. Both ends are kept live, so the newest and the oldest are found
/// at once; when most slots are empty the queue is compacted (and the activations told
/// their new places).
#[derive(Default)]
struct Arrivals {
    slots: VecDeque<Option<ActivationId>>,
    /// The arrival number of `slots[0]` (an activation's `arrival` less this is its slot).
    first: u64,
    live: usize,
}

/// Queues shorter than this are never compacted.
const COMPACTED_FROM: usize = 64;

impl Arrivals {
    fn push(&mut self, id: ActivationId) -> u64 {
        self.slots.push_back(Some(id));
        self.live += 1;
        self.first + self.slots.len() as u64 - 1
    }

    /// Empties `arrival`'s slot and trims the empty slots at either end.
    fn remove(&mut self, arrival: u64) {
        let Some(slot) = arrival
            .checked_sub(self.first)
            .and_then(|i| self.slots.get_mut(i as usize))
        else {
            return;
        };
        if slot.take().is_some() {
            self.live -= 1;
        }
        while matches!(self.slots.back(), Some(None)) {
            self.slots.pop_back();
        }
        while matches!(self.slots.front(), Some(None)) {
            self.slots.pop_front();
            self.first += 1;
        }
    }

    fn needs_compacting(&self) -> bool {
        self.slots.len() >= COMPACTED_FROM && self.live < self.slots.len() / 4
    }

    /// The live activations, oldest first.
    fn oldest_first(&self) -> impl DoubleEndedIterator<Item = ActivationId> + '_ {
        self.slots.iter().flatten().copied()
    }
}

#[derive(Default)]
pub struct Agenda {
    strategy: Strategy,
    order: Order,
    /// The activations by id; in a tree order an activation's key is computed again to take
    /// it out (only a strategy or salience change alters it, and those re-sort all).
    by_id: IdMap<ActivationId, Activation>,
    /// Emptied queues, kept for the next group to form (an agenda that fills and drains
    /// over and over allocates none).
    spare: Vec<Arrivals>,
    next_id: u64,
    next_timetag: u64,
}

/// Emptied queues kept at most.
const SPARE_QUEUES: usize = 8;

impl Default for Order {
    fn default() -> Order {
        Order::for_strategy(Strategy::default())
    }
}

impl Order {
    fn for_strategy(strategy: Strategy) -> Order {
        match strategy {
            Strategy::Depth | Strategy::Breadth => Order::Arrival(BTreeMap::new()),
            _ => Order::Keys(BTreeSet::new()),
        }
    }
}

/// The groups of `module` within an arrival order (their keys are the module's range).
fn module_groups(
    groups: &BTreeMap<u64, Arrivals>,
    module: ModuleId,
) -> std::collections::btree_map::Range<'_, u64, Arrivals> {
    let start = u64::from(module.0) << 32;
    match module.0.checked_add(1) {
        Some(next) => groups.range(start..u64::from(next) << 32),
        None => groups.range(start..),
    }
}

impl Agenda {
    /// Whether the strategy orders by the recency of the matched facts (the activations
    /// then need their facts' time tags).
    pub fn needs_fact_timetags(strategy: Strategy) -> bool {
        matches!(strategy, Strategy::Lex | Strategy::Mea)
    }

    /// Puts `a` in its place; in an arrival order, `a` must be newer than every activation
    /// of its group.
    fn insert(&mut self, mut a: Activation) {
        match &mut self.order {
            Order::Keys(keys) => {
                keys.insert(Key::of(self.strategy, &a));
            }
            Order::Arrival(groups) => {
                let group = groups
                    .entry(Key::group(a.module, a.salience))
                    .or_insert_with(|| self.spare.pop().unwrap_or_default());
                a.arrival = group.push(a.id);
            }
        }
        self.by_id.insert(a.id, a);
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
            arrival: 0,
        };
        let id = a.id;
        self.insert(a);
        id
    }

    /// The activation `id`, while it is on the agenda.
    pub fn get(&self, id: ActivationId) -> Option<&Activation> {
        self.by_id.get(&id)
    }

    /// Takes activation `id` off the agenda. The map by id keeps its room (see
    /// [`Agenda::release_spare`]).
    pub fn remove(&mut self, id: ActivationId) -> Option<Activation> {
        let a = self.by_id.remove(&id)?;
        self.unorder(&a);
        Some(a)
    }

    /// Takes `a` (no longer among the activations by id) out of the firing order.
    fn unorder(&mut self, a: &Activation) {
        let groups = match &mut self.order {
            Order::Keys(keys) => {
                keys.remove(&Key::of(self.strategy, a));
                return;
            }
            Order::Arrival(groups) => groups,
        };
        let g = Key::group(a.module, a.salience);
        let Some(group) = groups.get_mut(&g) else {
            return;
        };
        group.remove(a.arrival);
        if group.live == 0 {
            let mut emptied = groups.remove(&g).expect("found above");
            if self.spare.len() < SPARE_QUEUES && emptied.slots.capacity() <= COMPACTED_FROM {
                emptied.first = 0;
                self.spare.push(emptied);
            }
        } else if group.needs_compacting() {
            self.compact(g);
        }
    }

    /// Drops the empty slots of group `g`, giving its activations their new places.
    fn compact(&mut self, g: u64) {
        let Order::Arrival(groups) = &mut self.order else {
            return;
        };
        let Some(group) = groups.get_mut(&g) else {
            return;
        };
        group.slots.retain(Option::is_some);
        group.slots.shrink_to_fit();
        for (i, id) in group.oldest_first().enumerate() {
            if let Some(a) = self.by_id.get_mut(&id) {
                a.arrival = group.first + i as u64;
            }
        }
    }

    /// Gives back the room a wave of activations left unused. Done between runs, not as
    /// activations leave: an agenda that fills and drains within a run would otherwise
    /// shrink and grow its map again each time (Manners' agenda grows to thousands and
    /// drains every few firings; the regrowing was 1 % of its instructions).
    pub fn release_spare(&mut self) {
        self.by_id.release_spare();
    }

    /// CLIPS's activation time tag counter restarts at `(clear)`.
    pub fn restart_timetags(&mut self) {
        self.next_timetag = 0;
    }

    /// The id of the activation of `module`'s agenda that fires next.
    fn next_of(&self, module: ModuleId) -> Option<ActivationId> {
        match &self.order {
            Order::Arrival(groups) => {
                // Mostly the module's agenda comes first (always when MAIN is the only
                // module).
                let (_, group) = match groups.first_key_value() {
                    Some((g, group)) if g >> 32 == u64::from(module.0) => (g, group),
                    _ => module_groups(groups, module).next()?,
                };
                match self.strategy {
                    Strategy::Breadth => group.slots.front().copied().flatten(),
                    _ => group.slots.back().copied().flatten(),
                }
            }
            Order::Keys(keys) => {
                let key = match keys.first() {
                    Some(k) if k.group >> 32 == u64::from(module.0) => k,
                    _ => Agenda::module_keys(keys, module).next()?,
                };
                Some(ActivationId(key.id))
            }
        }
    }

    /// The activation of `module`'s agenda that fires next, removed from the agenda.
    pub fn pop(&mut self, module: ModuleId) -> Option<Activation> {
        let id = self.next_of(module)?;
        self.remove(id)
    }

    fn module_keys(
        keys: &BTreeSet<Key>,
        module: ModuleId,
    ) -> std::collections::btree_set::Range<'_, Key> {
        let start = Key::start_of(module);
        match module.0.checked_add(1) {
            Some(next) => keys.range(start..Key::start_of(ModuleId(next))),
            None => keys.range(start..),
        }
    }

    /// The ids of `module`'s agenda (every module's, module by module, for `None`), in
    /// firing order.
    fn ids_in_order(&self, module: Option<ModuleId>) -> Vec<ActivationId> {
        match &self.order {
            Order::Arrival(groups) => {
                let groups: Box<dyn Iterator<Item = (&u64, &Arrivals)>> = match module {
                    Some(m) => Box::new(module_groups(groups, m)),
                    None => Box::new(groups.iter()),
                };
                let mut ids = Vec::new();
                for (_, group) in groups {
                    match self.strategy {
                        Strategy::Breadth => ids.extend(group.oldest_first()),
                        _ => ids.extend(group.oldest_first().rev()),
                    }
                }
                ids
            }
            Order::Keys(keys) => match module {
                Some(m) => Agenda::module_keys(keys, m)
                    .map(|k| ActivationId(k.id))
                    .collect(),
                None => keys.iter().map(|k| ActivationId(k.id)).collect(),
            },
        }
    }

    /// `module`'s agenda, in firing order.
    pub fn of_module(&self, module: ModuleId) -> impl Iterator<Item = &Activation> {
        self.ids_in_order(Some(module))
            .into_iter()
            .map(|id| &self.by_id[&id])
    }

    /// Whether `module`'s agenda holds an activation.
    pub fn module_has_activations(&self, module: ModuleId) -> bool {
        self.next_of(module).is_some()
    }

    /// Every module's agenda, module by module.
    pub fn iter(&self) -> impl Iterator<Item = &Activation> {
        self.ids_in_order(None)
            .into_iter()
            .map(|id| &self.by_id[&id])
    }

    pub fn len(&self) -> usize {
        self.by_id.len()
    }

    pub fn is_empty(&self) -> bool {
        self.by_id.is_empty()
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
        let mut all: Vec<Activation> = std::mem::take(&mut self.by_id).into_values().collect();
        // Arrival order is time tag order: every activation goes back newer than the ones
        // before it in its group.
        all.sort_unstable_by_key(|a| a.timetag);
        self.order = Order::for_strategy(self.strategy);
        for mut a in all {
            if let Some(s) = salience(&a) {
                a.salience = s;
            }
            self.insert(a);
        }
    }

    pub fn clear(&mut self) {
        self.order = Order::for_strategy(self.strategy);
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

#[cfg(test)]
mod tests {
    use super::*;

    fn new(agenda: &mut Agenda, module: u16, salience: i64) -> ActivationId {
        agenda.add(NewActivation {
            net: NetId::for_test(0),
            token: TokenId::for_test(0),
            rule: std::sync::Arc::from("r"),
            module: ModuleId(module),
            salience,
            fact_timetags: Vec::new(),
            complexity: 0,
            random_id: 0,
        })
    }

    fn ids(agenda: &Agenda) -> Vec<u64> {
        agenda.iter().map(|a| a.id.0).collect()
    }

    /// The firing order by the strategy's keys, the way the tree strategies keep it.
    fn by_keys(agenda: &Agenda) -> Vec<u64> {
        let mut keys: Vec<Key> = agenda
            .by_id
            .values()
            .map(|a| Key::of(agenda.strategy, a))
            .collect();
        keys.sort();
        keys.iter().map(|k| k.id).collect()
    }

    #[test]
    fn depth_and_breadth_fire_by_arrival_within_salience() {
        let mut agenda = Agenda::default();
        for salience in [0, 10, 0, 10, 0] {
            new(&mut agenda, 0, salience);
        }
        assert_eq!(ids(&agenda), vec![4, 2, 5, 3, 1]);
        assert_eq!(ids(&agenda), by_keys(&agenda));
        agenda.set_strategy(Strategy::Breadth, |_| Vec::new());
        assert_eq!(ids(&agenda), vec![2, 4, 1, 3, 5]);
        assert_eq!(ids(&agenda), by_keys(&agenda));
        let popped: Vec<u64> = std::iter::from_fn(|| agenda.pop(ModuleId(0)))
            .map(|a| a.id.0)
            .collect();
        assert_eq!(popped, vec![2, 4, 1, 3, 5]);
        assert!(agenda.is_empty());
    }

    #[test]
    fn removals_anywhere_and_compaction_keep_the_order() {
        let mut agenda = Agenda::default();
        let made: Vec<ActivationId> = (0..300).map(|_| new(&mut agenda, 0, 0)).collect();
        // Keep the first, the last and every tenth: the queue compacts on the way.
        for (i, id) in made.iter().enumerate() {
            if i % 10 != 0 && i != 299 {
                assert!(agenda.remove(*id).is_some());
            }
        }
        let Order::Arrival(groups) = &agenda.order else {
            panic!("depth keeps arrival queues");
        };
        let queue = groups.values().next().expect("one group");
        assert_eq!(queue.live, 31);
        // Compacted when three quarters of its 300 slots had emptied (74 left then).
        assert!(
            queue.slots.len() < 100,
            "not compacted: {} slots",
            queue.slots.len()
        );
        new(&mut agenda, 0, 0);
        let mut expected: Vec<u64> = (1..=300)
            .filter(|i| (i - 1) % 10 == 0 || *i == 300)
            .collect();
        expected.push(301);
        expected.reverse();
        assert_eq!(ids(&agenda), expected);
        assert_eq!(ids(&agenda), by_keys(&agenda));
        // An activation told its new place after compaction leaves from it.
        assert!(agenda.remove(ActivationId(151)).is_some());
        expected.retain(|&i| i != 151);
        assert_eq!(ids(&agenda), expected);
        assert!(agenda.remove(ActivationId(151)).is_none());
    }

    #[test]
    fn each_module_fires_its_own_and_strategies_round_trip() {
        let mut agenda = Agenda::default();
        for (module, salience) in [(1, 0), (0, 5), (1, 7), (0, 5), (1, 0)] {
            new(&mut agenda, module, salience);
        }
        assert!(agenda.module_has_activations(ModuleId(1)));
        assert!(!agenda.module_has_activations(ModuleId(2)));
        let of_one: Vec<u64> = agenda.of_module(ModuleId(1)).map(|a| a.id.0).collect();
        assert_eq!(of_one, vec![3, 5, 1]);
        for strategy in [
            Strategy::Lex,
            Strategy::Breadth,
            Strategy::Random,
            Strategy::Depth,
        ] {
            agenda.set_strategy(strategy, |_| Vec::new());
            assert_eq!(ids(&agenda), by_keys(&agenda), "{}", strategy.name());
        }
        assert_eq!(agenda.pop(ModuleId(1)).map(|a| a.id.0), Some(3));
        assert_eq!(agenda.pop(ModuleId(0)).map(|a| a.id.0), Some(4));
        // A salience change re-sorts: activation 1 now comes first in its module.
        agenda.reorder(|a| (a.id.0 == 1).then_some(20));
        let of_one: Vec<u64> = agenda.of_module(ModuleId(1)).map(|a| a.id.0).collect();
        assert_eq!(of_one, vec![1, 5]);
        agenda.clear();
        assert!(agenda.is_empty() && agenda.pop(ModuleId(0)).is_none());
    }
}
