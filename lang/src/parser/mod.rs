//! The reader's second stage: tokens to AST, one top-level form at a time.
//!
//! The parser is hand-written recursive descent that follows the CLIPS 6.4 grammar form by
//! form. Three CLIPS behaviours shape it:
//!
//! * **Tokens are consumed before they are judged.** CLIPS reads a token, records its text in the
//!   pretty-print buffer, and only then decides what it means; an error therefore echoes the
//!   construct up to and including the offending token. [`Parser::next_token`] does the same.
//! * **Names are resolved while reading.** CLIPS reports a call to an unknown function, or with
//!   the wrong number of arguments, at the token where it notices. The parser asks its
//!   [`ParseEnv`] at those points; [`AcceptAll`] (used by `clipsx check`) knows every name.
//! * **Recovery is by construct keyword.** After a failed construct, reading resumes at the next
//!   `(` followed by a construct keyword (`defrule`, `deftemplate`, ...), as CLIPS's `load` does.
//!
//! Nesting is bounded ([`MAX_DEPTH`]) so that no input can overflow the stack.

mod analysis;
mod constraint;
mod construct;
mod errors;
mod expr;
mod lhs;
mod method;
mod scope;
mod slot_check;
mod special;
pub use analysis::{expression_text, Place};
pub use special::{visit, visit_while};
mod template;

use crate::ast::{Construct, Expr, Item, Literal, Name, SlotDef};
use crate::diagnostic::{Diagnostic, ErrorId};
use crate::lexer::{self, Token, TokenKind};
use crate::number::{format_float, string_print_form};
use crate::pretty::PrettyBuffer;
use crate::source::{SourceFile, Span};

/// The deepest nesting of parentheses the parser follows before it reports an error.
pub const MAX_DEPTH: u32 = 1000;

/// When less stack than this is left, nesting continues on a fresh segment of
/// [`STACK_GROWTH`] bytes, so no input overflows the stack of the calling thread.
const STACK_RED_ZONE: usize = 128 * 1024;
const STACK_GROWTH: usize = 2 * 1024 * 1024;

/// The keywords that start a construct.
pub const CONSTRUCT_KEYWORDS: [&str; 12] = [
    "defmodule",
    "deftemplate",
    "deffacts",
    "defglobal",
    "deffunction",
    "defgeneric",
    "defmethod",
    "defrule",
    "defclass",
    "definstances",
    "defmessage-handler",
    // clipsx: `(require LIBRARY+)` loads a library shipped with clipsx (`load` reads it
    // between constructs; CLIPS would reject the form).
    "require",
];

pub fn is_construct_keyword(word: &str) -> bool {
    CONSTRUCT_KEYWORDS.contains(&word)
}

/// How many arguments a function accepts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Arity {
    pub min: usize,
    /// `None`: no upper bound.
    pub max: Option<usize>,
}

impl Arity {
    pub const ANY: Arity = Arity { min: 0, max: None };

    pub const fn exactly(n: usize) -> Arity {
        Arity {
            min: n,
            max: Some(n),
        }
    }

    pub const fn at_least(n: usize) -> Arity {
        Arity { min: n, max: None }
    }

    pub const fn between(min: usize, max: usize) -> Arity {
        Arity {
            min,
            max: Some(max),
        }
    }
}

/// What the parser may ask about the environment it reads into. Every method has a permissive
/// default, so `impl ParseEnv for X {}` gives a reader that resolves nothing.
pub trait ParseEnv {
    /// The module whose name qualifies construct names in the pretty form (`MAIN::r1`).
    fn current_module(&self) -> &str {
        "MAIN"
    }

    /// The arity of the function (builtin, deffunction or generic) called `name`, or `None`
    /// if there is no such function.
    fn function_arity(&self, name: &str) -> Option<Arity> {
        let _ = name;
        Some(Arity::ANY)
    }

    /// Checks the constant arguments of a call to `name` against the function's argument
    /// types (CLIPS does this while reading); returns the error for the first mismatch.
    fn check_constant_arguments(&self, name: &str, args: &[Expr]) -> Option<Diagnostic> {
        let _ = (name, args);
        None
    }

    /// Checks a fact written in an `assert` or a deffacts (`context`) against its template
    /// once it has been read: every `(default ?NONE)` slot must be given.
    fn check_fact(&self, fact: &Expr, context: &str) -> Option<Diagnostic> {
        let _ = (fact, context);
        None
    }

    /// Checks one slot of a template fact (call-shaped `(slot value*)`) when it has been
    /// read: constant values against the slot's constraints.
    fn check_fact_slot(&self, relation: &str, slot: &Expr) -> Option<Diagnostic> {
        let _ = (relation, slot);
        None
    }

    /// A construct named `MOD::name` is being read: `MOD` becomes the current module (its
    /// names resolve there, and it stays current afterwards, as in CLIPS).
    fn set_current_module(&mut self, name: &str) {
        let _ = name;
    }

    /// Whether a module called `name` exists (for `MOD::name` construct names).
    fn module_exists(&self, name: &str) -> bool {
        let _ = name;
        true
    }

    /// Whether a defmodule called `name` has been defined (a second one is refused).
    fn module_defined(&self, name: &str) -> bool {
        let _ = name;
        false
    }

    /// What is known of the relation `name` of a pattern or fact.
    fn template_shape(&self, name: &str) -> TemplateShape {
        let _ = name;
        TemplateShape::Unknown
    }

    /// A pattern or fact on the ordered relation `name` has been read: CLIPS makes its
    /// implied deftemplate now (even if the construct then fails to read).
    fn ordered_relation_read(&mut self, name: &str) {
        let _ = name;
    }

    /// Whether a deftemplate (explicit or implied by earlier facts) called `name` exists, for
    /// the fact-set query functions, which refuse unknown templates.
    fn template_exists(&self, name: &str) -> bool {
        let _ = name;
        true
    }

    /// Whether a defglobal called `name` exists (`?*name*` references are checked when the
    /// construct or command has been read).
    fn global_exists(&self, name: &str) -> bool {
        let _ = name;
        true
    }

    /// Whether module `name` exports any construct (importing from one that exports nothing
    /// is an error).
    fn module_exports_constructs(&self, name: &str) -> bool {
        let _ = name;
        true
    }

    /// Whether a class called `name` exists (method parameter restrictions); the default
    /// knows CLIPS's system classes.
    fn class_exists(&self, name: &str) -> bool {
        SYSTEM_CLASSES.contains(&name)
    }

    /// Whether a call of `name` read now is a builtin that returns a multifield and nothing
    /// else (`create$`): a `=(...)` field constraint calling it is a multifield constraint.
    fn returns_multifield(&self, name: &str) -> bool {
        let _ = name;
        false
    }

    /// Whether a call of `name` read now is a builtin that returns no single-field value
    /// (only a multifield, or nothing, as `create$` and `printout`): it cannot give a
    /// single-field slot its value.
    fn returns_no_single_field(&self, name: &str) -> bool {
        let _ = name;
        false
    }

    /// Whether a call of `name` read now means the builtin of that name for good: no
    /// deffunction or generic function of that name is visible.
    fn binds_to_builtin(&self, name: &str) -> bool {
        let _ = name;
        false
    }

    /// Whether `$?x` arguments of calls are spliced (`set-sequence-operator-recognition`).
    fn sequence_expansion(&self) -> bool {
        false
    }

    /// A `keyword` construct called `name` (bare) is being defined in the current module:
    /// CLIPS's `[CSTRCPSR3]` when a construct of that kind is already imported by that name.
    fn check_import_conflict(&self, keyword: &str, name: &str) -> Option<Diagnostic> {
        let _ = (keyword, name);
        None
    }

    /// A deffunction, defgeneric or defmethod (`keyword`) called `name` is being read: the
    /// error CLIPS gives when a construct of that kind cannot have that name (a generic
    /// cannot replace a deffunction, some system functions cannot be overloaded, ...).
    fn check_procedure_name(&self, keyword: &str, name: &str) -> Option<Diagnostic> {
        let _ = (keyword, name);
        None
    }

    /// A defmethod's parameters have been read: the error CLIPS gives when the method
    /// cannot be added with that index and these restrictions.
    fn check_method(
        &self,
        name: &str,
        index: Option<i64>,
        params: &[crate::ast::MethodParam],
        rest: Option<&crate::ast::MethodParam>,
    ) -> Option<Diagnostic> {
        let _ = (name, index, params, rest);
        None
    }

    /// A rule has been read and its variables checked: CLIPS's constraint analysis of the
    /// whole rule (`[RULECSTR1]`-`[RULECSTR3]`, `[CSTRNCHK1]` of multislot groups), which
    /// needs the templates' slot constraints and the functions' types. `at` is where the rule
    /// ends.
    fn check_rule_constraints(
        &self,
        lhs: &[crate::ast::CondElem],
        actions: &[Expr],
        at: Span,
    ) -> Option<Diagnostic> {
        let _ = (lhs, actions, at);
        None
    }

    /// Checks a rule's salience expression when it has been read (CLIPS evaluates it then).
    fn check_salience(&mut self, salience: &Expr) -> Result<(), Diagnostic> {
        let _ = salience;
        Ok(())
    }

    /// A slot's `default` (`dynamic` false) or `default-dynamic` expressions have been read,
    /// `multi` for a multislot: CLIPS refuses a single-field slot's call that can only give a
    /// multifield (`[DEFAULT1]`), and evaluates a `default`'s expressions now. `at` is the
    /// attribute's closing parenthesis.
    fn read_default(
        &mut self,
        exprs: &[Expr],
        dynamic: bool,
        multi: bool,
        at: crate::source::Span,
    ) -> Result<(), Diagnostic> {
        let _ = (exprs, dynamic, multi, at);
        Ok(())
    }

    /// Checks a deftemplate slot when it has been read (CLIPS checks its constraints and
    /// default value then).
    fn check_slot(&mut self, slot: &SlotDef) -> Result<(), Diagnostic> {
        let _ = slot;
        Ok(())
    }
}

/// The classes every CLIPS environment has.
pub const SYSTEM_CLASSES: [&str; 16] = [
    "OBJECT",
    "PRIMITIVE",
    "NUMBER",
    "INTEGER",
    "FLOAT",
    "LEXEME",
    "SYMBOL",
    "STRING",
    "MULTIFIELD",
    "ADDRESS",
    "EXTERNAL-ADDRESS",
    "FACT-ADDRESS",
    "INSTANCE",
    "INSTANCE-ADDRESS",
    "INSTANCE-NAME",
    "USER",
];

/// What the parser knows of a relation name.
#[derive(Clone, Debug, PartialEq)]
pub enum TemplateShape {
    /// Nothing: patterns are read by their shape (a `(` after the relation means slots).
    Unknown,
    /// An ordered (implied) relation: fields, no slots.
    Ordered,
    /// A deftemplate with these slots.
    Slots(Vec<SlotShape>),
}

#[derive(Clone, Debug, PartialEq)]
pub struct SlotShape {
    pub name: String,
    pub multi: bool,
}

/// A [`ParseEnv`] that knows every function and module: a purely syntactic reader.
#[derive(Clone, Copy, Debug, Default)]
pub struct AcceptAll;

impl ParseEnv for AcceptAll {}

type PResult<T> = Result<T, Diagnostic>;

/// A construct whose name was read: its keyword, its name (without a module) and where the
/// name was written.
#[derive(Clone, Debug, PartialEq)]
pub struct Named {
    pub keyword: &'static str,
    pub name: String,
    pub span: Span,
}

/// Reads one source file form by form.
pub struct Parser<'s> {
    file: &'s SourceFile,
    tokens: Vec<Token>,
    pos: usize,
    pp: PrettyBuffer,
    depth: u32,
    warnings: Vec<Diagnostic>,
    /// After a failed construct, garbage is skipped silently until the next construct.
    recovering: bool,
    /// The deffunction or generic being defined, callable from its own body.
    defining: Option<(String, Arity)>,
    /// Inside a `not`, `exists` or `forall` CE (where `logical` and `?f <-` are refused).
    within_not: bool,
    /// Whether `return` and `break` are allowed where the parser is.
    ctx_return: bool,
    ctx_break: bool,
    /// The module of a defglobal whose remaining variables are still to be read.
    defglobal_module: Option<String>,
    defglobal_start_offset: u32,
    /// The last construct whose name was read successfully.
    named: Option<Named>,
    completion_errors: bool,
    /// The first token of the action `group_actions` read last (some CLIPS parsers rewrite
    /// the echo with it when an action fails).
    last_action_start: Token,
}

impl<'s> Parser<'s> {
    pub fn new(file: &'s SourceFile) -> Parser<'s> {
        let mut parser = Parser::new_empty(file);
        parser.tokens = lexer::tokenize(file.text());
        parser
    }

    fn new_empty(file: &'s SourceFile) -> Parser<'s> {
        Parser {
            file,
            tokens: Vec::new(),
            pos: 0,
            pp: PrettyBuffer::new(),
            depth: 0,
            warnings: Vec::new(),
            recovering: false,
            defining: None,
            within_not: false,
            ctx_return: false,
            ctx_break: false,
            defglobal_module: None,
            defglobal_start_offset: 0,
            named: None,
            completion_errors: true,
            last_action_start: Token {
                kind: TokenKind::Eof,
                span: Span::default(),
            },
        }
    }

    /// A parser for the bytes `range` of `file` only (one console or batch command).
    pub fn with_range(file: &'s SourceFile, range: std::ops::Range<usize>) -> Parser<'s> {
        let mut parser = Parser::new_empty(file);
        parser.tokens = lexer::tokenize_at(&file.text()[range.clone()], range.start as u32);
        parser
    }

    pub fn file(&self) -> &'s SourceFile {
        self.file
    }

    /// Moves the cursor to the first token that starts at or after byte `offset`.
    pub fn seek(&mut self, offset: u32) {
        self.pos = self
            .tokens
            .partition_point(|t| t.span.start < offset && t.kind != TokenKind::Eof);
    }

    /// Byte offset where the next token starts (the length of the text at the end).
    pub fn offset(&self) -> u32 {
        self.tokens[self.pos].span.start
    }

    /// Byte offset just past the last token read.
    pub fn last_end(&self) -> u32 {
        if self.pos == 0 {
            0
        } else {
            self.tokens[self.pos - 1].span.end
        }
    }

    pub fn at_end(&self) -> bool {
        self.tokens[self.pos].kind == TokenKind::Eof
    }

    /// Diagnostics found while reading tokens (integer overflow, an unterminated string),
    /// which CLIPS prints as it meets them, since the last call.
    pub fn take_warnings(&mut self) -> Vec<Diagnostic> {
        std::mem::take(&mut self.warnings)
    }

    /// The keyword of the last construct attempted whose name was read successfully: CLIPS's
    /// `load` prints its progress mark (`*` for a rule, `%` for a template, ...) at that point,
    /// even if the construct then fails.
    pub fn last_construct_named(&self) -> Option<&'static str> {
        self.named.as_ref().map(|n| n.keyword)
    }

    /// The last construct attempted whose name was read successfully, with that name (what
    /// `load` prints under `(watch compilations)`).
    pub fn last_named(&self) -> Option<&Named> {
        self.named.as_ref()
    }

    /// The next construct of a file being loaded, skipping (and reporting once, with
    /// `[CSTRCPSR1]`) anything that is not a construct. `None` at the end of the file.
    pub fn next_construct(&mut self, env: &mut dyn ParseEnv) -> Option<PResult<Construct>> {
        if let Some(part) = self.continue_construct(env) {
            return Some(part);
        }
        let keyword = match self.find_construct_beginning() {
            Ok(Some(keyword)) => keyword,
            Ok(None) => return None,
            Err(diag) => return Some(Err(diag)),
        };
        let result = self.construct(keyword, env);
        self.recovering = result.is_err();
        Some(result)
    }

    /// The next top-level form as a command (the console and `batch` read these): a
    /// construct, a function call, a variable or a constant. `None` at the end of the input.
    pub fn next_command(&mut self, env: &mut dyn ParseEnv) -> Option<PResult<Item>> {
        self.pp.clear();
        self.named = None;
        let first = self.next_token();
        let item = match first.kind {
            TokenKind::Eof => return None,
            TokenKind::LParen => {
                let head = self.next_token();
                if head.kind != TokenKind::Symbol {
                    let diag = Diagnostic::error(
                        Some(ErrorId::new("COMMLINE", 2)),
                        "Expected a command.",
                        head.span,
                    );
                    return Some(Err(diag.without_newline()));
                }
                let word = self.text(head);
                if let Some(keyword) = CONSTRUCT_KEYWORDS.iter().find(|k| **k == word) {
                    self.construct(keyword, env).map(Item::Construct)
                } else {
                    self.call_after_name(head, first.span.start, env)
                        .map(Item::Expr)
                }
            }
            kind if kind.is_constant() || kind.is_variable() => self.atom(first).map(Item::Expr),
            _ => Err(Diagnostic::error(
                Some(ErrorId::COMMLINE1),
                "Expected a '(', constant, or variable.",
                first.span,
            )
            .without_newline()),
        };
        Some(item)
    }

    /// The tokens of the input (ending with [`TokenKind::Eof`]).
    pub fn tokens(&self) -> &[Token] {
        &self.tokens
    }

    /// Moves the cursor to token `index`.
    pub fn seek_token(&mut self, index: usize) {
        self.pos = index.min(self.tokens.len() - 1);
    }

    /// Index of the next token to be read.
    pub fn token_index(&self) -> usize {
        self.pos
    }

    /// Reads every construct of the file, collecting the constructs and the diagnostics
    /// (`clipsx check`, and tests).
    pub fn parse_constructs(
        &mut self,
        env: &mut dyn ParseEnv,
    ) -> (Vec<Construct>, Vec<Diagnostic>) {
        let mut constructs = Vec::new();
        let mut diags = Vec::new();
        while let Some(result) = self.next_construct(env) {
            diags.append(&mut self.take_warnings());
            match result {
                Ok(c) => constructs.push(c),
                Err(d) => diags.push(d),
            }
        }
        diags.append(&mut self.take_warnings());
        (constructs, diags)
    }

    // ----- finding constructs ---------------------------------------------------------------

    fn find_construct_beginning(&mut self) -> PResult<Option<&'static str>> {
        let mut lparen_found = false;
        loop {
            let tok = self.next_token();
            match tok.kind {
                TokenKind::Eof => return Ok(None),
                TokenKind::LParen => {
                    lparen_found = true;
                    continue;
                }
                TokenKind::Symbol if lparen_found => {
                    let word = self.text(tok);
                    if let Some(keyword) = CONSTRUCT_KEYWORDS.iter().find(|k| **k == word) {
                        return Ok(Some(keyword));
                    }
                }
                _ => {}
            }
            lparen_found = false;
            if !self.recovering {
                self.recovering = true;
                let diag = Diagnostic::error(
                    Some(ErrorId::CSTRCPSR1),
                    "Expected the beginning of a construct.",
                    tok.span,
                )
                .with_label("not a construct");
                return Err(diag);
            }
        }
    }

    /// Parses the construct whose keyword was just read, filling in the echo on failure.
    fn construct(&mut self, keyword: &'static str, env: &mut dyn ParseEnv) -> PResult<Construct> {
        self.pp.clear();
        self.named = None;
        self.defining = None;
        self.within_not = false;
        self.depth = 0;
        let start = self.tokens[self.pos.saturating_sub(2)].span.start;
        let result = construct::parse(self, keyword, start, env);
        self.defining = None;
        result.map_err(|mut diag| {
            if diag.echo.is_none() {
                diag.echo = Some(self.pp.as_str().to_string());
            }
            diag
        })
    }

    // ----- token cursor -----------------------------------------------------------------------

    /// Reads the next token and records its text in the pretty-print buffer.
    fn next_token(&mut self) -> Token {
        let tok = self.tokens[self.pos];
        if tok.kind != TokenKind::Eof {
            self.pos += 1;
        }
        match tok.kind {
            TokenKind::InstanceName => {
                // CLIPS records `[`, the name and `]` separately, so a backup removes `]` only.
                let text = self.text(tok);
                self.pp.save("[");
                self.pp.save(&text[1..text.len() - 1]);
                self.pp.save("]");
            }
            TokenKind::UnterminatedString if self.completion_errors => {
                self.warnings.push(Diagnostic::error(
                    Some(ErrorId::SCANNER1),
                    "Encountered End-Of-File while scanning a string",
                    tok.span,
                ));
                let form = self.print_form(tok);
                self.pp.save(&form);
            }
            _ => {
                let form = self.print_form(tok);
                self.pp.save(&form);
            }
        }
        tok
    }

    /// Whether a string left open at the end of the input is reported (`[SCANNER1]`), as
    /// CLIPS does while loading a file but not for console or batch commands.
    pub fn set_completion_errors(&mut self, on: bool) {
        self.completion_errors = on;
    }

    fn peek(&self) -> Token {
        self.tokens[self.pos]
    }

    fn text(&self, tok: Token) -> &'s str {
        self.file.slice(tok.span)
    }

    /// Closes a call read in call shape: the pretty form's `)` and the call's span from
    /// `start` to the last token.
    fn finish_call(&mut self, name: Token, args: Vec<Expr>, start: u32) -> PResult<Expr> {
        self.pp.rewrite_tail(")");
        let span = Span::new(start, self.last_end());
        Ok(Expr {
            kind: crate::ast::ExprKind::Call(crate::ast::Call::new(self.name(name), args, false)),
            span,
        })
    }

    fn name(&self, tok: Token) -> Name {
        Name {
            text: self.text(tok).to_string(),
            span: tok.span,
        }
    }

    /// The variable's name without sigils.
    fn var_name(&self, tok: Token) -> Name {
        Name {
            text: lexer::variable_name(tok.kind, self.text(tok)).to_string(),
            span: tok.span,
        }
    }

    fn is_symbol(&self, tok: Token, word: &str) -> bool {
        tok.kind == TokenKind::Symbol && self.text(tok) == word
    }

    /// Replaces the text saved for `tok` (just read) by a space and the text again, as CLIPS
    /// does to put exactly one space between items.
    fn respace(&mut self, tok: Token) {
        self.pp.backup();
        self.pp.save(" ");
        let form = self.print_form(tok);
        self.pp.save(&form);
    }

    /// Ends a list with `tok`'s text in place of the last two saves.
    fn end_with(&mut self, tok: Token) {
        let form = self.print_form(tok);
        self.pp.rewrite_tail(&form);
    }

    /// Replaces the construct name just saved by its module-qualified form (`MAIN::r1`).
    fn qualify_last_name(&mut self, name: &str, env: &dyn ParseEnv) {
        self.pp.backup();
        let module = env.current_module().to_string();
        self.pp.save(&module);
        self.pp.save("::");
        self.pp.save(name);
    }

    /// The text CLIPS records for a token: numbers normalised, strings re-quoted.
    fn print_form(&self, tok: Token) -> String {
        let text = self.text(tok);
        match tok.kind {
            TokenKind::String | TokenKind::UnterminatedString => {
                string_print_form(&lexer::unescape_string(text))
            }
            TokenKind::Integer => lexer::parse_integer(text).0.to_string(),
            TokenKind::Float => format_float(lexer::parse_float(text)),
            TokenKind::Unknown => "<<<unprintable character>>>".to_string(),
            TokenKind::InstanceName => text[1..text.len() - 1].to_string(),
            TokenKind::Eof => String::new(),
            _ => text.to_string(),
        }
    }

    /// The constant a token stands for; integer overflow is reported as CLIPS's warning.
    fn literal(&mut self, tok: Token) -> Literal {
        let text = self.text(tok);
        match tok.kind {
            TokenKind::Integer => {
                let (value, overflowed) = lexer::parse_integer(text);
                if overflowed {
                    self.warnings.push(Diagnostic::warning(
                        Some(ErrorId::SCANNER1),
                        "Over or underflow of long long integer.",
                        tok.span,
                    ));
                }
                Literal::Integer(value)
            }
            TokenKind::Float => Literal::Float(lexer::parse_float(text)),
            TokenKind::String | TokenKind::UnterminatedString => {
                Literal::String(lexer::unescape_string(text).into())
            }
            TokenKind::InstanceName => Literal::InstanceName(text[1..text.len() - 1].into()),
            _ => Literal::Symbol(text.into()),
        }
    }

    // ----- nesting guard ----------------------------------------------------------------------

    fn enter(&mut self, at: Span) -> PResult<()> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(Diagnostic::error(
                None,
                format!("Expressions are nested more than {MAX_DEPTH} levels deep."),
                at,
            )
            .with_label("nesting limit reached here"));
        }
        Ok(())
    }

    fn leave(&mut self) {
        self.depth -= 1;
    }

    /// Runs `f` (one level of nesting) with enough stack, whatever thread the parser is on.
    fn nested<T>(&mut self, f: impl FnOnce(&mut Self) -> T) -> T {
        stacker::maybe_grow(STACK_RED_ZONE, STACK_GROWTH, || f(self))
    }

    /// `[PRNTUTIL2]` at `tok`, with a label saying what was expected.
    fn syntax_error(&self, what: &str, tok: Token, expected: &str) -> Diagnostic {
        let found = match tok.kind {
            TokenKind::Eof => "the end of the input".to_string(),
            _ => format!("`{}`", self.text(tok)),
        };
        Diagnostic::syntax(what, tok.span).with_label(format!("expected {expected}, found {found}"))
    }
}
