//! Equality indexes of a join: its alpha matches and its parent's tokens filed by the values
//! of *every* equality test between the pattern and earlier variables, so a token finds the
//! matches that agree with it on all of them (and a match the tokens) without scanning.
//!
//! A key is the hash of those values, not the values: two different value tuples may share a
//! bucket, which is harmless because every candidate still goes through the join's tests. A
//! bucket keeps insertion order, so walking it visits the same items, in the same order, as
//! walking the whole memory and skipping the ones that fail.

use super::compile::{JoinTest, PatternStep};
use super::order::InsertionOrder;
use super::{AlphaId, AlphaMatch, JoinId, MatchId, Matcher, TokenId, VarSource};
use crate::env::Environment;
use crate::spare::ReleaseSpare;
use crate::value::Value;
use rustc_hash::{FxHashMap, FxHasher};
use smallvec::SmallVec;
use std::hash::Hasher;

/// The hash of the values an equality index files an item under.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(super) struct IndexKey(u64);

/// Builds an [`IndexKey`] from the values, in the index's order.
struct KeyHasher(FxHasher);

impl KeyHasher {
    fn new() -> KeyHasher {
        KeyHasher(FxHasher::default())
    }

    fn add(&mut self, value: &Value) {
        value.hash_into(&mut self.0);
    }

    fn key(self) -> IndexKey {
        IndexKey(self.0.finish())
    }
}

/// A join's alpha matches by the values they captured for its equality tests.
pub(super) struct StepIndex {
    /// The captures of the join's pattern that the tests compare, in test order.
    pub(super) captures: Vec<usize>,
    /// The earlier variable each of those captures is compared with.
    pub(super) vars: Vec<String>,
    by_key: FxHashMap<IndexKey, InsertionOrder<MatchId>>,
}

/// A join's left memory (its parent's tokens) by the values of the earlier variables its
/// equality tests read.
#[derive(Default)]
pub(super) struct LeftIndex {
    by_key: FxHashMap<IndexKey, InsertionOrder<TokenId>>,
}

impl StepIndex {
    /// The index of a pattern with at least one (non-negated) equality test.
    pub(super) fn for_pattern(p: &PatternStep) -> Option<StepIndex> {
        let (captures, vars): (Vec<usize>, Vec<String>) = p
            .joins
            .iter()
            .filter_map(|j| match j {
                JoinTest::Equal {
                    capture,
                    var,
                    negated: false,
                } => Some((*capture, var.clone())),
                _ => None,
            })
            .unzip();
        if captures.is_empty() {
            return None;
        }
        Some(StepIndex {
            captures,
            vars,
            by_key: FxHashMap::default(),
        })
    }

    /// An index on no values: every match in one bucket, in memory order. It gives a join
    /// the left index (a left memory of its own order) that a hashed join has.
    pub(super) fn unkeyed() -> StepIndex {
        StepIndex {
            captures: Vec::new(),
            vars: Vec::new(),
            by_key: FxHashMap::default(),
        }
    }

    /// The key of alpha match `record`.
    pub(super) fn key_of(&self, record: &AlphaMatch) -> IndexKey {
        let mut h = KeyHasher::new();
        for &c in &self.captures {
            h.add(record.capture(c));
        }
        h.key()
    }

    /// The matches filed under `key`, oldest first.
    pub(super) fn bucket(&self, key: IndexKey) -> Option<&InsertionOrder<MatchId>> {
        self.by_key.get(&key)
    }
}

impl LeftIndex {
    /// How many keys the index has room for.
    #[cfg(test)]
    pub(super) fn capacity(&self) -> usize {
        self.by_key.capacity()
    }

    /// The tokens filed under `key`, oldest first.
    pub(super) fn bucket(&self, key: IndexKey) -> Option<&InsertionOrder<TokenId>> {
        self.by_key.get(&key)
    }
}

/// Takes `item` out of its bucket, dropping the bucket when it empties; with `release`, the
/// map gives back its spare room once it is mostly empty.
fn unfile<T: Copy + Eq + std::hash::Hash>(
    by_key: &mut FxHashMap<IndexKey, InsertionOrder<T>>,
    key: IndexKey,
    item: T,
    release: bool,
) {
    if let Some(set) = by_key.get_mut(&key) {
        set.remove(item);
        if set.is_empty() {
            by_key.remove(&key);
            if release {
                by_key.release_spare();
            }
        }
    }
}

impl Matcher {
    /// Files alpha match `m` in join `join`'s equality index, if it has one (a join made
    /// after the match was).
    pub(super) fn index_insert(&mut self, join: JoinId, m: MatchId) {
        let (Some(ix), Some(record)) = (&self.joins[join.index()].index, self.matches.get(m.0))
        else {
            return;
        };
        let key = ix.key_of(record);
        if let Some(ix) = self.joins[join.index()].index.as_mut() {
            ix.by_key.entry(key).or_default().push(m);
        }
        if let Some(record) = self.matches.get_mut(m.0) {
            record.filed.push((join, key));
        }
    }

    /// Files a new alpha match in the equality index of every join its alpha memory feeds,
    /// and records where, so that meeting those joins' left indexes and leaving them hash
    /// nothing again. Joins fed by one alpha memory mostly index the same captures, so a key
    /// is hashed again only when the captures differ.
    pub(super) fn file_match(&mut self, alpha: AlphaId, m: MatchId) {
        let record = self.matches.get(m.0).expect("live match");
        let mut filed: SmallVec<[(JoinId, IndexKey); 2]> = SmallVec::new();
        let entries = &self.alphas[alpha.index()].entries;
        for &j in entries {
            let Some(ix) = self.joins[j.index()].index.as_ref() else {
                continue;
            };
            let same_as_last = filed.last().and_then(|&(prev, key)| {
                let prev = self.joins[prev.index()].index.as_ref()?;
                (prev.captures == ix.captures).then_some(key)
            });
            let key = same_as_last.unwrap_or_else(|| ix.key_of(record));
            filed.push((j, key));
        }
        for &(j, key) in &filed {
            let ix = self.joins[j.index()].index.as_mut().expect("filed above");
            ix.by_key.entry(key).or_default().push(m);
        }
        self.matches.get_mut(m.0).expect("live match").filed = filed;
    }

    /// Takes alpha match `m` out of every equality index it was filed in (a pruned join has
    /// none left).
    pub(super) fn unfile_match(&mut self, m: MatchId) {
        let record = self.matches.get_mut(m.0).expect("live match");
        for (j, key) in std::mem::take(&mut record.filed) {
            if let Some(ix) = self.joins[j.index()].index.as_mut() {
                unfile(&mut ix.by_key, key, m, true);
            }
        }
    }

    /// The key alpha match `m` was filed under in join `j`'s equality index.
    pub(super) fn filed_key(&self, j: JoinId, m: MatchId) -> Option<IndexKey> {
        let record = self.alpha_match(m);
        let filed = record
            .filed
            .iter()
            .find(|(c, _)| *c == j)
            .map(|&(_, key)| key);
        filed.or_else(|| {
            let ix = self.joins[j.index()].index.as_ref()?;
            Some(ix.key_of(record))
        })
    }
}

impl Environment {
    /// The key under which `token` (of join `j`'s parent) meets `j`'s equality index: the
    /// values its chain binds for the earlier variables, or `None` when one is unbound.
    pub(super) fn token_key(
        &self,
        token: TokenId,
        sources: &[Option<VarSource>],
    ) -> Option<IndexKey> {
        let mut h = KeyHasher::new();
        for &source in sources {
            self.with_binding(token, source, |v| h.add(v))?;
        }
        Some(h.key())
    }

    /// Files `token` (of `c`'s parent) in join `c`'s left index, if it has one.
    pub(super) fn file_in_left_index(&mut self, c: JoinId, token: TokenId) {
        let join = &self.matcher.joins[c.index()];
        if join.left_index.is_none() {
            return;
        }
        if let Some(key) = self.token_key(token, &join.index_sources) {
            if let Some(ix) = self.matcher.joins[c.index()].left_index.as_mut() {
                ix.by_key.entry(key).or_default().push(token);
            }
            self.matcher.token_mut(token).indexed.push((c, key));
        }
    }

    /// Takes a removed token out of the left indexes it was filed in.
    pub(super) fn left_index_remove(&mut self, id: TokenId, indexed: &[(JoinId, IndexKey)]) {
        // During a run the tokens of a join come and go in waves (Manners-128 empties and
        // refills the same indexes 300 times): shrinking after each wave made every refill
        // rehash its way back up.
        let release = self.matcher.runs == 0;
        for &(c, key) in indexed {
            if let Some(ix) = self.matcher.joins[c.index()].left_index.as_mut() {
                unfile(&mut ix.by_key, key, id, release);
            }
        }
    }
}

impl Matcher {
    /// A `run` begins: the left indexes keep their room until it ends.
    pub(crate) fn run_started(&mut self) {
        self.runs += 1;
    }

    /// A `run` ended: when it was the outermost, the left indexes give back what the run
    /// left unused.
    pub(crate) fn runs_ended(&mut self) {
        self.runs = self.runs.saturating_sub(1);
        if self.runs == 0 {
            for join in &mut self.joins {
                if let Some(ix) = join.left_index.as_mut() {
                    ix.by_key.release_spare();
                }
            }
        }
    }
}
