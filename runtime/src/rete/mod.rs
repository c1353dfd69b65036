//! The matcher, a Rete network organised as CLIPS organises its own, so that activations are
//! created in CLIPS's order (docs/research/clips-activation-order.md):
//!
//! * **Alpha memories** hold the matches of facts against single patterns, shared by every
//!   identical pattern; oldest match first.
//! * **Joins** form a tree: rules share the joins of a common prefix of conditional elements.
//!   Each join keeps the partial matches (tokens) that passed it; a token refers to its parent
//!   token and to one alpha match, never to copies of facts.
//! * Every list of successors (a join's children, an alpha memory's entry joins) is newest
//!   first; a left memory is walked newest token first, an alpha memory oldest match first.
//!
//! The root token (no CE matched yet) feeds every rule's first join, so rules whose left-hand
//! side starts with `not` or `test`, or is empty, are matched like any other.

mod activate;
mod activation;
mod alpha_index;
mod build;
pub mod compile;
mod index;
mod list;
pub mod matches;
mod order;
pub mod pattern;
mod pattern_tree;
mod retract;
mod slots;
#[cfg(test)]
mod tests;

use crate::agenda::{ActivationId, Agenda};
use crate::env::Environment;
use crate::eval::Frame;
use crate::facts::{Fact, FactId};
use crate::modules::ModuleId;
use crate::spare::ReleaseSpare;
use crate::value::Value;
use clipsx_lang::ast::{Expr, Term, TermKind};
use compile::{AlphaPattern, JoinTest, PatternStep};
use index::{IndexKey, LeftIndex, StepIndex};
use list::{Link, List, Member};
use order::InsertionOrder;
use rustc_hash::FxHashMap;
use slots::Slots;
use smallvec::SmallVec;
use std::sync::Arc;

macro_rules! id_type {
    ($($name:ident),*) => {$(
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub struct $name(u32);
        impl $name {
            pub fn index(self) -> usize {
                self.0 as usize
            }

            /// An id made up by a test outside the matcher.
            #[cfg(test)]
            pub(crate) fn for_test(index: u32) -> $name {
                $name(index)
            }
        }
    )*};
}

id_type!(AlphaId, JoinId, NetId, TokenId, MatchId);

/// The largest candidate list (in ids) kept for reuse.
const SPARE_LIST_ROOM: usize = 4096;

/// One match of a fact against an alpha pattern.
struct AlphaMatch {
    /// `source`'s id, beside it for the many places that need no more (no pointer to follow).
    fact: FactId,
    /// The fact as it matched (a modified fact matches anew, as another `Fact`): its free
    /// slots are this match's captures from [`AlphaPattern::free_from`] on, and its time
    /// tag the match's.
    source: Arc<Fact>,
    /// The values of the slots the pattern tests, in capture order.
    captures: Arc<[Value]>,
    alpha: AlphaId,
    /// Its place in its alpha memory.
    in_alpha: Link,
    /// Being retracted: out of its memory, kept until the tokens built on it are gone.
    dying: bool,
    /// Tokens built on this match, oldest first.
    tokens: List<OfMatch>,
    /// (token, join) pairs whose not/exists join this match satisfies, oldest first. A set,
    /// not a list: a fact can block thousands of tokens, and each leaves on its own.
    /// Boxed, made the first time: most matches block nothing.
    blocking: Option<Box<InsertionOrder<(TokenId, JoinId)>>>,
    /// The equality indexes of joins this match is filed in, with its key there.
    filed: SmallVec<[(JoinId, IndexKey); 2]>,
}

impl AlphaMatch {
    /// The value at capture `c` (see [`captured`]).
    #[inline]
    fn capture(&self, c: usize) -> &Value {
        captured(&self.captures, &self.source, c)
    }
}

/// The value at capture `c` of a match that recorded `values` from `fact`: a tested slot's,
/// recorded when the fact matched, or a free slot's, read from the fact (free slot `s` is
/// capture `free_from + s`, and a match records exactly `free_from` values).
#[inline]
fn captured<'a>(values: &'a [Value], fact: &'a Fact, c: usize) -> &'a Value {
    match values.get(c) {
        Some(v) => v,
        None => &fact.fields[c - values.len()],
    }
}

struct Alpha {
    pattern: Arc<AlphaPattern>,
    /// Alphas whose patterns CLIPS would test with one pattern node share a group.
    group: usize,
    /// Oldest first.
    matches: List<InAlpha>,
    /// The joins fed by this memory, newest first.
    entries: Vec<JoinId>,
}

/// What a join does. Two joins under one parent with equal kinds (and alpha memories) are
/// the same join, so rules share it.
#[derive(PartialEq)]
enum JoinKind {
    Positive(PatternStep),
    Not(PatternStep),
    Exists(PatternStep),
    Test(Expr),
    /// Closes a negated conjunction: its right input is the sub-chain ending at `last`. With
    /// `exists`, CLIPS's exists conjunction: it passes while the sub-chain has a complete
    /// match instead.
    NotAll {
        exists: bool,
    },
}

impl JoinKind {
    /// The pattern a positive, not or exists join matches.
    fn pattern(&self) -> Option<&PatternStep> {
        match self {
            JoinKind::Positive(p) | JoinKind::Not(p) | JoinKind::Exists(p) => Some(p),
            JoinKind::Test(_) | JoinKind::NotAll { .. } => None,
        }
    }

    fn shape(&self) -> JoinShape {
        match self {
            JoinKind::Positive(_) => JoinShape::Positive,
            JoinKind::Not(_) => JoinShape::Not,
            JoinKind::Exists(_) => JoinShape::Exists,
            JoinKind::Test(_) | JoinKind::NotAll { .. } => JoinShape::Other,
        }
    }
}

/// Which kind a join is, without its pattern: what activating it branches on while the
/// network is changed. (Holding the kind itself across the change takes a count of its
/// `Arc`, and the two atomic operations were a tenth of Manners-128's time.)
#[derive(Clone, Copy, PartialEq)]
enum JoinShape {
    Positive,
    Not,
    Exists,
    /// A test or the close of a negated conjunction.
    Other,
}

/// Where a join sends the tokens that pass it.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Child {
    Join(JoinId),
    /// A rule's terminal: an activation per token.
    Terminal(NetId),
    /// The end of a negated conjunction's sub-chain: the token blocks its owner at this
    /// closing join.
    Closes(JoinId),
}

struct Join {
    parent: Option<JoinId>,
    kind: Arc<JoinKind>,
    alpha: Option<AlphaId>,
    /// Newest first.
    children: Vec<Child>,
    /// Tokens that passed this join, oldest first.
    memory: List<InMemory>,
    /// Alpha matches by the values of the join's equality tests' captures.
    index: Option<StepIndex>,
    /// The parent's tokens by the values of the equality tests' earlier variables, so a new
    /// alpha match finds its partners directly (none for first joins, fed by the root).
    left_index: Option<LeftIndex>,
    /// Where each equality test's earlier variable is bound (by the test's position in the
    /// pattern's join tests), resolved when the join is made.
    sources: Vec<Option<VarSource>>,
    /// Where each of the equality index's earlier variables is bound, in the index's order.
    index_sources: Vec<Option<VarSource>>,
    /// No live rule needs it any more: it is out of every successor list and holds nothing
    /// (its id stays, so the arena's other ids keep their meaning).
    pruned: bool,
    /// A `test` that opens a `not (and ...)`: a join of its own, whose partial matches hold
    /// a `*` for it, as a leading `test`'s do.
    opens_group: bool,
    /// A leading `not` or `not (and ...)` between the two halves of a reset (CLIPS marks
    /// its parent): for the root, it neither passes when its matches go nor counts the
    /// complete matches of its sub-chain, until the reset primes it again.
    unprimed: bool,
}

/// Where an earlier variable's value is found: the ancestor join that binds it, and which of
/// that join's captures (or the fact address) holds it. Reading it walks the token chain by
/// join id, never by variable name.
#[derive(Clone, Copy, Debug)]
struct VarSource {
    join: JoinId,
    capture: Option<usize>,
}

/// What a token made, in the order [`Environment::remove_descendants`] takes it away.
enum Made {
    Token(TokenId),
    Activation(ActivationId),
}

/// A partial match: the root, or a join passed on top of its parent token.
struct Token {
    parent: Option<TokenId>,
    join: Option<JoinId>,
    matched: Option<MatchId>,
    /// The tokens made from this one, oldest first.
    children: List<Siblings>,
    /// Its places in its parent's children, its join's memory and its alpha match's tokens.
    sibling: Link,
    in_memory: Link,
    of_match: Link,
    /// Being removed: out of every list, its slot kept (so that its number is not handed
    /// out again) until its descendants are gone.
    dying: bool,
    /// What not, exists and negated conjunctions hold about this token, made the first time
    /// one does (most tokens pass their negations unblocked, or meet none).
    negations: Option<Box<Negations>>,
    activations: SmallVec<[ActivationId; 1]>,
    /// The left indexes this token is filed in, with its key there.
    indexed: SmallVec<[(JoinId, IndexKey); 1]>,
}

/// A token's part in not, exists and negated conjunctions.
#[derive(Default)]
struct Negations {
    /// At each not, exists or negated-conjunction join below the token: how many matches (or
    /// complete sub-chain matches) satisfy it there; a join not listed counts none.
    counts: SmallVec<[(JoinId, u32); 1]>,
    /// The not/exists matches counted for the token, with their join.
    blocked_by: SmallVec<[(MatchId, JoinId); 1]>,
    /// A complete match of a negated conjunction's sub-chain blocks (owner, closing join);
    /// when a shared sub-chain closes several, the others are in
    /// [`Matcher::more_counts_for`].
    counts_for: Option<(TokenId, JoinId)>,
}

/// The kinds of [`list`] the matcher keeps: a token among its parent's children, in its
/// join's memory, among its alpha match's tokens; an alpha match in its alpha memory.
struct Siblings;
struct InMemory;
struct OfMatch;
struct InAlpha;

macro_rules! member {
    ($record:ty, $kind:ty, $field:ident) => {
        impl Member<$kind> for $record {
            fn link(&self) -> &Link {
                &self.$field
            }
            fn link_mut(&mut self) -> &mut Link {
                &mut self.$field
            }
        }
    };
}

member!(Token, Siblings, sibling);
member!(Token, InMemory, in_memory);
member!(Token, OfMatch, of_match);
member!(AlphaMatch, InAlpha, in_alpha);

impl Token {
    /// A token that passed `join` on top of `parent` (with `matched`, for a positive join).
    fn new(parent: Option<TokenId>, join: Option<JoinId>, matched: Option<MatchId>) -> Token {
        Token {
            parent,
            join,
            matched,
            children: List::default(),
            sibling: Link::default(),
            in_memory: Link::default(),
            of_match: Link::default(),
            dying: false,
            negations: None,
            activations: SmallVec::new(),
            indexed: SmallVec::new(),
        }
    }
}

/// One rule disjunct.
pub struct Net {
    /// How many joins, from the first, the rule's `logical` CEs span (0: none).
    pub logical: usize,
    /// The rule's key (`MOD::name` outside MAIN).
    pub rule: Arc<str>,
    /// Its module: the agenda its activations go on.
    pub module: ModuleId,
    /// `(declare (auto-focus TRUE))`: an activation focuses the module.
    pub auto_focus: bool,
    pub salience: i64,
    /// The salience expression, when it is not a constant (dynamic salience).
    pub salience_expr: Option<Arc<Expr>>,
    pub complexity: u32,
    pub actions: Arc<Vec<Expr>>,
    /// The rule's variables as written, with the names the plan gave them (`None`: the
    /// written ones): the actions see the written names.
    pub vars: Option<Vec<(compile::VarName, compile::VarName)>>,
    /// The join the terminal hangs from (`None`: the root).
    last: Option<JoinId>,
    removed: bool,
    /// The complete matches the terminal was primed with, in the order they were copied
    /// (CLIPS's terminal holds them reversed, after the later ones: see `terminal_walk`).
    primed: Vec<TokenId>,
}

/// What a rule's disjuncts share: everything but their conditions.
pub(crate) struct RuleHead {
    pub rule: Arc<str>,
    pub module: ModuleId,
    pub salience: i64,
    pub salience_expr: Option<Arc<Expr>>,
    pub auto_focus: bool,
    pub actions: Arc<Vec<Expr>>,
}

/// What a pattern must agree with to share an alpha memory: the tests the memory was made
/// for (before widening) and the equality tests its matches are hashed by (CLIPS hashes a
/// pattern node's memory by the variables it unifies with earlier patterns, so the same
/// tests hashed differently are another node).
struct AlphaKey {
    tests: AlphaPattern,
    unified: Vec<JoinTest>,
    alpha: AlphaId,
}

pub struct Matcher {
    alphas: Vec<Alpha>,
    /// Alpha memories by [`AlphaPattern::tests_hash`] and their equality tests.
    alpha_by_pattern: FxHashMap<u64, Vec<AlphaKey>>,
    alphas_by_relation: FxHashMap<String, alpha_index::RelationAlphas>,
    /// Pattern-node groups by signature, numbered in creation order.
    groups: FxHashMap<String, usize>,
    /// Where each group stands in CLIPS's walk of its pattern tree.
    pattern_tree: pattern_tree::PatternTree,
    matches: Slots<AlphaMatch>,
    matches_by_fact: FxHashMap<FactId, Vec<MatchId>>,
    joins: Vec<Join>,
    /// The root's children: first joins and the terminals of rules without CEs.
    root_children: Vec<Child>,
    tokens: Slots<Token>,
    root: TokenId,
    pub(crate) nets: Vec<Net>,
    /// The disjuncts of each rule, by rule key.
    nets_by_rule: FxHashMap<Arc<str>, Vec<NetId>>,
    pub(crate) agenda: Agenda,
    /// While subtrees are dropped wholesale (reset, rule removal), negated conjunctions that
    /// lose their matches do not pass again.
    dropping: bool,
    /// How many `run`s are under way (one, unless actions run rules). While one is, the left
    /// indexes keep the room they grew to (see [`Matcher::runs_ended`]).
    runs: u32,
    /// Emptied candidate lists, reused so that a join activation allocates none (activations
    /// nest, so there is one list per level in use).
    spare_matches: Vec<Vec<MatchId>>,
    spare_tokens: Vec<Vec<TokenId>>,
    /// The (owner, closing join) pairs a sub-chain's complete match counts for besides its
    /// token's `counts_for`: a sub-chain shared by several conjunctions (rare, so kept out of
    /// every token).
    more_counts_for: FxHashMap<TokenId, Vec<(TokenId, JoinId)>>,
    /// The successors a token was copied to after it was made, oldest copy first: a rule
    /// defined later primed them from it (CLIPS's incremental reset), so those copies are
    /// newer than the ones made with the token, and CLIPS deletes them first. Only tokens
    /// below the root (whose children are never removed together) are recorded.
    late_copies: FxHashMap<TokenId, SmallVec<[Child; 2]>>,
    /// The joins made as CLIPS's logical join of a rule (the one right after its logical
    /// CEs), which decides what they may share (see `build.rs`).
    logical_joins: rustc_hash::FxHashSet<JoinId>,
}

impl Default for Matcher {
    fn default() -> Matcher {
        let root = Token::new(None, None, None);
        let mut tokens = Slots::default();
        let root = TokenId(tokens.insert(root));
        Matcher {
            alphas: Vec::new(),
            alpha_by_pattern: FxHashMap::default(),
            alphas_by_relation: FxHashMap::default(),
            groups: FxHashMap::default(),
            pattern_tree: Default::default(),
            matches: Slots::default(),
            matches_by_fact: FxHashMap::default(),
            joins: Vec::new(),
            root_children: Vec::new(),
            tokens,
            root,
            nets: Vec::new(),
            nets_by_rule: FxHashMap::default(),
            agenda: Agenda::default(),
            dropping: false,
            runs: 0,
            spare_matches: Vec::new(),
            spare_tokens: Vec::new(),
            more_counts_for: FxHashMap::default(),
            late_copies: FxHashMap::default(),
            logical_joins: Default::default(),
        }
    }
}

impl Matcher {
    fn token(&self, id: TokenId) -> &Token {
        self.tokens.get(id.0).expect("live token")
    }

    fn token_mut(&mut self, id: TokenId) -> &mut Token {
        self.tokens.get_mut(id.0).expect("live token")
    }

    /// The tokens made from `parent` that passed join `j`, oldest first.
    fn tokens_at(
        &self,
        parent: TokenId,
        j: JoinId,
    ) -> impl DoubleEndedIterator<Item = TokenId> + '_ {
        self.children(parent)
            .filter(move |t| self.token(*t).join == Some(j))
    }

    /// The tokens made from `parent`, oldest first.
    fn children(&self, parent: TokenId) -> impl DoubleEndedIterator<Item = TokenId> + '_ {
        self.token(parent).children.iter(&self.tokens).map(TokenId)
    }

    /// The tokens in join `j`'s memory, oldest first.
    fn memory(&self, j: JoinId) -> impl DoubleEndedIterator<Item = TokenId> + '_ {
        self.joins[j.index()].memory.iter(&self.tokens).map(TokenId)
    }

    /// The matches in alpha memory `a`, oldest first.
    fn alpha_matches(&self, a: AlphaId) -> impl DoubleEndedIterator<Item = MatchId> + '_ {
        self.alphas[a.index()]
            .matches
            .iter(&self.matches)
            .map(MatchId)
    }

    /// The tokens built on alpha match `m`, oldest first.
    fn tokens_of_match(&self, m: MatchId) -> impl DoubleEndedIterator<Item = TokenId> + '_ {
        self.alpha_match(m).tokens.iter(&self.tokens).map(TokenId)
    }

    /// How many matches satisfy `token` at the not/exists/conjunction join `j` (0 if none
    /// were counted).
    fn count(&self, token: TokenId, j: JoinId) -> u32 {
        let Some(n) = &self.token(token).negations else {
            return 0;
        };
        n.counts
            .iter()
            .find(|(c, _)| *c == j)
            .map_or(0, |(_, n)| *n)
    }

    /// Sets the count of `token` at join `j` (a count of 0 needs no record).
    fn set_count(&mut self, token: TokenId, j: JoinId, n: u32) {
        if n > 0 || self.token(token).negations.is_some() {
            *self.count_mut(token, j) = n;
        }
    }

    /// `token`'s negation records, made if it had none.
    fn negations_mut(&mut self, token: TokenId) -> &mut Negations {
        self.token_mut(token)
            .negations
            .get_or_insert_with(Box::default)
    }

    /// The count of `token` at join `j`, made 0 if there was none.
    fn count_mut(&mut self, token: TokenId, j: JoinId) -> &mut u32 {
        let counts = &mut self.negations_mut(token).counts;
        let at = match counts.iter().position(|(c, _)| *c == j) {
            Some(at) => at,
            None => {
                counts.push((j, 0));
                counts.len() - 1
            }
        };
        &mut counts[at].1
    }

    /// Token `token` (not the root) was just copied to the new successor `to` of its join.
    fn copied_late(&mut self, token: TokenId, to: Child) {
        self.late_copies.entry(token).or_default().push(to);
    }

    /// The last join of the sub-chain that the closing join `close` closes.
    fn sub_chain_end(&self, close: JoinId) -> Option<JoinId> {
        (0..self.joins.len()).map(|i| JoinId(i as u32)).find(|&j| {
            self.joins[j.index()]
                .children
                .contains(&Child::Closes(close))
        })
    }

    /// Whether partial match `id` still exists (a logical support may have gone).
    pub(crate) fn holds(&self, id: TokenId) -> bool {
        self.live(id)
    }

    fn live(&self, id: TokenId) -> bool {
        self.tokens.get(id.0).is_some_and(|t| !t.dying)
    }

    /// Whether alpha match `id` still exists (it is not being retracted).
    fn match_live(&self, id: MatchId) -> bool {
        self.matches.get(id.0).is_some_and(|m| !m.dying)
    }

    fn alpha_match(&self, id: MatchId) -> &AlphaMatch {
        self.matches.get(id.0).expect("live match")
    }

    /// The key hash of a pattern with these equality join tests.
    fn alpha_key_hash(pattern: &AlphaPattern, unified: &[JoinTest]) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut h = rustc_hash::FxHasher::default();
        pattern.tests_hash().hash(&mut h);
        for test in unified {
            if let JoinTest::Equal { capture, var, .. } = test {
                (capture, var).hash(&mut h);
            }
        }
        h.finish()
    }

    /// The alpha memory of a pattern with the same tests and equality join tests.
    fn find_alpha(&self, pattern: &AlphaPattern, unified: &[JoinTest]) -> Option<AlphaId> {
        let hash = Self::alpha_key_hash(pattern, unified);
        self.alpha_by_pattern
            .get(&hash)?
            .iter()
            .find(|k| k.tests.same_tests(pattern) && k.unified == unified)
            .map(|k| k.alpha)
    }

    /// A new alpha memory for `pattern` (whose memory is hashed by the equality join tests
    /// `unified`; identical patterns share one, see [`Matcher::find_alpha`]). `group` is
    /// the path of the CLIPS pattern node it stands for (see [`pattern_tree`]).
    fn new_alpha(
        &mut self,
        pattern: &AlphaPattern,
        unified: Vec<JoinTest>,
        group: Vec<String>,
    ) -> AlphaId {
        let id = AlphaId(self.alphas.len() as u32);
        let next_group = self.groups.len();
        let signature = group.concat();
        let group = match self.groups.get(&signature) {
            Some(&g) => g,
            None => {
                self.groups.insert(signature, next_group);
                self.pattern_tree.add(group);
                next_group
            }
        };
        self.alphas.push(Alpha {
            pattern: Arc::new(pattern.clone()),
            group,
            matches: List::default(),
            entries: Vec::new(),
        });
        let hash = Self::alpha_key_hash(pattern, &unified);
        self.alpha_by_pattern
            .entry(hash)
            .or_default()
            .push(AlphaKey {
                tests: pattern.clone(),
                unified,
                alpha: id,
            });
        self.alphas_by_relation
            .entry(pattern.relation.clone())
            .or_default()
            .add(id);
        id
    }

    fn children_of(&mut self, parent: Option<JoinId>) -> &mut Vec<Child> {
        match parent {
            Some(j) => &mut self.joins[j.index()].children,
            None => &mut self.root_children,
        }
    }

    /// The join `kind` under `parent`: an existing one when `share` and one is the same,
    /// else a new one put first among the parent's children (or at position `at`).
    fn join_for(
        &mut self,
        parent: Option<JoinId>,
        kind: JoinKind,
        alpha: Option<AlphaId>,
        share: bool,
        at: Option<usize>,
    ) -> (JoinId, bool) {
        if share && !matches!(kind, JoinKind::NotAll { .. }) {
            // The newest matching child is reused.
            let children = match parent {
                Some(p) => &self.joins[p.index()].children,
                None => &self.root_children,
            };
            let same = children.iter().find_map(|c| match c {
                Child::Join(j) => {
                    let join = &self.joins[j.index()];
                    (join.alpha == alpha && *join.kind == kind).then_some(*j)
                }
                _ => None,
            });
            if let Some(j) = same {
                return (j, false);
            }
        }
        let index = match &kind {
            JoinKind::Positive(p) | JoinKind::Not(p) | JoinKind::Exists(p) => {
                StepIndex::for_pattern(p)
            }
            _ => None,
        };
        let left_index = match (&index, parent) {
            (Some(_), Some(_)) => Some(LeftIndex::default()),
            _ => None,
        };
        let (sources, index_sources) = match &kind {
            JoinKind::Positive(p) | JoinKind::Not(p) | JoinKind::Exists(p) => (
                p.joins
                    .iter()
                    .map(|t| match t {
                        JoinTest::Equal { var, .. } => self.resolve(parent, var),
                        _ => None,
                    })
                    .collect(),
                index.as_ref().map_or_else(Vec::new, |ix| {
                    ix.vars.iter().map(|v| self.resolve(parent, v)).collect()
                }),
            ),
            _ => (Vec::new(), Vec::new()),
        };
        let id = JoinId(self.joins.len() as u32);
        self.joins.push(Join {
            parent,
            kind: Arc::new(kind),
            alpha,
            children: Vec::new(),
            memory: List::default(),
            index,
            left_index,
            sources,
            index_sources,
            pruned: false,
            opens_group: false,
            unprimed: false,
        });
        let children = self.children_of(parent);
        let at = at.unwrap_or(0).min(children.len());
        children.insert(at, Child::Join(id));
        if let Some(a) = alpha {
            self.alphas[a.index()].entries.insert(0, id);
            let existing: Vec<MatchId> = self.alpha_matches(a).collect();
            for m in existing {
                self.index_insert(id, m);
            }
        }
        (id, true)
    }

    /// The nearest join above `parent` (inclusive) that binds `var`, as `binding` finds it.
    fn resolve(&self, parent: Option<JoinId>, var: &str) -> Option<VarSource> {
        let mut current = parent;
        while let Some(j) = current {
            let join = &self.joins[j.index()];
            if let JoinKind::Positive(p) = &*join.kind {
                if p.address.as_deref() == Some(var) {
                    return Some(VarSource {
                        join: j,
                        capture: None,
                    });
                }
                if let Some((_, c)) = p.binds.iter().find(|(n, _)| &**n == var) {
                    return Some(VarSource {
                        join: j,
                        capture: Some(*c),
                    });
                }
            }
            current = join.parent;
        }
        None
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
