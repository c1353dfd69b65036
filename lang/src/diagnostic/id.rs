use std::fmt;

/// A CLIPS error id such as `[PRNTUTIL2]`: the reporting module's name and a number.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ErrorId {
    pub module: &'static str,
    pub number: u16,
}

impl ErrorId {
    pub const fn new(module: &'static str, number: u16) -> ErrorId {
        ErrorId { module, number }
    }

    /// `Syntax Error:  Check appropriate syntax for ...`
    pub const PRNTUTIL2: ErrorId = ErrorId::new("PRNTUTIL", 2);
    /// `Expected the beginning of a construct.`
    pub const CSTRCPSR1: ErrorId = ErrorId::new("CSTRCPSR", 1);
    /// `Missing name for <construct> construct.`
    pub const CSTRCPSR2: ErrorId = ErrorId::new("CSTRCPSR", 2);
    /// `Encountered End-Of-File while scanning a string` (error) and
    /// `Over or underflow of long long integer.` (warning).
    pub const SCANNER1: ErrorId = ErrorId::new("SCANNER", 1);
    /// `Expected a constant, variable, or expression.`
    pub const EXPRNPSR2: ErrorId = ErrorId::new("EXPRNPSR", 2);
    /// `Missing function declaration for '<name>'.`
    pub const EXPRNPSR3: ErrorId = ErrorId::new("EXPRNPSR", 3);
    /// `A function name must be a symbol.`
    pub const EXPRNPSR1: ErrorId = ErrorId::new("EXPRNPSR", 1);
    /// `Function '<name>' expected at least/at most/exactly N argument(s).`
    pub const ARGACCES1: ErrorId = ErrorId::new("ARGACCES", 1);
    /// `Expected a '(', constant, or variable.` (a command that is not a form)
    pub const COMMLINE1: ErrorId = ErrorId::new("COMMLINE", 1);

    // clipsx's own ids, for errors CLIPS has no id for. This is the one list of them, so
    // that numbers never clash; a new one takes the next number.
    /// Deffunction / method calls nested deeper than the evaluator's limit.
    pub const CLIPSX_CALL_DEPTH: ErrorId = ErrorId::new("CLIPSX", 1);
    /// A COOL construct (`defclass`, ...), which clipsx reads but does not run.
    pub const CLIPSX_COOL: ErrorId = ErrorId::new("CLIPSX", 2);
    // 3 was "a generic function called before method dispatch existed"; retired, not reused.
    /// The host's evaluation step limit was reached.
    pub const CLIPSX_STEP_LIMIT: ErrorId = ErrorId::new("CLIPSX", 4);
    /// A fact form that is not a call (assert's argument).
    pub const CLIPSX_FACT_FORM: ErrorId = ErrorId::new("CLIPSX", 5);
    /// A rule the matcher cannot compile.
    pub const CLIPSX_UNSUPPORTED_RULE: ErrorId = ErrorId::new("CLIPSX", 6);
    /// `(require ...)` with no library loader installed.
    pub const CLIPSX_NO_LIBRARY_LOADER: ErrorId = ErrorId::new("CLIPSX", 7);
    /// `(require NAME)` of a library clipsx does not ship.
    pub const CLIPSX_UNKNOWN_LIBRARY: ErrorId = ErrorId::new("CLIPSX", 8);
    /// `sort` given a function it cannot call.
    pub const CLIPSX_SORT_FUNCTION: ErrorId = ErrorId::new("CLIPSX", 9);
    /// Execution stopped by an interrupt (Ctrl-C, or the host's interrupt handle).
    pub const CLIPSX_INTERRUPTED: ErrorId = ErrorId::new("CLIPSX", 10);
    /// `(watch facts <template>)` and the like: watching single templates, rules or
    /// globals (clipsx watches those items as a whole only).
    pub const CLIPSX_WATCH_NAMED: ErrorId = ErrorId::new("CLIPSX", 11);
    // 12-14: generic functions; 20-29: RL selection.
    /// RL: the domain's space declarations are wrong (unknown predicate, type, class, range).
    pub const CLIPSX_RL_SPACES: ErrorId = ErrorId::new("CLIPSX", 20);
    /// RL: `(rl-select-goal)` has no selector to ask (no policy loaded, not training).
    pub const CLIPSX_RL_NO_SELECTOR: ErrorId = ErrorId::new("CLIPSX", 21);
    /// RL: a policy file cannot be read, is corrupt, or does not fit the domain's spaces.
    pub const CLIPSX_RL_POLICY: ErrorId = ErrorId::new("CLIPSX", 22);
    /// RL: a bad argument to an rl- function (e.g. a reward that is not finite).
    pub const CLIPSX_RL_ARGUMENT: ErrorId = ErrorId::new("CLIPSX", 23);
    /// RL: `(rl-train)` cannot train (nothing loaded, not a goal-reasoning domain, a
    /// training engine failed).
    pub const CLIPSX_RL_TRAINING: ErrorId = ErrorId::new("CLIPSX", 24);
    /// An assert beyond the host's `max_facts`.
    pub const CLIPSX_FACT_LIMIT: ErrorId = ErrorId::new("CLIPSX", 30);
    /// A run stopped at the host's `max_firings_per_run`.
    pub const CLIPSX_FIRING_LIMIT: ErrorId = ErrorId::new("CLIPSX", 31);
    /// A host's function (a Python function called from a rule) raised an error.
    pub const CLIPSX_HOST_FUNCTION: ErrorId = ErrorId::new("CLIPSX", 40);
}

impl fmt::Display for ErrorId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}{}", self.module, self.number)
    }
}
