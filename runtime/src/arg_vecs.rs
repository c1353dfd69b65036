//! Spare argument vectors. Every builtin call collects its evaluated arguments into a
//! `Vec<Value>` ([`crate::Args`]); taking an emptied one back from here instead of allocating
//! a new one per call saves an allocation and a free on each call (about a twentieth of an
//! RCLL game's instructions went to them).

use crate::value::Value;

/// Vectors kept for reuse, each empty. Nested calls each take their own.
#[derive(Default)]
pub(crate) struct ArgVecs(Vec<Vec<Value>>);

impl ArgVecs {
    /// At most this many spare vectors are kept (deeper nesting allocates as before).
    const KEPT: usize = 32;
    /// A vector that grew past this many values is freed rather than kept, so one huge
    /// call does not pin its memory.
    const LARGEST: usize = 64;

    /// An empty vector with room for at least `n` values.
    pub(crate) fn take(&mut self, n: usize) -> Vec<Value> {
        match self.0.pop() {
            Some(mut v) => {
                v.reserve(n);
                v
            }
            None => Vec::with_capacity(n),
        }
    }

    /// Returns `v` (its values are dropped now) for a later call.
    pub(crate) fn give(&mut self, mut v: Vec<Value>) {
        if v.capacity() == 0 || v.capacity() > Self::LARGEST || self.0.len() >= Self::KEPT {
            return;
        }
        v.clear();
        self.0.push(v);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_returned_vector_comes_back_empty_with_its_room() {
        let mut vecs = ArgVecs::default();
        let mut v = vecs.take(3);
        v.extend([Value::Integer(1), Value::Integer(2), Value::Integer(3)]);
        let ptr = v.as_ptr();
        vecs.give(v);
        let again = vecs.take(2);
        assert!(again.is_empty());
        assert_eq!(again.as_ptr(), ptr);
    }

    #[test]
    fn large_vectors_and_surplus_ones_are_not_kept() {
        let mut vecs = ArgVecs::default();
        vecs.give(Vec::with_capacity(ArgVecs::LARGEST + 1));
        assert!(vecs.0.is_empty());
        for _ in 0..ArgVecs::KEPT + 5 {
            vecs.give(Vec::with_capacity(4));
        }
        assert_eq!(vecs.0.len(), ArgVecs::KEPT);
    }
}
