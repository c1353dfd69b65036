//! Which alpha patterns of a relation a new fact can match at all.
//!
//! A goal-reasoning program has hundreds of patterns on one template (`goal`), most of which
//! test one slot against a constant (`(mode FORMULATED)`, `(class MOUNT-CAP)`). Testing every
//! pattern against every asserted or modified fact made the alpha level a quarter of an RCLL
//! game. So each relation's patterns are filed by the constant they require on the slot that
//! most of them test: a fact is tried only against the patterns filed under its own value of
//! that slot and against the patterns that require no constant there. (CLIPS's pattern
//! network shares such tests in a discrimination tree; this is the same pruning, one level
//! deep.) Skipping a pattern is safe because it could not match: the candidates are tried in
//! the same order as the whole list would be.
//!
//! Alpha memories whose patterns make the same tests stay apart when CLIPS would reach them
//! from different pattern nodes (their order matters), yet they match a fact alike: the
//! index also names, for each candidate, the first memory with the same pure pattern (no
//! predicate, whose evaluations a program could count), so the fact is matched once per
//! such set and its captures are shared.

use super::compile::{AlphaPattern, FieldTest};
use super::AlphaId;
use crate::eval::literal_value;
use crate::facts::Fact;
use crate::value::{Value, ValueKey};
use rustc_hash::{FxHashMap, FxHashSet};

/// The alpha memories of one relation.
#[derive(Default)]
pub(super) struct RelationAlphas {
    /// Every one, oldest (lowest id) first.
    all: Vec<AlphaId>,
    /// Built on the first fact after a pattern was added.
    index: Option<ConstantIndex>,
}

/// A pattern `fact` may match: its alpha memory, where its pattern node stands in CLIPS's
/// walk of the pattern tree, and the memory whose match of the fact it shares (itself when
/// it shares with none).
#[derive(Clone, Copy, Debug)]
pub(super) struct Candidate {
    /// The node's rank when the index was built. Ranks of other relations' nodes may have
    /// come between since, but the order of this relation's nodes only changes with a new
    /// pattern of its own, which rebuilds the index.
    pub(super) node: u32,
    pub(super) alpha: AlphaId,
    pub(super) same_as: AlphaId,
    /// Some other memory shares this one's matches.
    pub(super) shared: bool,
}

impl Candidate {
    /// The order candidates are tried in: by pattern node, a node's memories oldest first.
    fn order(&self) -> (u32, AlphaId) {
        (self.node, self.alpha)
    }
}

struct ConstantIndex {
    /// The slot the index files patterns by (`None`: too few patterns test one slot).
    slot: Option<usize>,
    /// Patterns by the constant they require in `slot`, each list oldest first.
    by_constant: FxHashMap<ValueKey, Vec<Candidate>>,
    /// Patterns that require no constant in `slot`, oldest first (every one without a slot).
    rest: Vec<Candidate>,
}

/// The constant a fact's field `slot` must equal for `pattern` to match it, if there is one:
/// a single-field slot whose one constraint requires it (alone, or in a conjunction).
fn required_constant(pattern: &AlphaPattern, slot: usize) -> Option<Value> {
    let m = pattern.slots.iter().find(|m| m.slot == slot)?;
    let [constraint] = m.constraints.as_slice() else {
        return None;
    };
    if m.multi_slot || constraint.multi {
        return None;
    }
    let from_require = constraint.require.iter();
    let from_only_alternative = match constraint.alternatives.as_slice() {
        [only] => only.iter(),
        _ => [].iter(),
    };
    from_require
        .chain(from_only_alternative)
        .find_map(|t| match t {
            FieldTest::Constant(lit, false) => Some(literal_value(lit)),
            _ => None,
        })
}

impl RelationAlphas {
    pub(super) fn add(&mut self, alpha: AlphaId) {
        self.all.push(alpha);
        self.index = None;
    }

    /// The patterns `fact` may match, in the order CLIPS's walk of the pattern tree reaches
    /// their nodes (`rank_of`), a node's memories oldest first.
    pub(super) fn candidates(
        &mut self,
        fact: &Fact,
        pattern_of: impl Fn(AlphaId) -> std::sync::Arc<AlphaPattern>,
        rank_of: impl FnMut(AlphaId) -> usize,
    ) -> Vec<Candidate> {
        let all = &self.all;
        let index = self
            .index
            .get_or_insert_with(|| ConstantIndex::build(all, pattern_of, rank_of));
        let Some(slot) = index.slot else {
            return index.rest.clone();
        };
        let filed = fact
            .fields
            .get(slot)
            .and_then(|v| index.by_constant.get(&ValueKey(v.clone())))
            .map_or(&[][..], Vec::as_slice);
        merge_in_order(filed, &index.rest)
    }
}

/// Whether matching a fact against `pattern` can have no effect but its result.
fn is_pure(pattern: &AlphaPattern) -> bool {
    pattern.slots.iter().flat_map(|s| &s.constraints).all(|c| {
        c.require
            .iter()
            .chain(c.alternatives.iter().flatten())
            .all(|t| !matches!(t, FieldTest::Predicate(..) | FieldTest::ReturnValue(..)))
    })
}

impl ConstantIndex {
    fn build(
        all: &[AlphaId],
        pattern_of: impl Fn(AlphaId) -> std::sync::Arc<AlphaPattern>,
        mut rank_of: impl FnMut(AlphaId) -> usize,
    ) -> ConstantIndex {
        let patterns: Vec<_> = all.iter().map(|&a| (a, pattern_of(a))).collect();
        let mut tested: FxHashMap<usize, usize> = FxHashMap::default();
        for (_, p) in &patterns {
            for m in &p.slots {
                if required_constant(p, m.slot).is_some() {
                    *tested.entry(m.slot).or_insert(0) += 1;
                }
            }
        }
        // The slot most patterns test; the lowest such slot on a tie, so the choice does not
        // depend on map order. With fewer than two, filing saves nothing.
        let slot = tested
            .into_iter()
            .filter(|&(_, n)| n >= 2)
            .max_by(|a, b| a.1.cmp(&b.1).then(b.0.cmp(&a.0)))
            .map(|(s, _)| s);
        let mut same_as = FxHashMap::default();
        let mut shared = FxHashSet::default();
        for (k, (a, p)) in patterns.iter().enumerate() {
            if !is_pure(p) {
                continue;
            }
            if let Some((first, _)) = patterns[..k].iter().find(|(_, q)| **q == **p) {
                let first = same_as.get(first).copied().unwrap_or(*first);
                same_as.insert(*a, first);
                shared.insert(first);
            }
        }
        let mut by_constant: FxHashMap<ValueKey, Vec<Candidate>> = FxHashMap::default();
        let mut rest = Vec::new();
        let mut in_order: Vec<(Candidate, &AlphaPattern)> = patterns
            .iter()
            .map(|(a, p)| {
                let candidate = Candidate {
                    node: rank_of(*a) as u32,
                    alpha: *a,
                    same_as: same_as.get(a).copied().unwrap_or(*a),
                    shared: shared.contains(a) || same_as.contains_key(a),
                };
                (candidate, &**p)
            })
            .collect();
        in_order.sort_by_key(|(c, _)| c.order());
        for (candidate, p) in in_order {
            match slot.and_then(|s| required_constant(p, s)) {
                Some(value) => by_constant
                    .entry(ValueKey(value))
                    .or_default()
                    .push(candidate),
                None => rest.push(candidate),
            }
        }
        ConstantIndex {
            slot,
            by_constant,
            rest,
        }
    }
}

/// Two lists of distinct candidates, each in order, merged into one in order.
fn merge_in_order(a: &[Candidate], b: &[Candidate]) -> Vec<Candidate> {
    let mut out = Vec::with_capacity(a.len() + b.len());
    let (mut i, mut j) = (0, 0);
    while i < a.len() && j < b.len() {
        if a[i].order() < b[j].order() {
            out.push(a[i]);
            i += 1;
        } else {
            out.push(b[j]);
            j += 1;
        }
    }
    out.extend_from_slice(&a[i..]);
    out.extend_from_slice(&b[j..]);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn merging_keeps_the_order() {
        let ids = |v: &[u32]| {
            v.iter()
                .map(|&i| Candidate {
                    node: i / 2,
                    alpha: AlphaId(i),
                    same_as: AlphaId(i),
                    shared: false,
                })
                .collect::<Vec<_>>()
        };
        let alphas = |v: Vec<Candidate>| v.iter().map(|c| c.alpha.0).collect::<Vec<_>>();
        assert_eq!(
            alphas(merge_in_order(&ids(&[1, 4, 9]), &ids(&[0, 2, 5, 10]))),
            vec![0, 1, 2, 4, 5, 9, 10]
        );
        assert_eq!(alphas(merge_in_order(&[], &ids(&[3]))), vec![3]);
    }
}
