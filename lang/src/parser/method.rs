//! `defgeneric` and `defmethod`: the method's index, comment and parameter restrictions
//! (classes and a query), with CLIPS's `GENRCPSR` errors, pretty-printed as CLIPS prints them.

use super::{Arity, Named, PResult, ParseEnv, Parser};
use crate::ast::*;
use crate::diagnostic::{Diagnostic, ErrorId};
use crate::lexer::TokenKind;
use crate::source::Span;

impl<'s> Parser<'s> {
    pub(super) fn defgeneric(&mut self, env: &mut dyn ParseEnv) -> PResult<ConstructKind> {
        self.pp.set_indent(3);
        let (name, comment, close) = self.name_and_comment("defgeneric", true, env)?;
        if close.kind != TokenKind::RParen {
            return Err(Diagnostic::error(
                Some(ErrorId::new("GENRCPSR", 1)),
                "Expected ')' to complete defgeneric.",
                close.span,
            )
            .without_newline());
        }
        if let Some(diag) = env.check_procedure_name("defgeneric", &name.name) {
            return Err(diag);
        }
        self.pp.save("\n");
        Ok(ConstructKind::Defgeneric(Defgeneric { name, comment }))
    }

    pub(super) fn defmethod(&mut self, env: &mut dyn ParseEnv) -> PResult<ConstructKind> {
        self.pp.set_indent(3);
        let tok = self.next_token();
        if tok.kind != TokenKind::Symbol {
            return Err(Diagnostic::error(
                Some(ErrorId::CSTRCPSR2),
                "Missing name for defgeneric construct.",
                tok.span,
            ));
        }
        let text = self.text(tok);
        let name = match text.split_once("::") {
            Some((m, n)) => QualifiedName {
                module: Some(m.to_string()),
                name: n.to_string(),
                span: tok.span,
            },
            None => {
                self.qualify_last_name(text, env);
                QualifiedName {
                    module: None,
                    name: text.to_string(),
                    span: tok.span,
                }
            }
        };
        if let Some(diag) = env.check_import_conflict("defgeneric", &name.name) {
            return Err(diag);
        }
        self.named = Some(Named {
            keyword: "defmethod",
            name: name.name.clone(),
            span: name.span,
        });
        let mut next = self.next_token();
        let mut index = None;
        if next.kind == TokenKind::Integer {
            self.respace(next);
            if let Literal::Integer(i) = self.literal(next) {
                if i < 1 || i > i64::from(u16::MAX) {
                    return Err(Diagnostic::error(
                        Some(ErrorId::new("GENRCPSR", 6)),
                        "Method index out of range.",
                        next.span,
                    )
                    .without_newline());
                }
                index = Some(i);
            }
            next = self.next_token();
        }
        let mut comment = None;
        if matches!(next.kind, TokenKind::String | TokenKind::UnterminatedString) {
            self.respace(next);
            comment = Some(crate::lexer::unescape_string(self.text(next)));
            next = self.next_token();
        }
        if next.kind != TokenKind::RParen {
            self.pp.backup();
            self.pp.newline();
            let form = self.print_form(next);
            self.pp.save(&form);
        }
        if let Some(diag) = env.check_procedure_name("defmethod", &name.name) {
            return Err(diag);
        }
        if next.kind != TokenKind::LParen {
            return Err(Diagnostic::error(
                Some(ErrorId::new("GENRCPSR", 7)),
                "Expected a '(' to begin method parameter restrictions.",
                next.span,
            )
            .without_newline());
        }
        let (params, rest) = self.method_params(env)?;
        // A call of the generic itself in the body is a generic call: dispatch, not the
        // reader, decides whether some method takes its arguments.
        self.defining = Some((name.name.clone(), Arity::ANY));
        self.pp.newline();
        let mut known: rustc_hash::FxHashSet<String> = params
            .iter()
            .chain(rest.iter())
            .map(|p| p.name.text.clone())
            .collect();
        known.insert("current-argument".to_string());
        let queries: Vec<Expr> = params
            .iter()
            .chain(rest.iter())
            .filter_map(|p| p.query.clone())
            .collect();
        super::scope::check_actions(&queries, &known, "method", env)?;
        if let Some(diag) = env.check_method(&name.name, index, &params, rest.as_ref()) {
            return Err(diag);
        }
        (self.ctx_return, self.ctx_break) = (true, false);
        let actions = self.group_actions(None, None, env)?;
        if actions.end.kind != TokenKind::RParen {
            return Err(self.syntax_error("defmethod", actions.end, "an action or `)`"));
        }
        let known = params
            .iter()
            .chain(rest.iter())
            .map(|p| p.name.text.clone())
            .collect();
        super::scope::check_actions(&actions.exprs, &known, "method", env)?;
        self.pp.rewrite_tail(")");
        self.pp.save("\n");
        Ok(ConstructKind::Defmethod(Defmethod {
            name,
            index,
            comment,
            params,
            rest,
            body: actions.exprs,
        }))
    }

    /// Method parameters after the list's `(`: `?x`, `(?x TYPE* [query])`, `$?r`, `($?r ...)`.
    fn method_params(
        &mut self,
        env: &mut dyn ParseEnv,
    ) -> PResult<(Vec<MethodParam>, Option<MethodParam>)> {
        let mut params: Vec<MethodParam> = Vec::new();
        let mut rest: Option<MethodParam> = None;
        let mut first = true;
        loop {
            let tok = self.next_token();
            if tok.kind == TokenKind::RParen {
                return Ok((params, rest));
            }
            if !first {
                self.pp.backup();
                self.pp.indent_by(1);
                self.pp.newline();
                self.pp.outdent_by(1);
                let form = self.print_form(tok);
                self.pp.save(&form);
            }
            first = false;
            if rest.is_some() {
                return Err(super::errors::parameter_after_wildcard(tok.span));
            }
            let (var, param) = match tok.kind {
                TokenKind::SfVar | TokenKind::MfVar => (
                    tok,
                    MethodParam {
                        name: self.var_name(tok),
                        types: Vec::new(),
                        query: None,
                        span: tok.span,
                    },
                ),
                TokenKind::LParen => {
                    let var = self.next_token();
                    if !matches!(var.kind, TokenKind::SfVar | TokenKind::MfVar) {
                        return Err(Diagnostic::error(
                            Some(ErrorId::new("GENRCPSR", 8)),
                            "Expected a variable for parameter specification.",
                            var.span,
                        )
                        .without_newline());
                    }
                    // CLIPS reports a repeated name as soon as it reads it.
                    let var_name = self.var_name(var).text;
                    if params
                        .iter()
                        .chain(rest.iter())
                        .any(|p| p.name.text == var_name)
                    {
                        return Err(super::errors::duplicate_parameter(var.span));
                    }
                    let mut types = Vec::new();
                    let mut query = None;
                    let mut t = self.next_token();
                    while t.kind != TokenKind::RParen {
                        self.respace(t);
                        if query.is_some() {
                            return Err(Diagnostic::error(
                                Some(ErrorId::new("GENRCPSR", 10)),
                                "Query must be last in parameter restriction.",
                                t.span,
                            )
                            .without_newline());
                        }
                        match t.kind {
                            TokenKind::Symbol => {
                                if !env.class_exists(self.text(t)) {
                                    return Err(Diagnostic::error(
                                        Some(ErrorId::new("GENRCPSR", 14)),
                                        "Unknown class in method.",
                                        t.span,
                                    )
                                    .without_newline());
                                }
                                let class = self.text(t);
                                if let Some(diag) = restriction_class_error(&types, class, t.span) {
                                    return Err(diag);
                                }
                                types.push(self.name(t));
                            }
                            TokenKind::LParen => {
                                let q = self.call_after_lparen(t, env)?;
                                let mut binds = false;
                                super::special::visit(&q, &mut |e| {
                                    // A global may be bound (CLIPS records local binds only).
                                    binds |= matches!(&e.kind, ExprKind::Bind(b) if matches!(b.target, BindTarget::Local(_)))
                                });
                                if binds {
                                    return Err(Diagnostic::error(
                                        Some(ErrorId::new("GENRCPSR", 12)),
                                        "Binds are not allowed in query expressions.",
                                        q.span,
                                    )
                                    .without_newline());
                                }
                                query = Some(q);
                            }
                            TokenKind::GlobalVar => query = Some(self.atom(t)?),
                            _ => {
                                return Err(Diagnostic::error(
                                    Some(ErrorId::new("GENRCPSR", 13)),
                                    "Expected a valid class name or query.",
                                    t.span,
                                )
                                .without_newline())
                            }
                        }
                        t = self.next_token();
                    }
                    if types.is_empty() && query.is_none() {
                        return Err(Diagnostic::error(
                            Some(ErrorId::new("GENRCPSR", 13)),
                            "Expected a valid class name or query.",
                            t.span,
                        )
                        .without_newline());
                    }
                    let span = Span::new(tok.span.start, self.last_end());
                    (
                        var,
                        MethodParam {
                            name: self.var_name(var),
                            types,
                            query,
                            span,
                        },
                    )
                }
                _ => {
                    return Err(Diagnostic::error(
                        Some(ErrorId::new("GENRCPSR", 9)),
                        "Expected a variable or '(' for parameter specification.",
                        tok.span,
                    )
                    .without_newline())
                }
            };
            if params
                .iter()
                .chain(rest.iter())
                .any(|p| p.name.text == param.name.text)
            {
                return Err(super::errors::duplicate_parameter(var.span));
            }
            if var.kind == TokenKind::MfVar {
                rest = Some(param);
            } else {
                params.push(param);
            }
        }
    }
}

/// `[GENRCPSR11]` when a restriction names a class twice, `[GENRCPSR15]` when it names a
/// class and one of its superclasses.
fn restriction_class_error(earlier: &[Name], class: &str, span: Span) -> Option<Diagnostic> {
    for other in earlier.iter().map(|n| n.text.as_str()) {
        let message = if other == class {
            "Duplicate classes not allowed in parameter restriction.".to_string()
        } else if crate::classes::is_subclass(class, other) {
            format!("Class '{class}' is redundant.")
        } else if crate::classes::is_subclass(other, class) {
            format!("Class '{other}' is redundant.")
        } else {
            continue;
        };
        let id = if other == class { 11 } else { 15 };
        return Some(
            Diagnostic::error(Some(ErrorId::new("GENRCPSR", id)), message, span).without_newline(),
        );
    }
    None
}
