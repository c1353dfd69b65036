//! The local variables of one deffunction call, rule firing or command, found by name
//! (newest first). A name is bound at most once in a frame. Names a pattern shares are
//! kept as the same `Arc<str>`, without copying their text.

use crate::value::Value;
use std::sync::Arc;

/// The local variables of one deffunction call, rule firing or command.
#[derive(Default, Debug)]
pub struct Frame {
    locals: Vec<(Arc<str>, Value)>,
}

impl Frame {
    pub fn new() -> Frame {
        Frame::default()
    }

    /// A frame with room for `n` variables (one allocation for a rule's bindings).
    pub fn with_capacity(n: usize) -> Frame {
        Frame {
            locals: Vec::with_capacity(n),
        }
    }

    // Inlined where variables are read (the evaluator's hottest lookup).
    #[inline]
    pub fn get(&self, name: &str) -> Option<&Value> {
        self.locals
            .iter()
            .rev()
            .find(|(n, _)| same_name(n, name))
            .map(|(_, v)| v)
    }

    pub fn set(&mut self, name: &str, value: Value) {
        match self
            .locals
            .iter_mut()
            .rev()
            .find(|(n, _)| same_name(n, name))
        {
            Some(slot) => slot.1 = value,
            None => self.locals.push((name.into(), value)),
        }
    }

    /// As [`Frame::set`] for a loop that sets one name again and again: `hint` is where the
    /// name was last bound, tried before the search (and updated by it).
    #[inline]
    pub fn set_hinted(&mut self, hint: &mut usize, name: &str, value: Value) {
        match self.locals.get_mut(*hint) {
            Some(slot) if same_name(&slot.0, name) => slot.1 = value,
            _ => {
                self.set(name, value);
                *hint = self
                    .locals
                    .iter()
                    .rposition(|(n, _)| same_name(n, name))
                    .unwrap_or(usize::MAX);
            }
        }
    }

    /// As [`Frame::set`], with a name the caller shares (no copy of the text).
    pub fn set_shared(&mut self, name: &Arc<str>, value: Value) {
        let found = self
            .locals
            .iter_mut()
            .rev()
            .find(|(n, _)| Arc::ptr_eq(n, name) || same_name(n, name));
        match found {
            Some(slot) => slot.1 = value,
            None => self.locals.push((Arc::clone(name), value)),
        }
    }

    /// Binds a name the frame does not hold yet (a deffunction's parameters, which the
    /// reader keeps distinct), without looking for it first.
    pub fn bind_distinct(&mut self, name: &Arc<str>, value: Value) {
        debug_assert!(self.get(name).is_none(), "{name} is bound already");
        self.locals.push((Arc::clone(name), value));
    }

    /// Gives the binding named `from` the name `to` (a rule's planned variable names become
    /// the ones it wrote, for its actions); nothing when `from` is unbound.
    pub fn rename(&mut self, from: &str, to: &Arc<str>) {
        if let Some(slot) = self
            .locals
            .iter_mut()
            .rev()
            .find(|(n, _)| same_name(n, from))
        {
            slot.0 = Arc::clone(to);
        }
    }

    /// Removes a binding (a loop variable going out of scope).
    pub(crate) fn unset(&mut self, name: &str) {
        if let Some(i) = self.locals.iter().rposition(|(n, _)| same_name(n, name)) {
            self.locals.remove(i);
        }
    }
}

/// Whether two names are the same. Names are short: up to 16 bytes they are compared as two
/// overlapping words, which cover every byte, without a call of `memcmp` (which a found
/// variable paid on every lookup).
#[inline]
fn same_name(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    let n = a.len();
    if n != b.len() {
        return false;
    }
    let word4 = |s: &[u8], at: usize| u32::from_le_bytes([s[at], s[at + 1], s[at + 2], s[at + 3]]);
    let word8 = |s: &[u8], at: usize| {
        let mut w = [0u8; 8];
        w.copy_from_slice(&s[at..at + 8]);
        u64::from_le_bytes(w)
    };
    match n {
        0 => true,
        // Bytes 0, n/2 and n-1 are every byte of a name this short.
        1..=3 => a[0] == b[0] && a[n / 2] == b[n / 2] && a[n - 1] == b[n - 1],
        4..=7 => word4(a, 0) == word4(b, 0) && word4(a, n - 4) == word4(b, n - 4),
        8..=16 => word8(a, 0) == word8(b, 0) && word8(a, n - 8) == word8(b, n - 8),
        _ => a.first() == b.first() && a.last() == b.last() && a == b,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shared_and_written_names_find_each_other() {
        let mut frame = Frame::new();
        let shared: Arc<str> = Arc::from("goal-id");
        frame.set_shared(&shared, Value::Integer(1));
        assert_eq!(frame.get("goal-id"), Some(&Value::Integer(1)));
        // Setting the same name written out replaces the binding, not adds one.
        frame.set("goal-id", Value::Integer(2));
        assert_eq!(frame.locals.len(), 1);
        frame.set("x", Value::Integer(3));
        frame.set_shared(&Arc::from("x"), Value::Integer(4));
        assert_eq!(frame.get("x"), Some(&Value::Integer(4)));
        assert_eq!(frame.locals.len(), 2);
    }

    #[test]
    fn names_are_the_same_exactly_when_their_bytes_are() {
        let names = [
            "",
            "a",
            "b",
            "ab",
            "ba",
            "abc",
            "abd",
            "xbc",
            "goal",
            "goaL",
            "gOal",
            "mps-id",
            "mps-ie",
            "nps-id",
            "robot-at",
            "robot-au",
            "robot-bt",
            "a-rather-long-name",
            "a-rather-long-namf",
            "b-rather-long-name",
            "exactly-16-bytes",
            "exactly-16-bytez",
            "exactlx-16-bytes",
            " 3:1",
            " 3:2",
            " 4:1",
        ];
        for a in names {
            for b in names {
                assert_eq!(same_name(a, b), a == b, "{a:?} {b:?}");
            }
        }
        // Every single-byte difference, at every position, for every handled length.
        for n in 1..=20 {
            let base: String = (0..n).map(|i| (b'a' + (i % 26) as u8) as char).collect();
            assert!(same_name(&base, &base.clone()));
            for at in 0..n {
                let mut other = base.clone().into_bytes();
                other[at] = b'Z';
                let other = String::from_utf8(other).unwrap();
                assert!(!same_name(&base, &other), "{base:?} {other:?}");
            }
        }
    }

    #[test]
    fn a_hinted_set_finds_the_binding_wherever_it_moved() {
        let mut frame = Frame::new();
        let mut hint = usize::MAX;
        frame.set("a", Value::Integer(0));
        frame.set_hinted(&mut hint, "i", Value::Integer(1));
        assert_eq!(hint, 1);
        frame.set_hinted(&mut hint, "i", Value::Integer(2));
        assert_eq!(frame.get("i"), Some(&Value::Integer(2)));
        assert_eq!(frame.locals.len(), 2);
        // The loop's body unbinds an earlier name: the binding moves down, and the stale
        // hint (now past the end, or at another name) is not trusted.
        frame.unset("a");
        frame.set_hinted(&mut hint, "i", Value::Integer(3));
        assert_eq!(frame.get("i"), Some(&Value::Integer(3)));
        assert_eq!((frame.locals.len(), hint), (1, 0));
        frame.set("b", Value::Integer(9));
        frame.unset("i");
        frame.set("c", Value::Integer(8));
        frame.set_hinted(&mut hint, "i", Value::Integer(4));
        assert_eq!(frame.get("b"), Some(&Value::Integer(9)));
        assert_eq!(frame.get("c"), Some(&Value::Integer(8)));
        assert_eq!(frame.get("i"), Some(&Value::Integer(4)));
        assert_eq!(frame.locals.len(), 3);
    }

    #[test]
    fn names_of_one_length_stay_apart() {
        let long = "a-rather-long-variable-name";
        let mut frame = Frame::new();
        frame.set(long, Value::Integer(1));
        frame.set("ab", Value::Integer(2));
        frame.set("ac", Value::Integer(3));
        frame.set("", Value::Integer(4));
        assert_eq!(frame.get(long), Some(&Value::Integer(1)));
        assert_eq!(frame.get("ab"), Some(&Value::Integer(2)));
        assert_eq!(frame.get("ac"), Some(&Value::Integer(3)));
        assert_eq!(frame.get(""), Some(&Value::Integer(4)));
        assert_eq!(frame.get("a"), None);
        frame.unset("ab");
        assert_eq!(frame.get("ab"), None);
        assert_eq!(frame.get("ac"), Some(&Value::Integer(3)));
    }

    #[test]
    fn a_renamed_binding_answers_to_its_new_name_only() {
        let mut frame = Frame::new();
        frame.set(" 1:0", Value::Integer(1));
        frame.set(" 1:1", Value::Integer(2));
        frame.set(" 2:1", Value::Integer(3));
        let seat: Arc<str> = Arc::from("seat");
        frame.rename(" 1:1", &seat);
        frame.rename(" 9:9", &seat); // unbound: nothing changes
        assert_eq!(frame.get("seat"), Some(&Value::Integer(2)));
        assert_eq!(frame.get(" 1:1"), None);
        assert_eq!(frame.get(" 1:0"), Some(&Value::Integer(1)));
        assert_eq!(frame.get(" 2:1"), Some(&Value::Integer(3)));
    }
}
