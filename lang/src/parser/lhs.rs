//! The left-hand side of a rule: conditional elements, patterns and the `declare` form.

use super::{PResult, ParseEnv, Parser, TemplateShape};
use crate::ast::*;
use crate::diagnostic::{Diagnostic, ErrorId};
use crate::lexer::{Token, TokenKind};
use crate::source::Span;

/// The parsed LHS of a rule.
pub(super) struct Lhs {
    pub conditions: Vec<CondElem>,
    pub salience: Option<Expr>,
    pub auto_focus: Option<bool>,
    pub arrow: Span,
}

/// How a list of CEs ends.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Terminator {
    Arrow,
    RParen,
}

#[derive(Default)]
struct Declarations {
    salience: Option<Expr>,
    auto_focus: Option<bool>,
}

impl<'s> Parser<'s> {
    /// The CEs of a rule, from `first` (the token after the name and comment) to `=>`.
    pub(super) fn rule_lhs(&mut self, first: Token, env: &mut dyn ParseEnv) -> PResult<Lhs> {
        self.pp.set_indent(3);
        let mut conditions = Vec::new();
        let mut decls = Declarations::default();
        if self.is_symbol(first, "=>") {
            return Ok(Lhs {
                conditions,
                salience: None,
                auto_focus: None,
                arrow: first.span,
            });
        }
        if let Some(ce) = self.lhs_pattern(Some(first), Terminator::Arrow, Some(&mut decls), env)? {
            conditions.push(ce);
        }
        self.pp.newline();
        let (mut rest, arrow) = self.group_patterns(Terminator::Arrow, env)?;
        conditions.append(&mut rest);
        Ok(Lhs {
            conditions,
            salience: decls.salience,
            auto_focus: decls.auto_focus,
            arrow,
        })
    }

    /// CEs one per line until the terminator; returns them and the terminator's span.
    fn group_patterns(
        &mut self,
        end: Terminator,
        env: &mut dyn ParseEnv,
    ) -> PResult<(Vec<CondElem>, Span)> {
        let mut ces = Vec::new();
        loop {
            match self.lhs_pattern(None, end, None, env)? {
                Some(ce) => {
                    ces.push(ce);
                    self.pp.newline();
                }
                None => {
                    let terminator = self.tokens[self.pos - 1].span;
                    self.pp.backup();
                    self.pp.backup();
                    match end {
                        Terminator::RParen => self.pp.save(")"),
                        Terminator::Arrow => {
                            self.pp.newline();
                            self.pp.save("=>");
                        }
                    }
                    return Ok((ces, terminator));
                }
            }
        }
    }

    /// One CE, or `None` at the terminator (or for a `declare`, which yields no CE).
    fn lhs_pattern(
        &mut self,
        first: Option<Token>,
        end: Terminator,
        decls: Option<&mut Declarations>,
        env: &mut dyn ParseEnv,
    ) -> PResult<Option<CondElem>> {
        let tok = match first {
            Some(t) => t,
            None => self.next_token(),
        };
        match tok.kind {
            TokenKind::LParen => {
                let head = self.next_token();
                if head.kind != TokenKind::Symbol {
                    return Err(self.syntax_error(
                        "the first field of a pattern",
                        head,
                        "a symbol",
                    ));
                }
                self.enter(head.span)?;
                let result = self.nested(|p| p.ce_after_head(tok, head, decls, env));
                self.leave();
                result
            }
            TokenKind::SfVar => self.assignment(tok, env).map(Some),
            TokenKind::Symbol if end == Terminator::Arrow && self.text(tok) == "=>" => Ok(None),
            TokenKind::RParen if end == Terminator::RParen => Ok(None),
            _ => Err(self.syntax_error("defrule", tok, "a conditional element")),
        }
    }

    fn ce_after_head(
        &mut self,
        open: Token,
        head: Token,
        decls: Option<&mut Declarations>,
        env: &mut dyn ParseEnv,
    ) -> PResult<Option<CondElem>> {
        let word = self.text(head);
        if word == "declare" {
            if let Some(decls) = decls {
                self.declaration(decls, env)?;
                return Ok(None);
            }
        }
        let kind = match word {
            "test" => {
                self.pp.save(" ");
                let open_call = self.next_token();
                if open_call.kind != TokenKind::LParen {
                    return Err(self.syntax_error("function calls", open_call, "`(`"));
                }
                let expr = self.call_after_lparen(open_call, env)?;
                let close = self.next_token();
                if close.kind != TokenKind::RParen {
                    return Err(self.syntax_error("test conditional element", close, "`)`"));
                }
                CondElemKind::Test(expr)
            }
            "and" | "or" | "not" | "exists" | "forall" | "logical" => {
                self.connected_pattern(head, env)?
            }
            _ => CondElemKind::Pattern(self.simple_pattern(head, None, env)?),
        };
        Ok(Some(CondElem {
            kind,
            span: Span::new(open.span.start, self.last_end()),
        }))
    }

    /// `(and ...)`, `(or ...)`, `(not ...)`, `(exists ...)`, `(forall ...)`, `(logical ...)`.
    fn connected_pattern(&mut self, head: Token, env: &mut dyn ParseEnv) -> PResult<CondElemKind> {
        let word = self.text(head);
        self.pp.indent_by(5);
        match word {
            "or" => self.pp.save("  "),
            "and" | "not" => self.pp.save(" "),
            _ => self.pp.newline(),
        }
        let error_ce = format!("the {word} conditional element");
        if word == "logical" && self.within_not {
            self.pp.outdent_by(5);
            return Err(Diagnostic::error(
                Some(ErrorId::new("RULELHS", 1)),
                "The logical CE cannot be used within a not/exists/forall CE.",
                head.span,
            ));
        }
        let outer_not = self.within_not;
        if matches!(word, "not" | "exists" | "forall") {
            self.within_not = true;
        }
        let group = self.group_patterns(Terminator::RParen, env);
        self.within_not = outer_not;
        self.pp.outdent_by(5);
        let (mut ces, close) = group?;
        let close_tok = Token {
            kind: TokenKind::RParen,
            span: close,
        };
        if ces.is_empty() {
            return Err(self.syntax_error(&error_ce, close_tok, "a conditional element"));
        }
        Ok(match word {
            "not" => {
                if ces.len() > 1 {
                    return Err(self.syntax_error(
                        &error_ce,
                        close_tok,
                        "exactly one conditional element",
                    ));
                }
                CondElemKind::Not(Box::new(ces.remove(0)))
            }
            "forall" => {
                if ces.len() < 2 {
                    return Err(self.syntax_error(
                        &error_ce,
                        close_tok,
                        "at least two conditional elements",
                    ));
                }
                CondElemKind::Forall(ces)
            }
            "and" => CondElemKind::And(ces),
            "or" => CondElemKind::Or(ces),
            "exists" => CondElemKind::Exists(ces),
            _ => CondElemKind::Logical(ces),
        })
    }

    /// `?f <- (pattern)`
    fn assignment(&mut self, var: Token, env: &mut dyn ParseEnv) -> PResult<CondElem> {
        if self.within_not {
            return Err(Diagnostic::error(
                Some(ErrorId::new("RULELHS", 2)),
                "A pattern CE cannot be bound to a pattern-address within a not CE",
                var.span,
            ));
        }
        self.pp.save(" ");
        let arrow = self.next_token();
        if !self.is_symbol(arrow, "<-") {
            return Err(self.syntax_error("binding patterns", arrow, "`<-`"));
        }
        self.pp.save(" ");
        let open = self.next_token();
        if open.kind != TokenKind::LParen {
            return Err(self.syntax_error("binding patterns", open, "a pattern"));
        }
        let head = self.next_token();
        self.enter(head.span)?;
        let pattern = self.simple_pattern(head, Some(self.var_name(var)), env);
        self.leave();
        Ok(CondElem {
            kind: CondElemKind::Pattern(pattern?),
            span: Span::new(var.span.start, self.last_end()),
        })
    }

    /// A pattern whose relation token `head` was just read.
    fn simple_pattern(
        &mut self,
        head: Token,
        binding: Option<Name>,
        env: &mut dyn ParseEnv,
    ) -> PResult<Pattern> {
        if head.kind != TokenKind::Symbol {
            return Err(self.syntax_error("the first field of a pattern", head, "a symbol"));
        }
        let relation = self.name(head);
        if relation.text == "=" || relation.text == ":" {
            return Err(self.syntax_error("the field field of a pattern", head, "a relation name"));
        }
        if relation.text.contains("::") {
            return Err(super::construct::module_specifier(head.span));
        }
        let shape = env.template_shape(&relation.text);
        if !matches!(shape, TemplateShape::Slots(_)) {
            env.ordered_relation_read(&relation.text);
        }
        let items = match shape {
            TemplateShape::Slots(slots) => self.template_pattern(&relation, Some(&slots), env)?,
            TemplateShape::Ordered => self.ordered_pattern(env)?,
            TemplateShape::Unknown => {
                if self.peek().kind == TokenKind::LParen {
                    self.template_pattern(&relation, None, env)?
                } else {
                    self.ordered_pattern(env)?
                }
            }
        };
        Ok(Pattern {
            binding,
            relation,
            items,
        })
    }

    /// The fields of an ordered pattern after its relation.
    fn ordered_pattern(&mut self, env: &mut dyn ParseEnv) -> PResult<Vec<PatternItem>> {
        self.pp.save(" ");
        let tok = self.next_token();
        if matches!(tok.kind, TokenKind::Bar | TokenKind::Amp) {
            return Err(self.syntax_error(
                "the first field of a pattern",
                tok,
                "a field constraint",
            ));
        }
        let (constraints, end) = self.restrictions(tok, true, env)?;
        if end.kind != TokenKind::RParen {
            self.respace(end);
            return Err(self.syntax_error("fact patterns", end, "a field constraint or `)`"));
        }
        if constraints.is_empty() {
            self.pp.rewrite_tail(")");
        }
        Ok(constraints.into_iter().map(PatternItem::Field).collect())
    }

    /// The slots of a template pattern; `slots` is `None` when the template is not known.
    fn template_pattern(
        &mut self,
        relation: &Name,
        slots: Option<&[super::SlotShape]>,
        env: &mut dyn ParseEnv,
    ) -> PResult<Vec<PatternItem>> {
        const WHAT: &str = "deftemplate patterns";
        let mut items: Vec<PatternItem> = Vec::new();
        let mut tok = self.next_token();
        if matches!(tok.kind, TokenKind::Bar | TokenKind::Amp) {
            return Err(self.syntax_error(WHAT, tok, "a slot"));
        }
        while tok.kind != TokenKind::RParen {
            self.respace(tok);
            if tok.kind != TokenKind::LParen {
                return Err(self.syntax_error(WHAT, tok, "`(slot ...)`"));
            }
            let slot_tok = self.next_token();
            if slot_tok.kind != TokenKind::Symbol {
                return Err(self.syntax_error(WHAT, slot_tok, "a slot name"));
            }
            let name = self.name(slot_tok);
            let multi = match slots {
                Some(slots) => match slots.iter().find(|s| s.name == name.text) {
                    Some(s) => Some(s.multi),
                    None => {
                        return Err(super::errors::invalid_slot(
                            &name.text,
                            &relation.text,
                            slot_tok.span,
                        ))
                    }
                },
                None => None,
            };
            if items
                .iter()
                .any(|i| matches!(i, PatternItem::Slot(s) if s.name.text == name.text))
            {
                return Err(super::errors::already_parsed(
                    &format!("slot '{}'", name.text),
                    slot_tok.span,
                ));
            }
            self.pp.save(" ");
            let first = self.next_token();
            let is_multi = multi.unwrap_or(true);
            let (constraints, end) = self.restrictions(first, is_multi, env)?;
            if multi == Some(false) {
                if constraints.is_empty() {
                    return Err(self.syntax_error("defrule", end, "a field constraint"));
                }
                if constraints[0]
                    .alternatives
                    .iter()
                    .flatten()
                    .any(|t| matches!(t.kind, TermKind::MultiVariable(_) | TermKind::MultiWildcard))
                {
                    return Err(Diagnostic::error(
                        Some(ErrorId::new("TMPLTDEF", 2)),
                        format!(
                            "The single field slot '{}' can only contain a single field value.",
                            name.text
                        ),
                        constraints[0].span,
                    ));
                }
            }
            if end.kind != TokenKind::RParen {
                self.respace(end);
                return Err(self.syntax_error(WHAT, end, "`)`"));
            }
            if constraints.is_empty() && is_multi {
                self.pp.rewrite_tail(")");
            }
            let span = Span::new(tok.span.start, end.span.end);
            items.push(PatternItem::Slot(SlotPattern {
                name,
                constraints,
                span,
            }));
            tok = self.next_token();
        }
        Ok(items)
    }

    /// `(declare (salience <expr>) (auto-focus TRUE|FALSE))`
    fn declaration(&mut self, decls: &mut Declarations, env: &mut dyn ParseEnv) -> PResult<()> {
        const WHAT: &str = "declare statement";
        self.pp.save(" ");
        let open = self.next_token();
        if open.kind != TokenKind::LParen {
            return Err(self.syntax_error(WHAT, open, "`(salience ...)` or `(auto-focus ...)`"));
        }
        loop {
            let item = self.next_token();
            if item.kind != TokenKind::Symbol {
                return Err(self.syntax_error(WHAT, item, "`salience` or `auto-focus`"));
            }
            match self.text(item) {
                "salience" => {
                    if decls.salience.is_some() {
                        return Err(already_parsed("salience declaration", item.span));
                    }
                    self.pp.save(" ");
                    let value = self.atom_or_expression(None, env)?;
                    check_salience_constant(&value)?;
                    env.check_salience(&value)?;
                    decls.salience = Some(value);
                }
                "auto-focus" => {
                    if decls.auto_focus.is_some() {
                        return Err(already_parsed("auto-focus declaration", item.span));
                    }
                    self.pp.save(" ");
                    let value = self.next_token();
                    decls.auto_focus = Some(match (value.kind, self.text(value)) {
                        (TokenKind::Symbol, "TRUE") => true,
                        (TokenKind::Symbol, "FALSE") => false,
                        _ => {
                            return Err(self.syntax_error(
                                "auto-focus statement",
                                value,
                                "TRUE or FALSE",
                            ))
                        }
                    });
                }
                _ => return Err(self.syntax_error(WHAT, item, "`salience` or `auto-focus`")),
            }
            let close = self.next_token();
            if close.kind != TokenKind::RParen {
                self.respace(close);
                return Err(self.syntax_error(WHAT, close, "`)`"));
            }
            let next = self.next_token();
            match next.kind {
                TokenKind::RParen => return Ok(()),
                TokenKind::LParen => {
                    self.pp.backup();
                    self.pp.save(" (");
                }
                _ => return Err(self.syntax_error(WHAT, next, "`(` or `)`")),
            }
        }
    }
}

/// CLIPS evaluates the salience as soon as it is read: a constant must be an integer in
/// -10000..=10000. (Expressions are evaluated by the environment's
/// [`ParseEnv::check_salience`].)
fn check_salience_constant(value: &Expr) -> PResult<()> {
    match &value.kind {
        ExprKind::Literal(Literal::Integer(i)) if !(-10000..=10000).contains(i) => {
            Err(Diagnostic::error(
                Some(ErrorId::new("PRNTUTIL", 9)),
                "Salience value out of range -10000 to 10000.",
                value.span,
            ))
        }
        ExprKind::Literal(Literal::Integer(_)) => Ok(()),
        ExprKind::Literal(_) => Err(Diagnostic::error(
            Some(ErrorId::new("PRNTUTIL", 10)),
            "Salience value must be an integer value.",
            value.span,
        )),
        _ => Ok(()),
    }
}

fn already_parsed(what: &str, span: Span) -> Diagnostic {
    super::errors::already_parsed(what, span)
}
