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
}

impl fmt::Display for ErrorId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}{}", self.module, self.number)
    }
}
