//! The behaviour switches CLIPS's `set-...` / `get-...` functions control. They are settings,
//! not content: `(clear)` keeps them.

/// An environment's switches, with CLIPS 6.4's defaults.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Settings {
    /// `set-fact-duplication`: asserting a fact equal to an existing one makes a new fact.
    pub fact_duplication: bool,
    /// `set-reset-globals`: `(reset)` gives the defglobals their initial values again.
    pub reset_globals: bool,
    /// `set-dynamic-constraint-checking`: slot values computed at run time are checked
    /// against their constraints when a fact is asserted or changed.
    pub dynamic_constraint_checking: bool,
    /// `set-sequence-operator-recognition`: a `$?x` argument of a call read while it is on
    /// is spliced into the call's arguments (the reader marks it, see
    /// [`clipsx_lang::ast::SEQUENCE_EXPANSION`]).
    pub sequence_operator_recognition: bool,
    /// `conserve-mem on`: constructs defined from then on keep no pretty-printed text
    /// (`ppdefrule` and the like print nothing for them).
    pub conserve_memory: bool,
}

impl Default for Settings {
    fn default() -> Settings {
        Settings {
            fact_duplication: false,
            reset_globals: true,
            dynamic_constraint_checking: false,
            sequence_operator_recognition: false,
            conserve_memory: false,
        }
    }
}
