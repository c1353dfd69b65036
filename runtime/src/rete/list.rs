//! Intrusive doubly linked lists over a [`Slots`] arena: the matcher's memories as CLIPS keeps
//! its own, a partial match linked into its join's memory, its parent's children and its
//! alpha match's tokens by links it carries itself. Pushing and unlinking touch only the
//! neighbours; nothing is hashed or allocated, and the order is insertion order.
//!
//! A record may be in several lists at once, one [`Link`] per list kind; the kind is a marker
//! type `K`, the head a `List<K>`, and the record says where its link of that kind is
//! ([`Member`]), so a list cannot be walked by another kind's links. A head is kept by its
//! owner (a join, a token, an alpha memory), which may itself sit in the same arena as its
//! members: heads are `Copy`, read out and written back around an operation.

use super::slots::Slots;
use std::marker::PhantomData;

/// No record: the end of a list.
const NONE: u32 = u32::MAX;

/// A record's place in one list: its neighbours' slot numbers.
#[derive(Clone, Copy, Debug)]
pub(super) struct Link {
    prev: u32,
    next: u32,
}

impl Default for Link {
    fn default() -> Link {
        Link {
            prev: NONE,
            next: NONE,
        }
    }
}

/// The head of a list of kind `K`: its oldest and newest members, and how many there are.
pub(super) struct List<K> {
    first: u32,
    last: u32,
    len: u32,
    kind: PhantomData<K>,
}

impl<K> Clone for List<K> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<K> Copy for List<K> {}

impl<K> Default for List<K> {
    fn default() -> List<K> {
        List {
            first: NONE,
            last: NONE,
            len: 0,
            kind: PhantomData,
        }
    }
}

/// A record that can be in lists of kind `K`.
pub(super) trait Member<K> {
    fn link(&self) -> &Link;
    fn link_mut(&mut self) -> &mut Link;
}

fn link_of<T: Member<K>, K>(arena: &mut Slots<T>, i: u32) -> &mut Link {
    arena.get_mut(i).expect("a list member is live").link_mut()
}

impl<K> List<K> {
    pub(super) fn is_empty(&self) -> bool {
        self.len == 0
    }

    #[cfg(test)]
    pub(super) fn len(&self) -> usize {
        self.len as usize
    }

    /// Appends record `i` (in no list of this kind) as the newest member.
    pub(super) fn push<T: Member<K>>(&mut self, arena: &mut Slots<T>, i: u32) {
        *link_of(arena, i) = Link {
            prev: self.last,
            next: NONE,
        };
        match self.last {
            NONE => self.first = i,
            last => link_of(arena, last).next = i,
        }
        self.last = i;
        self.len += 1;
    }

    /// Takes member `i` out of the list.
    pub(super) fn unlink<T: Member<K>>(&mut self, arena: &mut Slots<T>, i: u32) {
        let Link { prev, next } = std::mem::take(link_of(arena, i));
        match prev {
            NONE => self.first = next,
            p => link_of(arena, p).next = next,
        }
        match next {
            NONE => self.last = prev,
            n => link_of(arena, n).prev = prev,
        }
        self.len -= 1;
    }

    /// The members, oldest first (`.rev()`: newest first).
    pub(super) fn iter<'a, T: Member<K>>(&self, arena: &'a Slots<T>) -> Iter<'a, T, K> {
        Iter {
            arena,
            front: self.first,
            back: self.last,
            left: self.len,
            kind: PhantomData,
        }
    }
}

pub(super) struct Iter<'a, T, K> {
    arena: &'a Slots<T>,
    front: u32,
    back: u32,
    left: u32,
    kind: PhantomData<K>,
}

impl<T: Member<K>, K> Iterator for Iter<'_, T, K> {
    type Item = u32;

    fn next(&mut self) -> Option<u32> {
        if self.left == 0 {
            return None;
        }
        let i = self.front;
        self.front = self
            .arena
            .get(i)
            .expect("a list member is live")
            .link()
            .next;
        self.left -= 1;
        Some(i)
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        (self.left as usize, Some(self.left as usize))
    }
}

impl<T: Member<K>, K> DoubleEndedIterator for Iter<'_, T, K> {
    fn next_back(&mut self) -> Option<u32> {
        if self.left == 0 {
            return None;
        }
        let i = self.back;
        self.back = self
            .arena
            .get(i)
            .expect("a list member is live")
            .link()
            .prev;
        self.left -= 1;
        Some(i)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Kind;

    #[derive(Default)]
    struct Item {
        value: u32,
        link: Link,
    }

    impl Member<Kind> for Item {
        fn link(&self) -> &Link {
            &self.link
        }
        fn link_mut(&mut self) -> &mut Link {
            &mut self.link
        }
    }

    fn values(list: &List<Kind>, arena: &Slots<Item>) -> Vec<u32> {
        list.iter(arena)
            .map(|i| arena.get(i).unwrap().value)
            .collect()
    }

    /// A list of `n` records valued 0, 1, ..., pushed in that order, and their numbers.
    fn filled(n: u32) -> (Slots<Item>, List<Kind>, Vec<u32>) {
        let mut arena = Slots::default();
        let mut list = List::default();
        let ids = (0..n)
            .map(|value| {
                let i = arena.insert(Item {
                    value,
                    ..Item::default()
                });
                list.push(&mut arena, i);
                i
            })
            .collect();
        (arena, list, ids)
    }

    #[test]
    fn keeps_insertion_order_through_unlinks_at_either_end_and_inside() {
        let (mut arena, mut list, ids) = filled(6);
        assert_eq!(values(&list, &arena), [0, 1, 2, 3, 4, 5]);
        list.unlink(&mut arena, ids[0]);
        list.unlink(&mut arena, ids[5]);
        list.unlink(&mut arena, ids[2]);
        assert_eq!(values(&list, &arena), [1, 3, 4]);
        let newest_first: Vec<u32> = list.iter(&arena).rev().collect();
        assert_eq!(newest_first, [ids[4], ids[3], ids[1]]);
        assert_eq!(list.len(), 3);
        // An unlinked record can join again, as the newest.
        list.push(&mut arena, ids[0]);
        assert_eq!(values(&list, &arena), [1, 3, 4, 0]);
        for i in [ids[1], ids[3], ids[4], ids[0]] {
            list.unlink(&mut arena, i);
        }
        assert!(list.is_empty());
        assert_eq!(list.iter(&arena).next(), None);
    }

    #[test]
    fn iterating_from_both_ends_meets_in_the_middle() {
        let (arena, list, ids) = filled(5);
        let mut it = list.iter(&arena);
        assert_eq!(it.next(), Some(ids[0]));
        assert_eq!(it.next_back(), Some(ids[4]));
        assert_eq!(it.next_back(), Some(ids[3]));
        assert_eq!(it.next(), Some(ids[1]));
        assert_eq!(it.next(), Some(ids[2]));
        assert_eq!((it.next(), it.next_back()), (None, None));
    }
}
