//! Field constraints inside patterns: `?x&~red|blue`, `:(pred ...)`, `=(expr ...)`, `?`, `$?`.

use super::{PResult, ParseEnv, Parser};
use crate::ast::{Constraint, Term, TermKind};
use crate::diagnostic::{Diagnostic, ErrorId};
use crate::lexer::{Token, TokenKind};
use crate::source::Span;

impl<'s> Parser<'s> {
    /// The constraints of one field (`multi == false`) or of a sequence of fields, starting at
    /// `tok`; returns them and the token after them.
    pub(super) fn restrictions(
        &mut self,
        mut tok: Token,
        multi: bool,
        env: &mut dyn ParseEnv,
    ) -> PResult<(Vec<Constraint>, Token)> {
        let mut out = Vec::new();
        while tok.kind != TokenKind::RParen {
            let constraint = match tok.kind {
                TokenKind::SfWildcard | TokenKind::MfWildcard => {
                    let kind = if tok.kind == TokenKind::SfWildcard {
                        TermKind::Wildcard
                    } else {
                        TermKind::MultiWildcard
                    };
                    let term = Term {
                        negated: false,
                        kind,
                        span: tok.span,
                    };
                    let c = Constraint {
                        alternatives: vec![vec![term]],
                        span: tok.span,
                    };
                    tok = self.next_token();
                    c
                }
                _ => {
                    let (c, next) = self.connected_constraint(tok, env)?;
                    tok = next;
                    c
                }
            };
            if tok.kind != TokenKind::RParen && multi {
                self.respace(tok);
            }
            out.push(constraint);
            if !multi {
                break;
            }
        }
        Ok((out, tok))
    }

    /// `term (& term | '|' term)*`; returns the constraint and the token after it.
    fn connected_constraint(
        &mut self,
        first: Token,
        env: &mut dyn ParseEnv,
    ) -> PResult<(Constraint, Token)> {
        let start = first.span.start;
        let mut alternatives = vec![vec![self.term(first, env)?]];
        let mut tok = self.next_token();
        while matches!(tok.kind, TokenKind::Bar | TokenKind::Amp) {
            let connector = tok.kind;
            let next = self.next_token();
            let term = self.term(next, env)?;
            if connector == TokenKind::Bar {
                alternatives.push(vec![term]);
            } else {
                alternatives.last_mut().expect("never empty").push(term);
            }
            tok = self.next_token();
        }
        let end = alternatives
            .iter()
            .flatten()
            .map(|t| t.span.end)
            .max()
            .unwrap_or(start);
        let constraint = Constraint {
            alternatives,
            span: Span::new(start, end),
        };
        check_variable_mixing(&constraint, &*env)?;
        Ok((constraint, tok))
    }

    /// One term, possibly negated with `~`.
    fn term(&mut self, mut tok: Token, env: &mut dyn ParseEnv) -> PResult<Term> {
        let start = tok.span.start;
        let negated = tok.kind == TokenKind::Tilde;
        if negated {
            tok = self.next_token();
        }
        let kind = match tok.kind {
            TokenKind::Symbol if matches!(self.text(tok), "=" | ":") => {
                let open = self.next_token();
                if open.kind != TokenKind::LParen {
                    return Err(self.syntax_error("function calls", open, "`(`"));
                }
                let call = self.call_after_lparen(open, env)?;
                if self.text(tok) == "=" {
                    TermKind::ReturnValue(call)
                } else {
                    TermKind::Predicate(call)
                }
            }
            TokenKind::SfVar => TermKind::Variable(self.var_name(tok).text),
            TokenKind::MfVar => TermKind::MultiVariable(self.var_name(tok).text),
            kind if kind.is_constant() => TermKind::Literal(self.literal(tok)),
            _ => return Err(self.syntax_error("defrule", tok, "a field constraint")),
        };
        Ok(Term {
            negated,
            kind,
            span: Span::new(start, self.last_end()),
        })
    }
}

/// CLIPS refuses a field constraint that mixes single-field terms (variables, constants,
/// `=(...)` of a function returning one field) with multifield ones (multifield variables,
/// `=(...)` of a function returning a multifield).
fn check_variable_mixing(c: &Constraint, env: &dyn ParseEnv) -> PResult<()> {
    let multifield_call = |e: &crate::ast::Expr| match &e.kind {
        crate::ast::ExprKind::Call(call) => env.returns_multifield(&call.name.text),
        _ => false,
    };
    let terms = || c.alternatives.iter().flatten();
    let single = terms().any(|t| match &t.kind {
        TermKind::Variable(_) | TermKind::Literal(_) => true,
        TermKind::ReturnValue(e) => !multifield_call(e),
        _ => false,
    });
    let multi = terms().any(|t| match &t.kind {
        TermKind::MultiVariable(_) => true,
        TermKind::ReturnValue(e) => multifield_call(e),
        _ => false,
    });
    if single && multi {
        return Err(Diagnostic::error(
            Some(ErrorId::new("PATTERN", 2)),
            "Single and multifield constraints cannot be mixed in a field constraint.",
            c.span,
        ));
    }
    Ok(())
}
