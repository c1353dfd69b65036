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

use super::compile::{AlphaPattern, FieldTest};
use super::AlphaId;
use crate::eval::literal_value;
use crate::facts::Fact;
use crate::value::{Value, ValueKey};
use rustc_hash::FxHashMap;

/// The alpha memories of one relation.
#[derive(Default)]
pub(super) struct RelationAlphas {
    /// Every one, oldest (lowest id) first.
    all: Vec<AlphaId>,
    /// Built on the first fact after a pattern was added.
    index: Option<ConstantIndex>,
}

struct ConstantIndex {
    /// The slot the index files patterns by (`None`: too few patterns test one slot).
    slot: Option<usize>,
    /// Patterns by the constant they require in `slot`, each list oldest first.
    by_constant: FxHashMap<ValueKey, Vec<AlphaId>>,
    /// Patterns that require no constant in `slot`, oldest first.
    rest: Vec<AlphaId>,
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

    /// The patterns `fact` may match, oldest first.
    pub(super) fn candidates(
        &mut self,
        fact: &Fact,
        pattern_of: impl Fn(AlphaId) -> std::sync::Arc<AlphaPattern>,
    ) -> Vec<AlphaId> {
        let all = &self.all;
        let index = self
            .index
            .get_or_insert_with(|| ConstantIndex::build(all, pattern_of));
        let Some(slot) = index.slot else {
            return self.all.clone();
        };
        let filed = fact
            .fields
            .get(slot)
            .and_then(|v| index.by_constant.get(&ValueKey(v.clone())))
            .map_or(&[][..], Vec::as_slice);
        merge_ascending(filed, &index.rest)
    }
}

impl ConstantIndex {
    fn build(
        all: &[AlphaId],
        pattern_of: impl Fn(AlphaId) -> std::sync::Arc<AlphaPattern>,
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
        let mut by_constant: FxHashMap<ValueKey, Vec<AlphaId>> = FxHashMap::default();
        let mut rest = Vec::new();
        for (a, p) in patterns {
            match slot.and_then(|s| required_constant(&p, s)) {
                Some(value) => by_constant.entry(ValueKey(value)).or_default().push(a),
                None => rest.push(a),
            }
        }
        ConstantIndex {
            slot,
            by_constant,
            rest,
        }
    }
}

/// Two ascending lists of distinct ids merged into one ascending list.
fn merge_ascending(a: &[AlphaId], b: &[AlphaId]) -> Vec<AlphaId> {
    let mut out = Vec::with_capacity(a.len() + b.len());
    let (mut i, mut j) = (0, 0);
    while i < a.len() && j < b.len() {
        if a[i] < b[j] {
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
    fn merging_keeps_ascending_order() {
        let ids = |v: &[u32]| v.iter().map(|&i| AlphaId(i)).collect::<Vec<_>>();
        assert_eq!(
            merge_ascending(&ids(&[1, 4, 9]), &ids(&[0, 2, 5, 10])),
            ids(&[0, 1, 2, 4, 5, 9, 10])
        );
        assert_eq!(merge_ascending(&[], &ids(&[3])), ids(&[3]));
    }
}
