//! Where the evaluator last found the globals that expressions name. A read or write of
//! `?*x*` otherwise hashes the name and looks it up in the table of globals on every
//! evaluation (about 160 instructions); with a hint it compares one name.
//!
//! A hint is filed by the address of the name's text in the expression, which stays put for
//! as long as the expression lives, and holds a position in the table of globals. It is only
//! a guess: the caller takes it only when the global at that position has exactly the name
//! written, which is what the lookup would have found (names are unique in the table), so a
//! stale hint, two names sharing a hint, or a freed expression's address reused by another
//! can only cost a lookup, never give a wrong global.

/// Hints by name address (see the module documentation).
pub(crate) struct GlobalHints {
    positions: [u32; GlobalHints::SLOTS],
}

impl Default for GlobalHints {
    fn default() -> Self {
        GlobalHints {
            positions: [u32::MAX; GlobalHints::SLOTS],
        }
    }
}

impl GlobalHints {
    const SLOTS: usize = 64;

    /// The slot of the name whose text starts at `text`. Names are at least 8 bytes apart in
    /// memory, so the low bits carry nothing.
    #[inline]
    fn slot(text: &str) -> usize {
        let address = text.as_ptr() as usize;
        ((address >> 3) ^ (address >> 9)) % Self::SLOTS
    }

    /// The position last filed for the name at `text`, if any (to be checked by the caller).
    #[inline]
    pub(crate) fn get(&self, text: &str) -> Option<usize> {
        match self.positions[Self::slot(text)] {
            u32::MAX => None,
            p => Some(p as usize),
        }
    }

    /// Files `position` for the name at `text`.
    #[inline]
    pub(crate) fn set(&mut self, text: &str, position: usize) {
        self.positions[Self::slot(text)] = u32::try_from(position).unwrap_or(u32::MAX);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_hint_is_filed_by_the_address_of_the_text_not_by_its_contents() {
        let mut hints = GlobalHints::default();
        let a = String::from("counter");
        let b = String::from("counter");
        assert_eq!(hints.get(&a), None);
        hints.set(&a, 3);
        assert_eq!(hints.get(&a), Some(3));
        // The same text elsewhere has its own slot, or shares one and then reads a hint the
        // caller checks: here the two addresses are a heap block apart.
        if GlobalHints::slot(&a) != GlobalHints::slot(&b) {
            assert_eq!(hints.get(&b), None);
        }
        hints.set(&a, 5);
        assert_eq!(hints.get(&a), Some(5));
    }
}
