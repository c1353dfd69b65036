//! The constructs: `defrule`, `deffacts`, `defglobal`, `deffunction`, `defmodule` (and
//! `deftemplate`, in `template.rs`; `defgeneric` and `defmethod`, in `method.rs`), each
//! pretty-printed as CLIPS prints it.

use super::{Arity, Named, PResult, ParseEnv, Parser, TemplateShape};
use crate::ast::*;
use crate::diagnostic::{Diagnostic, ErrorId};
use crate::lexer::{Token, TokenKind};
use crate::source::Span;

/// Parses the construct whose keyword was just read; `start` is the offset of its `(`.
pub(super) fn parse(
    p: &mut Parser<'_>,
    keyword: &'static str,
    start: u32,
    env: &mut dyn ParseEnv,
) -> PResult<Construct> {
    p.pp.save("(");
    p.pp.save(keyword);
    p.pp.save(" ");
    let kind = match keyword {
        "deftemplate" => p.deftemplate(env)?,
        "defrule" => p.defrule(env)?,
        "deffacts" => p.deffacts(env)?,
        "defglobal" => return p.defglobal_start(start, env),
        "deffunction" => p.deffunction(env)?,
        "defmodule" => p.defmodule(env)?,
        "defgeneric" => p.defgeneric(env)?,
        "defmethod" => p.defmethod(env)?,
        "require" => p.require()?,
        _ => p.cool_construct(keyword)?,
    };
    Ok(Construct {
        kind,
        span: Span::new(start, p.last_end()),
        pretty: p.pp.as_str().to_string(),
    })
}

impl<'s> Parser<'s> {
    /// CLIPS's `GetConstructNameAndComment`: the name (qualified with the current module in the
    /// pretty form), an optional comment string, and the token after them (already laid out
    /// on a new line when it is not the closing `)`).
    pub(super) fn name_and_comment(
        &mut self,
        keyword: &'static str,
        qualify: bool,
        env: &mut dyn ParseEnv,
    ) -> PResult<(QualifiedName, Option<String>, Token)> {
        let tok = self.next_token();
        if tok.kind != TokenKind::Symbol {
            return Err(Diagnostic::error(
                Some(ErrorId::CSTRCPSR2),
                format!("Missing name for {keyword} construct."),
                tok.span,
            )
            .with_label("expected a name"));
        }
        let text = self.text(tok);
        let name = match text.find("::") {
            Some(at) => {
                if !qualify {
                    return Err(self.syntax_error("module specifier", tok, "a name without `::`"));
                }
                let (module, rest) = (&text[..at], &text[at + 2..]);
                if module.is_empty() || rest.is_empty() {
                    return Err(self.syntax_error("construct name", tok, "`MODULE::name`"));
                }
                if !env.module_exists(module) {
                    return Err(super::errors::unable_to_find("defmodule", module, tok.span));
                }
                if rest.contains("::") {
                    return Err(self.syntax_error("module specifier", tok, "one `::`"));
                }
                // As in CLIPS, a qualified construct name makes its module current.
                env.set_current_module(module);
                QualifiedName {
                    module: Some(module.to_string()),
                    name: rest.to_string(),
                    span: tok.span,
                }
            }
            None => {
                if qualify {
                    self.qualify_last_name(text, env);
                }
                QualifiedName {
                    module: None,
                    name: text.to_string(),
                    span: tok.span,
                }
            }
        };
        if let Some(diag) = env.check_import_conflict(keyword, &name.name) {
            return Err(diag);
        }
        // CLIPS cannot take a module out while anything refers to it, and a module is
        // referred to once defined (MAIN alone may be defined again).
        if keyword == "defmodule" && name.name != "MAIN" && env.module_defined(&name.name) {
            return Err(Diagnostic::error(
                Some(ErrorId::new("CSTRCPSR", 4)),
                format!(
                    "Cannot redefine defmodule '{}' while it is in use.",
                    name.name
                ),
                name.span,
            ));
        }
        self.named = Some(Named {
            keyword,
            name: name.name.clone(),
            span: name.span,
        });
        let mut next = self.next_token();
        let mut comment = None;
        if matches!(next.kind, TokenKind::String | TokenKind::UnterminatedString) {
            self.respace(next);
            comment = Some(crate::lexer::unescape_string(self.text(next)));
            next = self.next_token();
        }
        if next.kind != TokenKind::RParen {
            self.pp.backup();
            self.pp.save("\n   ");
            let form = self.print_form(next);
            self.pp.save(&form);
        }
        Ok((name, comment, next))
    }

    fn deftemplate(&mut self, env: &mut dyn ParseEnv) -> PResult<ConstructKind> {
        let (name, comment, next) = self.name_and_comment("deftemplate", true, env)?;
        if is_reserved_relation(&name.name) {
            return Err(reserved_symbol(&name.name, "a deftemplate name", name.span));
        }
        let slots = self.template_slots(next, env)?;
        Ok(ConstructKind::Deftemplate(Deftemplate {
            name,
            comment,
            slots,
        }))
    }

    fn defrule(&mut self, env: &mut dyn ParseEnv) -> PResult<ConstructKind> {
        let (name, comment, first) = self.name_and_comment("defrule", true, env)?;
        let lhs = self.rule_lhs(first, env)?;
        self.pp.save("\n   ");
        self.pp.set_indent(3);
        (self.ctx_return, self.ctx_break) = (true, false);
        let actions = self.group_actions(None, None, env)?;
        self.end_with(actions.end);
        if actions.end.kind != TokenKind::RParen {
            return Err(self.syntax_error("defrule", actions.end, "an action or `)`"));
        }
        check_logical_placement(&lhs.conditions, actions.end.span)?;
        let mut known = rustc_hash::FxHashSet::default();
        super::scope::lhs_bindings(&lhs.conditions, &mut known);
        super::scope::check_actions(&actions.exprs, &known, "RHS of defrule", env)?;
        let at = actions.end.span;
        if let Some(mut diag) = super::analysis::misused_pattern_address(&lhs.conditions, at) {
            diag.follow_up
                .extend(super::analysis::unbound_in_lhs(&lhs.conditions, at));
            return Err(diag);
        }
        if let Some(diag) = super::analysis::mixed_variable(&lhs.conditions, at) {
            return Err(diag);
        }
        if let Some(diag) = super::analysis::unbound_in_lhs(&lhs.conditions, at) {
            return Err(diag);
        }
        if let Some(diag) =
            env.check_rule_constraints(&lhs.conditions, &actions.exprs, actions.end.span)
        {
            return Err(diag);
        }
        if let Some(diag) =
            super::analysis::invalid_modify_slot(&lhs.conditions, &actions.exprs, &*env, at)
        {
            return Err(diag);
        }
        self.pp.save("\n");
        Ok(ConstructKind::Defrule(Defrule {
            name,
            comment,
            salience: lhs.salience,
            auto_focus: lhs.auto_focus,
            conditions: lhs.conditions,
            arrow: lhs.arrow,
            actions: actions.exprs,
        }))
    }

    fn deffacts(&mut self, env: &mut dyn ParseEnv) -> PResult<ConstructKind> {
        let (name, comment, mut tok) = self.name_and_comment("deffacts", true, env)?;
        self.pp.set_indent(3);
        let mut facts = Vec::new();
        while tok.kind != TokenKind::RParen {
            if tok.kind != TokenKind::LParen {
                return Err(self.syntax_error("RHS patterns", tok, "a fact"));
            }
            let fact = self.rhs_pattern(tok, env)?;
            if let Some(diag) = env.check_fact(&fact, "deffacts") {
                return Err(diag);
            }
            facts.push(fact);
            self.pp.newline();
            tok = self.next_token();
        }
        if !facts.is_empty() {
            self.pp.rewrite_tail(")");
        }
        if let Some(var) = facts.iter().find_map(local_variable) {
            return Err(Diagnostic::error(
                Some(ErrorId::new("PRNTUTIL", 6)),
                "Local variables can not be accessed by a deffacts construct.",
                var,
            ));
        }
        self.pp.save("\n");
        Ok(ConstructKind::Deffacts(Deffacts {
            name,
            comment,
            facts,
        }))
    }

    /// The next fact of a text of facts (`assert-string`, `load-facts`), as `assert` reads
    /// one; `None` when the next token is not a `(` (the end of the text, or whatever follows
    /// the facts).
    pub fn next_fact(&mut self, env: &mut dyn ParseEnv) -> Option<PResult<Expr>> {
        let open = self.next_token();
        if open.kind != TokenKind::LParen {
            return None;
        }
        let fact = match self.rhs_pattern(open, env) {
            Ok(fact) => fact,
            Err(e) => return Some(Err(e)),
        };
        match env.check_fact(&fact, "assert") {
            Some(diag) => Some(Err(diag)),
            None => Some(Ok(fact)),
        }
    }

    /// The syntax error `assert-string` reports for a text that holds no fact.
    pub fn not_a_fact(&self) -> crate::Diagnostic {
        let at = self.tokens[self.pos.saturating_sub(1)];
        self.syntax_error("RHS patterns", at, "a fact `(relation ...)`")
    }

    /// A fact written in a deffacts or an `assert`: `(relation field*)` or
    /// `(template (slot value*)*)`, kept in call shape; `open` is its `(`.
    pub(super) fn rhs_pattern(&mut self, open: Token, env: &mut dyn ParseEnv) -> PResult<Expr> {
        let head = self.next_token();
        if head.kind != TokenKind::Symbol || matches!(self.text(head), "=" | ":") {
            return Err(self.syntax_error("first field of a RHS pattern", head, "a relation name"));
        }
        self.enter(head.span)?;
        let result = self.nested(|p| p.rhs_pattern_body(open, head, env));
        self.leave();
        result
    }

    fn rhs_pattern_body(
        &mut self,
        open: Token,
        head: Token,
        env: &mut dyn ParseEnv,
    ) -> PResult<Expr> {
        let relation = self.name(head);
        if is_reserved_relation(&relation.text) {
            return Err(reserved_symbol(
                &relation.text,
                "a relation name",
                head.span,
            ));
        }
        if relation.text.contains("::") {
            return Err(module_specifier(head.span));
        }
        let template = env.template_shape(&relation.text);
        if !matches!(template, TemplateShape::Slots(_)) {
            env.ordered_relation_read(&relation.text);
        }
        let args = match template {
            TemplateShape::Slots(slots) => self.template_fact(&relation, &slots, env)?,
            _ => {
                self.pp.save(" ");
                let mut fields = Vec::new();
                loop {
                    let tok = self.next_token();
                    match tok.kind {
                        TokenKind::RParen => break,
                        TokenKind::LParen => fields.push(self.call_after_lparen(tok, env)?),
                        _ if self.is_value_call(self.pos - 1) => {
                            let open = self.next_token();
                            fields.push(self.call_after_lparen(open, env)?);
                        }
                        kind if kind.is_constant() || kind.is_variable() => {
                            fields.push(self.atom(tok)?)
                        }
                        _ => return Err(self.syntax_error("RHS patterns", tok, "a field or `)`")),
                    }
                    self.pp.save(" ");
                }
                self.pp.rewrite_tail(")");
                fields
            }
        };
        let span = Span::new(open.span.start, self.last_end());
        Ok(Expr {
            kind: ExprKind::Call(Call::new(relation, args, false)),
            span,
        })
    }

    /// `=(...)` in a fact: the call's value is the field (`=` written right before `(`).
    /// `i` is the position of the `=` token.
    fn is_value_call(&self, i: usize) -> bool {
        let (Some(eq), Some(open)) = (self.tokens.get(i), self.tokens.get(i + 1)) else {
            return false;
        };
        eq.kind == TokenKind::Symbol
            && self.text(*eq) == "="
            && open.kind == TokenKind::LParen
            && open.span.start == eq.span.end
    }

    /// The slots of a fact of a known template; each slot is kept as a call-shaped
    /// `(slot value*)`.
    fn template_fact(
        &mut self,
        relation: &Name,
        slots: &[super::SlotShape],
        env: &mut dyn ParseEnv,
    ) -> PResult<Vec<Expr>> {
        let mut out: Vec<Expr> = Vec::new();
        loop {
            let tok = self.next_token();
            if tok.kind == TokenKind::RParen {
                return Ok(out);
            }
            self.respace(tok);
            if tok.kind != TokenKind::LParen {
                return Err(self.syntax_error("deftemplate pattern", tok, "`(slot value...)`"));
            }
            let slot_tok = self.next_token();
            if slot_tok.kind != TokenKind::Symbol {
                return Err(self.syntax_error("deftemplate pattern", slot_tok, "a slot name"));
            }
            let name = self.name(slot_tok);
            let Some(shape) = slots.iter().find(|s| s.name == name.text) else {
                return Err(super::errors::invalid_slot(
                    &name.text,
                    &relation.text,
                    slot_tok.span,
                ));
            };
            if out
                .iter()
                .any(|e| matches!(&e.kind, ExprKind::Call(c) if c.name.text == name.text))
            {
                return Err(super::errors::already_parsed(
                    &format!("slot '{}'", name.text),
                    slot_tok.span,
                ));
            }
            let single_error = |span: Span| super::analysis::single_field_slot(&name.text, span);
            let mut values = Vec::new();
            let close = loop {
                self.pp.save(" ");
                // The file ends inside the slot: CLIPS takes the end for one more value.
                let next = self.peek();
                if next.kind == TokenKind::Eof {
                    if !shape.multi && !values.is_empty() {
                        return Err(single_error(next.span));
                    }
                    return Err(self.syntax_error("deftemplate pattern", next, "`)`"));
                }
                if self.is_value_call(self.pos) {
                    self.next_token();
                    let open = self.next_token();
                    let value = self.call_after_lparen(open, env)?;
                    // As CLIPS, a single-field slot's value is checked as soon as it is
                    // read (the error shows the construct up to it).
                    if !shape.multi
                        && (!values.is_empty()
                            || super::analysis::never_single_field(&value, &*env))
                    {
                        return Err(single_error(value.span));
                    }
                    values.push(value);
                    continue;
                }
                match self.argument(env)? {
                    Some(value) => {
                        let multi_variable = matches!(value.kind, ExprKind::MultiVariable(_));
                        if !shape.multi
                            && (!values.is_empty()
                                || multi_variable
                                || super::analysis::never_single_field(&value, &*env))
                        {
                            return Err(single_error(value.span));
                        }
                        values.push(value);
                    }
                    None => {
                        self.pp.rewrite_tail(")");
                        break self.tokens[self.pos - 1];
                    }
                }
            };
            if !shape.multi && values.is_empty() {
                return Err(single_error(close.span));
            }
            let span = Span::new(tok.span.start, close.span.end);
            let slot = Expr {
                kind: ExprKind::Call(Call::new(name, values, false)),
                span,
            };
            if let Some(diag) = env.check_fact_slot(&relation.text, &slot) {
                return Err(diag);
            }
            out.push(slot);
        }
    }

    /// The header of a defglobal and its first variable; later variables come from
    /// [`Parser::continue_construct`].
    fn defglobal_start(&mut self, start: u32, env: &mut dyn ParseEnv) -> PResult<Construct> {
        self.pp.set_indent(3);
        let tok = self.next_token();
        let module = if tok.kind == TokenKind::Symbol {
            let text = self.text(tok);
            if text.contains("::") {
                return Err(self.syntax_error("defglobal", tok, "a module name"));
            }
            if !env.module_exists(text) {
                return Err(super::errors::unable_to_find("defmodule", text, tok.span));
            }
            self.pp.save(" ");
            Some(self.name(tok))
        } else {
            self.pp.backup();
            let module = env.current_module().to_string();
            self.pp.save(&module);
            self.pp.save(" ");
            let form = self.print_form(tok);
            self.pp.save(&form);
            None
        };
        let first = if module.is_some() { None } else { Some(tok) };
        self.defglobal_module = Some(
            module
                .as_ref()
                .map_or_else(|| env.current_module().to_string(), |m| m.text.clone()),
        );
        self.global_definition(first, module, start, env)
    }

    /// The next `?*x* = <expr>` of a defglobal whose earlier variables were returned.
    fn global_definition(
        &mut self,
        first: Option<Token>,
        module: Option<Name>,
        start: u32,
        env: &mut dyn ParseEnv,
    ) -> PResult<Construct> {
        let tok = match first {
            Some(t) => t,
            None => self.next_token(),
        };
        let done = |p: &mut Self, globals| {
            p.defglobal_module = None;
            Ok(Construct {
                kind: ConstructKind::Defglobal(Defglobal {
                    module: module.clone(),
                    globals,
                }),
                span: Span::new(start, p.last_end()),
                pretty: String::new(),
            })
        };
        if tok.kind == TokenKind::RParen {
            return done(self, Vec::new());
        }
        // CLIPS's load progress mark `:` comes with each variable name it reads.
        self.named = None;
        if tok.kind != TokenKind::GlobalVar {
            self.defglobal_module = None;
            return Err(self.syntax_error("defglobal", tok, "`?*name*`"));
        }
        let name = self.var_name(tok);
        self.named = Some(Named {
            keyword: "defglobal",
            name: name.text.clone(),
            span: name.span,
        });
        self.pp.save(" ");
        let eq = self.next_token();
        if !self.is_symbol(eq, "=") {
            self.defglobal_module = None;
            return Err(self.syntax_error("defglobal", eq, "`=`"));
        }
        self.pp.save(" ");
        let value = match self.atom_or_expression(None, env) {
            Ok(v) => v,
            Err(e) => {
                self.defglobal_module = None;
                return Err(e);
            }
        };
        self.pp.save(")");
        let pretty = self.pp.as_str().to_string();
        let span = Span::new(tok.span.start, value.span.end);
        let construct = Construct {
            kind: ConstructKind::Defglobal(Defglobal {
                module,
                globals: vec![GlobalDef { name, value, span }],
            }),
            span: Span::new(start, self.last_end()),
            pretty,
        };
        // The next variable is read with a fresh buffer, as CLIPS does.
        let module_name = self.defglobal_module.clone().unwrap_or_default();
        self.pp.clear();
        self.pp.set_indent(3);
        self.pp.save("(defglobal ");
        self.pp.save(&module_name);
        self.pp.save(" ");
        self.defglobal_start_offset = start;
        Ok(construct)
    }

    /// Continues a construct that yields several parts (a `defglobal` with several
    /// variables): `None` when there is nothing more to read in it.
    pub fn continue_construct(&mut self, env: &mut dyn ParseEnv) -> Option<PResult<Construct>> {
        self.defglobal_module.as_ref()?;
        let start = self.defglobal_start_offset;
        let result = self.global_definition(None, None, start, env);
        match result {
            Ok(c) if matches!(&c.kind, ConstructKind::Defglobal(d) if d.globals.is_empty()) => None,
            Ok(c) => Some(Ok(c)),
            Err(mut diag) => {
                self.recovering = true;
                if diag.echo.is_none() {
                    diag.echo = Some(self.pp.as_str().to_string());
                }
                Some(Err(diag))
            }
        }
    }

    /// Stops reading the current construct after the caller rejected a part of it (e.g. a
    /// defglobal whose value failed to evaluate): reading resumes at the next construct.
    pub fn abandon_construct(&mut self) {
        self.defglobal_module = None;
        self.recovering = true;
    }

    fn deffunction(&mut self, env: &mut dyn ParseEnv) -> PResult<ConstructKind> {
        self.pp.set_indent(3);
        let (name, comment, open) = self.name_and_comment("deffunction", true, env)?;
        if let Some(diag) = env.check_procedure_name("deffunction", &name.name) {
            return Err(diag);
        }
        let (params, rest) = self.parameter_list(open)?;
        // A call of the generic itself in the body is a generic call: dispatch, not the
        // reader, decides whether some method takes its arguments.
        self.defining = Some((name.name.clone(), Arity::ANY));
        self.pp.newline();
        (self.ctx_return, self.ctx_break) = (true, false);
        let actions = self.group_actions(None, None, env)?;
        if actions.end.kind != TokenKind::RParen {
            return Err(self.syntax_error("deffunction", actions.end, "an action or `)`"));
        }
        let known = params
            .iter()
            .chain(rest.iter())
            .map(|p| p.text.clone())
            .collect();
        super::scope::check_actions(&actions.exprs, &known, "deffunction", env)?;
        self.pp.rewrite_tail(")");
        self.pp.save("\n");
        Ok(ConstructKind::Deffunction(Deffunction {
            name,
            comment,
            params,
            rest,
            body: actions.exprs,
        }))
    }

    /// `(?a ?b $?rest)`, starting at the `(` already read.
    fn parameter_list(&mut self, open: Token) -> PResult<(Vec<Name>, Option<Name>)> {
        if open.kind != TokenKind::LParen {
            return Err(self.syntax_error("parameter list", open, "`(`"));
        }
        let mut params: Vec<Name> = Vec::new();
        let mut rest: Option<Name> = None;
        let mut tok = self.next_token();
        let mut any = false;
        while matches!(tok.kind, TokenKind::SfVar | TokenKind::MfVar) {
            let name = self.var_name(tok);
            if params
                .iter()
                .chain(rest.iter())
                .any(|p| p.text == name.text)
            {
                return Err(super::errors::duplicate_parameter(tok.span));
            }
            if rest.is_some() {
                return Err(super::errors::parameter_after_wildcard(tok.span));
            }
            if tok.kind == TokenKind::MfVar {
                rest = Some(name);
            } else {
                params.push(name);
            }
            self.pp.save(" ");
            any = true;
            tok = self.next_token();
        }
        if tok.kind != TokenKind::RParen {
            return Err(self.syntax_error("parameter list", tok, "a parameter variable or `)`"));
        }
        if any {
            self.pp.rewrite_tail(")");
        }
        Ok((params, rest))
    }

    fn defmodule(&mut self, env: &mut dyn ParseEnv) -> PResult<ConstructKind> {
        self.pp.set_indent(3);
        let (qname, comment, mut tok) = self.name_and_comment("defmodule", false, env)?;
        let name = Name {
            text: qname.name,
            span: qname.span,
        };
        let mut ports = Vec::new();
        while tok.kind != TokenKind::RParen {
            if tok.kind != TokenKind::LParen {
                return Err(self.syntax_error(
                    "defmodule",
                    tok,
                    "`(import ...)` or `(export ...)`",
                ));
            }
            let head = self.next_token();
            let import = match (head.kind, self.text(head)) {
                (TokenKind::Symbol, "import") => true,
                (TokenKind::Symbol, "export") => false,
                _ => return Err(self.syntax_error("defmodule", head, "`import` or `export`")),
            };
            ports.push(self.port_spec(tok, import, env)?);
            self.pp.newline();
            tok = self.next_token();
            if tok.kind == TokenKind::RParen {
                self.pp.rewrite_tail(")");
            }
        }
        self.pp.save("\n");
        Ok(ConstructKind::Defmodule(Defmodule {
            name,
            comment,
            ports,
        }))
    }

    /// The rest of `(import MODULE ...)` / `(export ...)` after its keyword.
    fn port_spec(
        &mut self,
        open: Token,
        import: bool,
        env: &mut dyn ParseEnv,
    ) -> PResult<PortSpec> {
        let what = if import {
            "defmodule import specification"
        } else {
            "defmodule export specification"
        };
        let mut import_from = None;
        if import {
            self.pp.save(" ");
            let module = self.next_token();
            if module.kind != TokenKind::Symbol {
                return Err(self.syntax_error(what, module, "a module name"));
            }
            if !env.module_exists(self.text(module)) {
                return Err(super::errors::unable_to_find(
                    "defmodule",
                    self.text(module),
                    module.span,
                ));
            }
            if !env.module_exports_constructs(self.text(module)) {
                return Err(Diagnostic::error(
                    Some(ErrorId::new("MODULPSR", 1)),
                    format!(
                        "Module '{}' does not export any constructs.",
                        self.text(module)
                    ),
                    module.span,
                ));
            }
            import_from = Some(self.name(module));
        }
        self.pp.save(" ");
        let tok = self.next_token();
        let end_after = |p: &mut Self| -> PResult<()> {
            let close = p.next_token();
            if close.kind != TokenKind::RParen {
                p.respace(close);
                return Err(p.syntax_error(what, close, "`)`"));
            }
            Ok(())
        };
        let special = |p: &Self, t: Token| match (t.kind, p.text(t)) {
            (TokenKind::SfVar, "?ALL") => Some(PortItems::All),
            (TokenKind::SfVar, "?NONE") => Some(PortItems::None),
            _ => None,
        };
        if tok.kind == TokenKind::SfVar {
            let Some(items) = special(self, tok) else {
                return Err(self.syntax_error(what, tok, "?ALL or ?NONE"));
            };
            end_after(self)?;
            let span = Span::new(open.span.start, self.last_end());
            return Ok(PortSpec {
                import_from,
                construct: None,
                items,
                span,
            });
        }
        const TYPES: [&str; 5] = [
            "deftemplate",
            "defclass",
            "deffunction",
            "defgeneric",
            "defglobal",
        ];
        if tok.kind != TokenKind::Symbol || !TYPES.contains(&self.text(tok)) {
            return Err(self.syntax_error(what, tok, "?ALL, ?NONE or a construct type"));
        }
        let construct = Some(self.name(tok));
        self.pp.save(" ");
        let first = self.next_token();
        let items = if let Some(items) = special(self, first) {
            end_after(self)?;
            items
        } else {
            let mut names = Vec::new();
            let mut t = first;
            while t.kind == TokenKind::Symbol {
                names.push(self.name(t));
                self.pp.save(" ");
                t = self.next_token();
            }
            if t.kind != TokenKind::RParen || names.is_empty() {
                return Err(self.syntax_error(what, t, "construct names and `)`"));
            }
            self.pp.rewrite_tail(")");
            PortItems::Names(names)
        };
        let span = Span::new(open.span.start, self.last_end());
        Ok(PortSpec {
            import_from,
            construct,
            items,
            span,
        })
    }

    /// `(require LIBRARY+)`: the names of clipsx libraries to load.
    fn require(&mut self) -> PResult<ConstructKind> {
        let mut libraries = Vec::new();
        loop {
            let tok = self.next_token();
            match tok.kind {
                TokenKind::Symbol => {
                    self.pp.save(self.text(tok));
                    self.pp.save(" ");
                    libraries.push(self.name(tok));
                }
                TokenKind::RParen if !libraries.is_empty() => break,
                _ => return Err(self.syntax_error("require", tok, "a library name")),
            }
        }
        self.pp.backup();
        self.pp.save(")");
        Ok(ConstructKind::Require(libraries))
    }

    /// `defclass`, `definstances`, `defmessage-handler`: read as balanced forms.
    fn cool_construct(&mut self, keyword: &'static str) -> PResult<ConstructKind> {
        let first = self.next_token();
        let name = (first.kind == TokenKind::Symbol).then(|| self.name(first));
        self.named = Some(Named {
            keyword,
            name: name.as_ref().map(|n| n.text.clone()).unwrap_or_default(),
            span: first.span,
        });
        let mut depth = 1usize;
        let mut tok = first;
        loop {
            match tok.kind {
                TokenKind::LParen => depth += 1,
                TokenKind::RParen => depth -= 1,
                TokenKind::Eof => return Err(self.syntax_error(keyword, tok, "`)`")),
                _ => {}
            }
            if depth == 0 {
                break;
            }
            self.pp.save(" ");
            tok = self.next_token();
        }
        Ok(ConstructKind::Cool(CoolConstruct {
            keyword: keyword.to_string(),
            name,
        }))
    }
}

/// CLIPS requires `logical` CEs to come first in a rule, with no gaps between them.
fn check_logical_placement(ces: &[CondElem], at: Span) -> PResult<()> {
    let mut seen_logical = false;
    let mut seen_other = false;
    for ce in ces {
        let logical = matches!(ce.kind, CondElemKind::Logical(_));
        if logical && seen_other {
            let (id, msg) = if seen_logical {
                (2, "Gaps may not exist between logical CEs")
            } else {
                (1, "Logical CEs must be placed first in a rule")
            };
            return Err(Diagnostic::error(
                Some(ErrorId::new("RULEPSR", id)),
                msg,
                at,
            ));
        }
        seen_logical |= logical;
        seen_other |= !logical;
    }
    Ok(())
}

/// The words that cannot name a relation or template (they are CE keywords).
fn is_reserved_relation(name: &str) -> bool {
    matches!(
        name,
        "and" | "or" | "not" | "test" | "exists" | "forall" | "logical" | "object" | "declare"
    )
}

/// `MOD::name` as a fact's or pattern's relation: CLIPS 6.4 accepts no module specifier
/// there, even for the current module's or an imported template.
pub(super) fn module_specifier(span: Span) -> Diagnostic {
    Diagnostic::error(
        Some(ErrorId::new("MODULDEF", 1)),
        "Illegal use of the module specifier.",
        span,
    )
    .with_label("a pattern or fact names its template without a module; import it instead")
}

fn reserved_symbol(name: &str, what: &str, span: Span) -> Diagnostic {
    Diagnostic::error(
        Some(ErrorId::new("PATTERN", 1)),
        format!("The symbol '{name}' has special meaning and may not be used as {what}."),
        span,
    )
}

/// The span of the first local variable (`?x`, `$?x`) in a fact.
fn local_variable(fact: &Expr) -> Option<Span> {
    let mut found = None;
    super::special::visit(fact, &mut |e| {
        if found.is_none() && matches!(e.kind, ExprKind::Variable(_) | ExprKind::MultiVariable(_)) {
            found = Some(e.span);
        }
    });
    found
}
