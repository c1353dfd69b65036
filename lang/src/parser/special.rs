//! The functions CLIPS parses with their own grammar: `if`, `while`, `loop-for-count`,
//! `switch`, `progn`, `progn$`, `foreach`, `bind`, `return`, `break` and the fact-set and
//! instance-set queries. Each is laid out in the pretty-print buffer as CLIPS lays it out.

use super::{PResult, ParseEnv, Parser};
use crate::ast::*;
use crate::diagnostic::{Diagnostic, ErrorId};
use crate::lexer::{Token, TokenKind};
use crate::source::Span;

/// Parses the special form named by `name` if it is one; `Ok(None)` for ordinary calls.
/// `outer` is the (return allowed, break allowed) context the call appears in.
pub(super) fn parse(
    p: &mut Parser<'_>,
    name: Token,
    start: u32,
    outer: (bool, bool),
    env: &mut dyn ParseEnv,
) -> PResult<Option<Expr>> {
    let word = p.text(name);
    let kind = match word {
        "if" => ExprKind::If(Box::new(p.if_form(outer, env)?)),
        "while" => ExprKind::While(Box::new(p.while_form(outer, env)?)),
        "loop-for-count" => ExprKind::LoopForCount(Box::new(p.loop_for_count(outer, env)?)),
        "switch" => ExprKind::Switch(Box::new(p.switch_form(outer, env)?)),
        "progn" => return p.progn(name, start, outer, env).map(Some),
        "progn$" => ExprKind::Foreach(Box::new(p.progn_mf(outer, env)?)),
        "foreach" => ExprKind::Foreach(Box::new(p.foreach(outer, env)?)),
        "bind" => ExprKind::Bind(Box::new(p.bind(env)?)),
        "return" => return p.return_form(name, start, outer, env).map(Some),
        "assert" => return p.assert_form(name, start, env).map(Some),
        "modify" | "duplicate" => return p.modify_form(name, start, env).map(Some),
        "break" => return p.break_form(name, start, outer).map(Some),
        _ => match QueryKind::from_name(word) {
            Some(kind) => ExprKind::Query(Box::new(p.query(kind, outer, env)?)),
            None => return Ok(None),
        },
    };
    Ok(Some(Expr {
        kind,
        span: Span::new(start, p.last_end()),
    }))
}

impl<'s> Parser<'s> {
    /// `(if <expr> then <action>* [else <action>*])`
    fn if_form(&mut self, outer: (bool, bool), env: &mut dyn ParseEnv) -> PResult<If> {
        self.pp.save(" ");
        let condition = self.atom_or_expression(None, env)?;
        self.pp.indent_by(3);
        self.pp.newline();
        let then = self.next_token();
        if !self.is_symbol(then, "then") {
            return Err(self.syntax_error("if function", then, "`then`"));
        }
        self.pp.newline();
        (self.ctx_return, self.ctx_break) = outer;
        let then_part = self.group_actions(None, Some("else"), env)?;
        if then_part.end.kind == TokenKind::RParen {
            self.pp.outdent_by(3);
            self.pp.rewrite_tail(")");
            return Ok(If {
                condition,
                then_actions: then_part.exprs,
                else_actions: None,
            });
        }
        if !self.is_symbol(then_part.end, "else") {
            return Err(self.syntax_error(
                "if function",
                then_part.end,
                "an action, `else` or `)`",
            ));
        }
        self.pp.newline();
        let else_part = self.group_actions(None, None, env)?;
        if else_part.end.kind != TokenKind::RParen {
            return Err(self.syntax_error("if function", else_part.end, "an action or `)`"));
        }
        self.pp.rewrite_tail(")");
        self.pp.outdent_by(3);
        Ok(If {
            condition,
            then_actions: then_part.exprs,
            else_actions: Some(else_part.exprs),
        })
    }

    /// After a loop head: an optional `do`, then the body up to `)`.
    fn loop_body(
        &mut self,
        what: &str,
        outer: (bool, bool),
        env: &mut dyn ParseEnv,
    ) -> PResult<Vec<Expr>> {
        let tok = self.next_token();
        let first = if self.is_symbol(tok, "do") {
            self.pp.backup();
            self.pp.save(" ");
            self.pp.save("do");
            self.pp.indent_by(3);
            self.pp.newline();
            None
        } else {
            self.pp.backup();
            self.pp.indent_by(3);
            self.pp.newline();
            let form = self.print_form(tok);
            self.pp.save(&form);
            Some(tok)
        };
        self.ctx_return = outer.0;
        self.ctx_break = true;
        let body = self.group_actions(first, None, env)?;
        self.end_with(body.end);
        if body.end.kind != TokenKind::RParen {
            return Err(self.syntax_error(what, body.end, "an action or `)`"));
        }
        self.pp.outdent_by(3);
        Ok(body.exprs)
    }

    /// `(while <expr> [do] <action>*)`
    fn while_form(&mut self, outer: (bool, bool), env: &mut dyn ParseEnv) -> PResult<While> {
        self.pp.save(" ");
        let condition = self.atom_or_expression(None, env)?;
        let body = self.loop_body("while function", outer, env)?;
        Ok(While { condition, body })
    }

    /// `(loop-for-count <end> [do] ...)`, `(loop-for-count (?i [<start>] <end>) [do] ...)`
    fn loop_for_count(
        &mut self,
        outer: (bool, bool),
        env: &mut dyn ParseEnv,
    ) -> PResult<LoopForCount> {
        const WHAT: &str = "loop-for-count function";
        self.pp.save(" ");
        let tok = self.next_token();
        let (variable, start, end) = if tok.kind != TokenKind::LParen {
            (None, None, self.atom_or_expression(Some(tok), env)?)
        } else {
            let head = self.next_token();
            match head.kind {
                TokenKind::SfVar => {
                    let var = self.var_name(head);
                    self.pp.save(" ");
                    let first = self.atom_or_expression(None, env)?;
                    self.check_integer_argument(&first, WHAT)?;
                    self.pp.save(" ");
                    let tok = self.next_token();
                    let range = if tok.kind == TokenKind::RParen {
                        self.pp.rewrite_tail(")");
                        (Some(var), None, first)
                    } else {
                        let end = self.atom_or_expression(Some(tok), env)?;
                        let close = self.next_token();
                        if close.kind != TokenKind::RParen {
                            return Err(self.syntax_error(WHAT, close, "`)`"));
                        }
                        (Some(var), Some(first), end)
                    };
                    self.pp.save(" ");
                    range
                }
                TokenKind::Symbol => (None, None, self.call_after_name(head, tok.span.start, env)?),
                _ => return Err(self.syntax_error(WHAT, head, "a loop variable or an expression")),
            }
        };
        self.check_integer_argument(&end, WHAT)?;
        let tok = self.next_token();
        let first = if self.is_symbol(tok, "do") {
            self.pp.backup();
            self.pp.save(" ");
            self.pp.save("do");
            self.pp.indent_by(3);
            self.pp.newline();
            None
        } else if tok.kind == TokenKind::LParen {
            self.pp.backup();
            self.pp.indent_by(3);
            self.pp.newline();
            self.pp.save("(");
            Some(tok)
        } else {
            return Err(self.syntax_error(WHAT, tok, "`do` or an action"));
        };
        self.ctx_return = outer.0;
        self.ctx_break = true;
        let body = self.group_actions(first, None, env)?;
        if let Some(var) = &variable {
            if let Some(rebound) = find_bind(&body.exprs, &var.text) {
                return Err(Diagnostic::error(
                    Some(ErrorId::new("PRCDRPSR", 1)),
                    "Cannot rebind loop variable in function loop-for-count.",
                    rebound,
                ));
            }
        }
        self.end_with(body.end);
        if body.end.kind != TokenKind::RParen {
            return Err(self.syntax_error(WHAT, body.end, "an action or `)`"));
        }
        self.pp.outdent_by(3);
        Ok(LoopForCount {
            variable,
            start,
            end,
            body: body.exprs,
        })
    }

    /// A constant where CLIPS requires an integer is rejected while reading.
    fn check_integer_argument(&self, expr: &Expr, what: &str) -> PResult<()> {
        match &expr.kind {
            ExprKind::Literal(Literal::Integer(_)) => Ok(()),
            ExprKind::Literal(_) => {
                Err(Diagnostic::syntax(what, expr.span).with_label("expected an integer"))
            }
            _ => Ok(()),
        }
    }

    /// `(switch <expr> (case <expr> then <action>*)* [(default <action>*)])`
    fn switch_form(&mut self, outer: (bool, bool), env: &mut dyn ParseEnv) -> PResult<Switch> {
        const WHAT: &str = "switch function";
        self.pp.indent_by(3);
        self.pp.save(" ");
        let subject = self.atom_or_expression(None, env)?;
        let mut cases: Vec<SwitchCase> = Vec::new();
        let mut default = None;
        let mut tok = self.next_token();
        while tok.kind != TokenKind::RParen {
            self.pp.backup();
            self.pp.newline();
            let form = self.print_form(tok);
            self.pp.save(&form);
            if tok.kind != TokenKind::LParen {
                return Err(self.syntax_error(WHAT, tok, "`(case` or `(default`"));
            }
            let head = self.next_token();
            self.pp.save(" ");
            let value = if self.is_symbol(head, "case") {
                if default.is_some() {
                    return Err(self.syntax_error(WHAT, head, "no case after the default"));
                }
                let value = self.atom_or_expression(None, env)?;
                self.pp.save(" ");
                if cases.iter().any(|c| same_expr(&c.value, &value)) {
                    return Err(Diagnostic::error(
                        Some(ErrorId::new("PRCDRPSR", 3)),
                        "Duplicate case found in switch function.",
                        value.span,
                    ));
                }
                let then = self.next_token();
                if !self.is_symbol(then, "then") {
                    return Err(self.syntax_error(WHAT, then, "`then`"));
                }
                Some(value)
            } else if self.is_symbol(head, "default") {
                if default.is_some() {
                    return Err(self.syntax_error(WHAT, head, "only one default"));
                }
                None
            } else {
                return Err(self.syntax_error(WHAT, head, "`case` or `default`"));
            };
            (self.ctx_return, self.ctx_break) = outer;
            self.pp.indent_by(3);
            self.pp.newline();
            let actions = self.group_actions(None, None, env);
            self.pp.outdent_by(3);
            self.ctx_return = false;
            self.ctx_break = false;
            let actions = actions?;
            self.end_with(actions.end);
            let span = Span::new(tok.span.start, actions.end.span.end);
            match value {
                Some(value) => cases.push(SwitchCase {
                    value,
                    actions: actions.exprs,
                    span,
                }),
                None => default = Some(actions.exprs),
            }
            if actions.end.kind != TokenKind::RParen {
                return Err(self.syntax_error(WHAT, actions.end, "an action or `)`"));
            }
            tok = self.next_token();
        }
        self.pp.outdent_by(3);
        Ok(Switch {
            subject,
            cases,
            default,
        })
    }

    /// `(progn <action>*)`, kept as an ordinary call.
    fn progn(
        &mut self,
        name: Token,
        start: u32,
        outer: (bool, bool),
        env: &mut dyn ParseEnv,
    ) -> PResult<Expr> {
        (self.ctx_return, self.ctx_break) = outer;
        self.pp.indent_by(3);
        self.pp.newline();
        let actions = self.group_actions(None, None, env);
        self.pp.outdent_by(3);
        let actions = actions?;
        self.end_with(actions.end);
        if actions.end.kind != TokenKind::RParen {
            return Err(self.expected_action_or_close(actions.end));
        }
        let span = Span::new(start, actions.end.span.end);
        Ok(Expr {
            kind: ExprKind::Call(Call::new(self.name(name), actions.exprs, false)),
            span,
        })
    }

    fn expected_action_or_close(&self, tok: Token) -> Diagnostic {
        Diagnostic::error(
            Some(ErrorId::EXPRNPSR2),
            "Expected a constant, variable, or expression.",
            tok.span,
        )
    }

    /// CLIPS's `progn$`, `foreach` and query parsers rewrite the end of the echo before they
    /// look at whether their actions failed: the last two pieces give way to the first token
    /// of the failed action.
    fn rewrite_echo_after_failed_action(&mut self) {
        self.end_with(self.last_action_start);
    }

    /// The body of `progn$`/`foreach` after the list expression.
    fn list_loop_body(
        &mut self,
        outer: (bool, bool),
        env: &mut dyn ParseEnv,
    ) -> PResult<Vec<Expr>> {
        self.pp.indent_by(3);
        self.ctx_break = true;
        self.ctx_return = outer.0;
        self.pp.newline();
        let actions = self.group_actions(None, None, env);
        self.pp.outdent_by(3);
        let actions = match actions {
            Ok(a) => a,
            Err(e) => {
                self.rewrite_echo_after_failed_action();
                return Err(e);
            }
        };
        self.end_with(actions.end);
        if actions.end.kind != TokenKind::RParen {
            return Err(self.expected_action_or_close(actions.end));
        }
        Ok(actions.exprs)
    }

    /// `(progn$ <list> <action>*)` or `(progn$ (?x <list>) <action>*)`
    fn progn_mf(&mut self, outer: (bool, bool), env: &mut dyn ParseEnv) -> PResult<Foreach> {
        const WHAT: &str = "progn$";
        self.pp.save(" ");
        let tok = self.next_token();
        let (variable, list) = if tok.kind != TokenKind::LParen {
            (None, self.atom_or_expression(Some(tok), env)?)
        } else {
            let head = self.next_token();
            match head.kind {
                TokenKind::SfVar => {
                    let var = self.var_name(head);
                    self.pp.save(" ");
                    let list = self.atom_or_expression(None, env)?;
                    let close = self.next_token();
                    if close.kind != TokenKind::RParen {
                        return Err(self.syntax_error(WHAT, close, "`)`"));
                    }
                    self.pp.backup();
                    self.pp.save(")");
                    self.pp.save(" ");
                    (Some(var), list)
                }
                TokenKind::Symbol => (None, self.call_after_name(head, tok.span.start, env)?),
                _ => return Err(self.syntax_error(WHAT, head, "a loop variable or an expression")),
            }
        };
        self.check_multifield_argument(&list, WHAT)?;
        let body = self.list_loop_body(outer, env)?;
        self.check_field_rebind(&variable, &body, "progn$")?;
        Ok(Foreach {
            form: ForeachForm::Progn,
            variable,
            list,
            body,
        })
    }

    /// `(foreach ?x <list> <action>*)`
    fn foreach(&mut self, outer: (bool, bool), env: &mut dyn ParseEnv) -> PResult<Foreach> {
        const WHAT: &str = "foreach";
        self.pp.save(" ");
        let tok = self.next_token();
        if tok.kind != TokenKind::SfVar {
            return Err(self.syntax_error(WHAT, tok, "a loop variable"));
        }
        let variable = Some(self.var_name(tok));
        self.pp.save(" ");
        let list = self.atom_or_expression(None, env)?;
        self.check_multifield_argument(&list, WHAT)?;
        let body = self.list_loop_body(outer, env)?;
        self.check_field_rebind(&variable, &body, "foreach")?;
        Ok(Foreach {
            form: ForeachForm::Foreach,
            variable,
            list,
            body,
        })
    }

    fn check_multifield_argument(&self, expr: &Expr, what: &str) -> PResult<()> {
        match &expr.kind {
            ExprKind::Literal(_) => {
                Err(Diagnostic::syntax(what, expr.span).with_label("expected a multifield value"))
            }
            _ => Ok(()),
        }
    }

    fn check_field_rebind(
        &self,
        variable: &Option<Name>,
        body: &[Expr],
        function: &str,
    ) -> PResult<()> {
        if let Some(var) = variable {
            if let Some(at) = find_bind(body, &var.text) {
                return Err(Diagnostic::error(
                    Some(ErrorId::new("MULTIFUN", 2)),
                    format!("Cannot rebind field variable in function '{function}'."),
                    at,
                )
                .without_newline());
            }
        }
        Ok(())
    }

    /// `(bind ?x <expr>*)`
    fn bind(&mut self, env: &mut dyn ParseEnv) -> PResult<Bind> {
        self.pp.save(" ");
        let tok = self.next_token();
        let target = match tok.kind {
            TokenKind::SfVar | TokenKind::MfVar => BindTarget::Local(self.var_name(tok)),
            TokenKind::GlobalVar => BindTarget::Global(self.var_name(tok)),
            _ => return Err(self.syntax_error("bind function", tok, "a variable")),
        };
        let (values, _) = self.collect_arguments(env)?;
        Ok(Bind { target, values })
    }

    /// `(return [<expr>])`
    fn return_form(
        &mut self,
        name: Token,
        start: u32,
        outer: (bool, bool),
        env: &mut dyn ParseEnv,
    ) -> PResult<Expr> {
        if !outer.0 {
            return Err(Diagnostic::error(
                Some(ErrorId::new("PRCDRPSR", 2)),
                "The return function is not valid in this context.",
                name.span,
            ));
        }
        self.pp.save(" ");
        let mut args = Vec::new();
        if let Some(value) = self.argument(env)? {
            args.push(value);
            self.pp.save(" ");
            let close = self.next_token();
            if close.kind != TokenKind::RParen {
                return Err(self.syntax_error("return function", close, "`)`"));
            }
        }
        self.finish_call(name, args, start)
    }

    /// `(assert <fact>+)`: each fact as in a deffacts, further facts on their own lines.
    fn assert_form(&mut self, name: Token, start: u32, env: &mut dyn ParseEnv) -> PResult<Expr> {
        self.pp.save(" ");
        self.pp.indent_by(8);
        let mut facts = Vec::new();
        let result = loop {
            let tok = self.next_token();
            match tok.kind {
                TokenKind::RParen => {
                    if facts.is_empty() {
                        // `(assert)`: the closer takes the place of the space saved for a fact.
                        self.pp.rewrite_tail(")");
                    }
                    break Ok(());
                }
                TokenKind::LParen => match self.rhs_pattern(tok, env) {
                    Ok(fact) => {
                        if let Some(diag) = env.check_fact(&fact, "assert") {
                            break Err(diag);
                        }
                        facts.push(fact);
                        self.pp.newline();
                    }
                    Err(e) => break Err(e),
                },
                _ => break Err(self.syntax_error("RHS patterns", tok, "a fact `(relation ...)`")),
            }
        };
        self.pp.outdent_by(8);
        result?;
        if facts.is_empty() {
            return Err(self.syntax_error("assert command", self.tokens[self.pos - 1], "a fact"));
        }
        self.finish_call(name, facts, start)
    }

    /// `(modify <fact> (<slot> <expr>*)*)` and `duplicate`: the slot changes are kept as
    /// call-shaped `(slot value*)` arguments after the fact.
    fn modify_form(&mut self, name: Token, start: u32, env: &mut dyn ParseEnv) -> PResult<Expr> {
        let function = self.text(name);
        let what = format!("{function} function");
        self.pp.save(" ");
        let target = match self.argument(env)? {
            Some(t) => t,
            None => {
                return Err(self.syntax_error(
                    &what,
                    self.tokens[self.pos - 1],
                    "a fact address or index",
                ))
            }
        };
        let mut args = vec![target];
        loop {
            self.pp.save(" ");
            let open = self.next_token();
            match open.kind {
                TokenKind::RParen => break,
                TokenKind::LParen => {}
                _ => return Err(self.syntax_error(&what, open, "`(slot value...)`")),
            }
            let slot = self.next_token();
            if slot.kind != TokenKind::Symbol {
                return Err(self.syntax_error(&what, slot, "a slot name"));
            }
            let (values, close) = self.collect_arguments(env)?;
            let span = Span::new(open.span.start, close.span.end);
            args.push(Expr {
                kind: ExprKind::Call(Call::new(self.name(slot), values, false)),
                span,
            });
        }
        self.finish_call(name, args, start)
    }

    /// `(break)`
    fn break_form(&mut self, name: Token, start: u32, outer: (bool, bool)) -> PResult<Expr> {
        if !outer.1 {
            return Err(Diagnostic::error(
                Some(ErrorId::new("PRCDRPSR", 2)),
                "The break function not valid in this context.",
                name.span,
            ));
        }
        self.pp.save(" ");
        let close = self.next_token();
        if close.kind != TokenKind::RParen {
            return Err(self.syntax_error("break function", close, "`)`"));
        }
        self.pp.rewrite_tail(")");
        let span = Span::new(start, close.span.end);
        Ok(Expr {
            kind: ExprKind::Call(Call::new(self.name(name), Vec::new(), false)),
            span,
        })
    }

    /// `(do-for-fact ((?f t1 t2) (?g t3)) <query> <action>*)` and the other queries.
    fn query(
        &mut self,
        kind: QueryKind,
        outer: (bool, bool),
        env: &mut dyn ParseEnv,
    ) -> PResult<Query> {
        let what = if kind.clips_name().contains("instance") {
            "instance-set query function"
        } else {
            "fact-set query function"
        };
        self.pp.save(" ");
        let open = self.next_token();
        if open.kind != TokenKind::LParen {
            return Err(self.syntax_error(what, open, "`((?var template)...)`"));
        }
        let mut tok = self.next_token();
        if tok.kind != TokenKind::LParen {
            return Err(self.syntax_error(what, tok, "`(?var template)`"));
        }
        let mut templates: Vec<QueryTemplate> = Vec::new();
        while tok.kind == TokenKind::LParen {
            let var = self.next_token();
            if var.kind != TokenKind::SfVar {
                return Err(self.syntax_error(what, var, "a member variable"));
            }
            let variable = self.var_name(var);
            if templates.iter().any(|t| t.variable.text == variable.text) {
                let member = if what.starts_with("fact") {
                    "fact"
                } else {
                    "instance"
                };
                let module = if what.starts_with("fact") {
                    "FACTQPSR"
                } else {
                    "INSQYPSR"
                };
                return Err(Diagnostic::error(
                    Some(ErrorId::new(module, 1)),
                    format!(
                        "Duplicate {member} member variable name in function {}.",
                        kind.clips_name()
                    ),
                    var.span,
                )
                .without_newline());
            }
            self.pp.save(" ");
            let mut names = Vec::new();
            match self.argument(env)? {
                Some(first) => names.push(self.query_template(first, kind, env)?),
                None => {
                    return Err(self.syntax_error(
                        what,
                        self.tokens[self.pos - 1],
                        "a template name",
                    ))
                }
            }
            self.pp.save(" ");
            while let Some(next) = self.argument(env)? {
                names.push(self.query_template(next, kind, env)?);
                self.pp.save(" ");
            }
            self.pp.rewrite_tail(")");
            let span = Span::new(tok.span.start, self.last_end());
            templates.push(QueryTemplate {
                variable,
                templates: names,
                span,
            });
            self.pp.save(" ");
            tok = self.next_token();
        }
        if tok.kind != TokenKind::RParen {
            return Err(self.syntax_error(what, tok, "`(?var template)` or `)`"));
        }
        self.pp.rewrite_tail(")");
        self.pp.indent_by(3);
        self.pp.newline();
        let query = match self.argument(env) {
            Ok(Some(q)) => q,
            Ok(None) => {
                self.pp.outdent_by(3);
                return Err(self.syntax_error(
                    what,
                    self.tokens[self.pos - 1],
                    "a query expression",
                ));
            }
            Err(e) => {
                self.pp.outdent_by(3);
                return Err(e);
            }
        };
        let facts = what.starts_with("fact");
        if facts && find_any_bind(std::slice::from_ref(&query)) {
            return Err(Diagnostic::error(
                Some(ErrorId::new("FACTQPSR", 2)),
                format!(
                    "Binds are not allowed in fact-set query in function {}.",
                    kind.clips_name()
                ),
                query.span,
            )
            .without_newline());
        }
        let mut actions = Vec::new();
        if kind.has_actions() {
            self.pp.newline();
            self.ctx_return = outer.0;
            self.ctx_break = true;
            let body = self.group_actions(None, None, env);
            self.pp.outdent_by(3);
            let body = match body {
                Ok(b) => b,
                Err(mut e) => {
                    self.rewrite_echo_after_failed_action();
                    e.follow_up.push(Diagnostic::syntax(what, e.span));
                    return Err(e);
                }
            };
            self.end_with(body.end);
            if body.end.kind != TokenKind::RParen {
                return Err(self.syntax_error(what, body.end, "an action or `)`"));
            }
            actions = body.exprs;
        } else {
            self.pp.outdent_by(3);
            let close = self.next_token();
            if close.kind != TokenKind::RParen {
                return Err(self.syntax_error(what, close, "`)`"));
            }
        }
        if facts {
            let end = Span::new(self.last_end().saturating_sub(1), self.last_end());
            check_member_variables(kind, &templates, &query, &actions, end)?;
        }
        Ok(Query {
            kind,
            templates,
            query,
            actions,
        })
    }
}

/// The checks CLIPS makes once a fact-set query is read: its actions must not rebind a
/// member variable (`[FACTQPSR3]`), and a `?f:slot` reference must name the slot with a
/// symbol (`[PRNTUTIL14]`).
fn check_member_variables(
    kind: QueryKind,
    templates: &[QueryTemplate],
    query: &Expr,
    actions: &[Expr],
    end: Span,
) -> PResult<()> {
    for member in templates {
        if find_bind(actions, &member.variable.text).is_some() {
            return Err(Diagnostic::error(
                Some(ErrorId::new("FACTQPSR", 3)),
                format!(
                    "Cannot rebind fact-set member variable {} in function {}.",
                    member.variable.text,
                    kind.clips_name()
                ),
                end,
            )
            .without_newline());
        }
    }
    let mut bad = None;
    for e in std::iter::once(query).chain(actions) {
        visit(e, &mut |e| {
            let ExprKind::Variable(name) = &e.kind else {
                return;
            };
            let Some((var, slot)) = name.split_once(':') else {
                return;
            };
            let member = templates.iter().any(|t| t.variable.text == var);
            let symbol = slot.chars().next().is_some_and(|c| !c.is_ascii_digit());
            if member && !symbol && bad.is_none() {
                bad = Some(name.clone());
            }
        });
    }
    match bad {
        Some(name) => Err(Diagnostic::error(
            Some(ErrorId::new("PRNTUTIL", 14)),
            format!(
                "The variable/slot reference ?{name} is invalid because slot names must be symbols."
            ),
            end,
        )
        .without_newline()),
        None => Ok(()),
    }
}

/// Whether `exprs` hold a `bind` anywhere.
fn find_any_bind(exprs: &[Expr]) -> bool {
    let mut found = false;
    for e in exprs {
        visit(e, &mut |e| found |= matches!(e.kind, ExprKind::Bind(_)));
    }
    found
}

impl Parser<'_> {
    /// A template named in a fact-set query must exist (`[PRNTUTIL1]`).
    fn query_template(&self, expr: Expr, kind: QueryKind, env: &mut dyn ParseEnv) -> PResult<Expr> {
        if let ExprKind::Literal(Literal::Symbol(name)) = &expr.kind {
            let facts = !kind.clips_name().contains("instance");
            if facts && !env.template_exists(name) {
                return Err(super::errors::unable_to_find(
                    "deftemplate",
                    name,
                    expr.span,
                ));
            }
        }
        Ok(expr)
    }
}

/// The span of a `bind` of `name` anywhere in `exprs`.
fn find_bind(exprs: &[Expr], name: &str) -> Option<Span> {
    let mut found = None;
    for e in exprs {
        visit(e, &mut |e| {
            if let ExprKind::Bind(b) = &e.kind {
                if let BindTarget::Local(v) = &b.target {
                    if v.text == name && found.is_none() {
                        found = Some(e.span);
                    }
                }
            }
        });
    }
    found
}

/// Calls `f` on `e` and every expression nested in it.
pub fn visit(e: &Expr, f: &mut dyn FnMut(&Expr)) {
    visit_while(e, &mut |x| {
        f(x);
        true
    })
}

/// Calls `f` on `e` and on the expressions nested in it, but not below an expression for
/// which `f` returns false.
pub fn visit_while(e: &Expr, f: &mut dyn FnMut(&Expr) -> bool) {
    stacker::maybe_grow(64 * 1024, 1024 * 1024, || visit_here(e, f))
}

fn visit_here(e: &Expr, f: &mut dyn FnMut(&Expr) -> bool) {
    if !f(e) {
        return;
    }
    let visit = visit_while;
    let all =
        |list: &[Expr], f: &mut dyn FnMut(&Expr) -> bool| list.iter().for_each(|x| visit(x, f));
    match &e.kind {
        ExprKind::Call(c) => all(&c.args, f),
        ExprKind::If(i) => {
            visit(&i.condition, f);
            all(&i.then_actions, f);
            if let Some(e) = &i.else_actions {
                all(e, f);
            }
        }
        ExprKind::While(w) => {
            visit(&w.condition, f);
            all(&w.body, f);
        }
        ExprKind::LoopForCount(l) => {
            if let Some(s) = &l.start {
                visit(s, f);
            }
            visit(&l.end, f);
            all(&l.body, f);
        }
        ExprKind::Switch(s) => {
            visit(&s.subject, f);
            for c in &s.cases {
                visit(&c.value, f);
                all(&c.actions, f);
            }
            if let Some(d) = &s.default {
                all(d, f);
            }
        }
        ExprKind::Foreach(l) => {
            visit(&l.list, f);
            all(&l.body, f);
        }
        ExprKind::Bind(b) => all(&b.values, f),
        ExprKind::Query(q) => {
            for t in &q.templates {
                all(&t.templates, f);
            }
            visit(&q.query, f);
            all(&q.actions, f);
        }
        _ => {}
    }
}

/// Structural equality of two case values, ignoring spans.
fn same_expr(a: &Expr, b: &Expr) -> bool {
    match (&a.kind, &b.kind) {
        (ExprKind::Literal(x), ExprKind::Literal(y)) => x == y,
        (ExprKind::Variable(x), ExprKind::Variable(y)) => x == y,
        (ExprKind::Global(x), ExprKind::Global(y)) => x == y,
        (ExprKind::Call(x), ExprKind::Call(y)) => {
            x.name.text == y.name.text
                && x.args.len() == y.args.len()
                && x.args.iter().zip(&y.args).all(|(a, b)| same_expr(a, b))
        }
        _ => false,
    }
}
