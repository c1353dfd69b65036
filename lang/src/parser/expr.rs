//! Expressions: atoms, function calls and action lists, with CLIPS's name and arity checks.

use super::{special, Arity, PResult, ParseEnv, Parser};
use crate::ast::{Call, Expr, ExprKind, Name, SEQUENCE_EXPANSION};
use crate::diagnostic::{Diagnostic, ErrorId};
use crate::lexer::{Token, TokenKind};
use crate::source::Span;

/// What ended a list of actions: the closing `)` or the word that stops it (`else`), or
/// another token the caller must judge.
pub(super) struct Actions {
    pub exprs: Vec<Expr>,
    pub end: Token,
}

impl<'s> Parser<'s> {
    /// An atom (constant or variable) from a token already read.
    pub(super) fn atom(&mut self, tok: Token) -> PResult<Expr> {
        let kind = match tok.kind {
            TokenKind::SfVar => ExprKind::Variable(self.var_name(tok).text),
            TokenKind::MfVar => ExprKind::MultiVariable(self.var_name(tok).text),
            TokenKind::GlobalVar => ExprKind::Global(self.var_name(tok).text),
            TokenKind::MfGlobalVar => ExprKind::MultiGlobal(self.var_name(tok).text),
            kind if kind.is_constant() => ExprKind::Literal(self.literal(tok)),
            _ => return Err(self.expected_expression(tok)),
        };
        Ok(Expr {
            kind,
            span: tok.span,
        })
    }

    fn expected_expression(&self, tok: Token) -> Diagnostic {
        let found = if tok.kind == TokenKind::Eof {
            "the end of the input".into()
        } else {
            format!("`{}`", self.text(tok))
        };
        Diagnostic::error(
            Some(ErrorId::EXPRNPSR2),
            "Expected a constant, variable, or expression.",
            tok.span,
        )
        .with_label(format!("found {found}"))
    }

    /// CLIPS's `ParseAtomOrExpression`: a constant, a variable or a parenthesised call, from
    /// the next token (or from `tok` if it was already read).
    pub(super) fn atom_or_expression(
        &mut self,
        tok: Option<Token>,
        env: &mut dyn ParseEnv,
    ) -> PResult<Expr> {
        let tok = match tok {
            Some(t) => t,
            None => self.next_token(),
        };
        if tok.kind == TokenKind::LParen {
            self.call_after_lparen(tok, env)
        } else {
            self.atom(tok)
        }
    }

    /// One argument of a call: `None` at the closing `)`.
    pub(super) fn argument(&mut self, env: &mut dyn ParseEnv) -> PResult<Option<Expr>> {
        let tok = self.next_token();
        match tok.kind {
            TokenKind::RParen => Ok(None),
            TokenKind::LParen => self.call_after_lparen(tok, env).map(Some),
            _ => self.atom(tok).map(Some),
        }
    }

    /// A call whose `(` was just read: the name must be a symbol.
    pub(super) fn call_after_lparen(
        &mut self,
        lparen: Token,
        env: &mut dyn ParseEnv,
    ) -> PResult<Expr> {
        let name = self.next_token();
        if name.kind != TokenKind::Symbol {
            return Err(Diagnostic::error(
                Some(ErrorId::EXPRNPSR1),
                "A function name must be a symbol.",
                name.span,
            )
            .with_label("expected a function name"));
        }
        self.call_after_name(name, lparen.span.start, env)
    }

    /// A call whose name was just read. Special forms get their own parsers; other names are
    /// looked up (`[EXPRNPSR3]` if unknown), their arguments collected and counted
    /// (`[ARGACCES1]`).
    pub(super) fn call_after_name(
        &mut self,
        name: Token,
        start: u32,
        env: &mut dyn ParseEnv,
    ) -> PResult<Expr> {
        self.enter(name.span)?;
        let saved = (self.ctx_return, self.ctx_break);
        let result = self.nested(|p| p.call_body(name, start, saved, env));
        self.ctx_return = saved.0;
        self.ctx_break = saved.1;
        self.leave();
        result
    }

    fn call_body(
        &mut self,
        name: Token,
        start: u32,
        outer: (bool, bool),
        env: &mut dyn ParseEnv,
    ) -> PResult<Expr> {
        let text = self.text(name);
        let arity = self.lookup_function(text, env);
        let Some(arity) = arity else {
            if text.starts_with("::") {
                return Err(Diagnostic::error(
                    Some(ErrorId::new("EXPRNPSR", 7)),
                    format!("Missing module name for '{text}'."),
                    name.span,
                ));
            }
            return Err(Diagnostic::error(
                Some(ErrorId::EXPRNPSR3),
                format!("Missing function declaration for '{text}'."),
                name.span,
            )
            .with_label("no function, deffunction or generic function has this name"));
        };
        self.ctx_return = false;
        self.ctx_break = false;
        if let Some(expr) = special::parse(self, name, start, outer, env)? {
            if env.sequence_expansion() && sequence_in_special_form(&expr) {
                return Err(sequence_not_valid(text, expr.span));
            }
            return Ok(expr);
        }
        let (mut args, close) = self.collect_arguments(env)?;
        let mut expanded = false;
        if env.sequence_expansion() {
            args = args
                .into_iter()
                .map(|arg| {
                    if !matches!(
                        arg.kind,
                        ExprKind::MultiVariable(_) | ExprKind::MultiGlobal(_)
                    ) {
                        return arg;
                    }
                    expanded = true;
                    let span = arg.span;
                    Expr {
                        kind: ExprKind::Call(Call::new(
                            Name {
                                text: SEQUENCE_EXPANSION.to_string(),
                                span,
                            },
                            vec![arg],
                            false,
                        )),
                        span,
                    }
                })
                .collect();
        }
        expanded |= args
            .iter()
            .any(|a| matches!(&a.kind, ExprKind::Call(c) if c.is_expansion()));
        if text == "expand$"
            && args
                .iter()
                .any(|a| matches!(&a.kind, ExprKind::Call(c) if c.is_hidden_expansion()))
        {
            return Err(sequence_not_valid(text, Span::new(start, close.span.end)));
        }
        // With expansions the count is known only at run time, where it is checked.
        if !expanded {
            self.check_arity(text, arity, args.len(), Span::new(start, close.span.end))?;
        }
        if let Some(diag) = env.check_constant_arguments(text, &args) {
            return Err(diag);
        }
        let span = Span::new(start, close.span.end);
        let defining = matches!(&self.defining, Some((d, _)) if d == text);
        let builtin = !defining && env.binds_to_builtin(text);
        Ok(Expr {
            kind: ExprKind::Call(Call::new(self.name(name), args, builtin)),
            span,
        })
    }

    /// The arity of a function, counting the deffunction being defined as known.
    fn lookup_function(&self, name: &str, env: &mut dyn ParseEnv) -> Option<Arity> {
        match &self.defining {
            Some((defining, arity)) if defining == name => Some(*arity),
            _ => env.function_arity(name),
        }
    }

    pub(super) fn check_arity(
        &self,
        name: &str,
        arity: Arity,
        count: usize,
        span: Span,
    ) -> PResult<()> {
        let message = if count < arity.min {
            if arity.max == Some(arity.min) {
                Some(format!("exactly {}", plural_arguments(arity.min)))
            } else {
                Some(format!("at least {}", plural_arguments(arity.min)))
            }
        } else {
            match arity.max {
                Some(max) if count > max && max == arity.min => {
                    Some(format!("exactly {}", plural_arguments(max)))
                }
                Some(max) if count > max => Some(format!("no more than {}", plural_arguments(max))),
                _ => None,
            }
        };
        match message {
            None => Ok(()),
            Some(expected) => Err(Diagnostic::error(
                Some(ErrorId::ARGACCES1),
                format!("Function '{name}' expected {expected}."),
                span,
            )
            .without_newline()
            .with_label(format!("called with {}", plural_arguments(count)))),
        }
    }

    /// The arguments of a call up to its `)`, spaced as CLIPS prints them.
    pub(super) fn collect_arguments(
        &mut self,
        env: &mut dyn ParseEnv,
    ) -> PResult<(Vec<Expr>, Token)> {
        let mut args = Vec::new();
        loop {
            self.pp.save(" ");
            match self.argument(env)? {
                Some(arg) => args.push(arg),
                None => {
                    self.pp.rewrite_tail(")");
                    let close = self.tokens[self.pos - 1];
                    return Ok((args, close));
                }
            }
        }
    }

    /// CLIPS's `GroupActions`: expressions one per line until a token that is not an
    /// expression, or until `end_word` (e.g. `else`).
    pub(super) fn group_actions(
        &mut self,
        first: Option<Token>,
        end_word: Option<&str>,
        env: &mut dyn ParseEnv,
    ) -> PResult<Actions> {
        let mut exprs = Vec::new();
        let mut pending = first;
        loop {
            let tok = match pending.take() {
                Some(t) => t,
                None => self.next_token(),
            };
            if let Some(word) = end_word {
                if self.is_symbol(tok, word) {
                    return Ok(Actions { exprs, end: tok });
                }
            }
            self.last_action_start = tok;
            let expr = match tok.kind {
                TokenKind::LParen => self.call_after_lparen(tok, env)?,
                kind if kind.is_constant() || kind.is_variable() => self.atom(tok)?,
                _ => return Ok(Actions { exprs, end: tok }),
            };
            exprs.push(expr);
            self.pp.newline();
        }
    }
}

fn plural_arguments(n: usize) -> String {
    if n == 1 {
        "1 argument".to_string()
    } else {
        format!("{n} arguments")
    }
}

fn is_sequence(e: &Expr) -> bool {
    matches!(
        e.kind,
        ExprKind::MultiVariable(_) | ExprKind::MultiGlobal(_)
    )
}

/// While sequence-operator recognition is on, CLIPS refuses `$?x` as an argument of `if`,
/// `while`, `progn` and `return` themselves.
fn sequence_in_special_form(expr: &Expr) -> bool {
    match &expr.kind {
        ExprKind::If(i) => is_sequence(&i.condition),
        ExprKind::While(w) => is_sequence(&w.condition),
        ExprKind::Call(c) if c.name.text == "progn" || c.name.text == "return" => {
            c.args.iter().any(is_sequence)
        }
        _ => false,
    }
}

/// `[EXPRNPSR4]`.
fn sequence_not_valid(function: &str, span: Span) -> Diagnostic {
    Diagnostic::error(
        Some(ErrorId::new("EXPRNPSR", 4)),
        format!("$ Sequence operator not a valid argument for function '{function}'."),
        span,
    )
    .without_newline()
}
