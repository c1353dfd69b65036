//! `deftemplate`: slots and their attributes (type, allowed-*, range, cardinality, default).

use super::{PResult, ParseEnv, Parser};
use crate::ast::*;
use crate::diagnostic::{Diagnostic, ErrorId};
use crate::lexer::{Token, TokenKind};
use crate::source::Span;

/// The attributes already seen on one slot, for CLIPS's conflict checks.
#[derive(Default)]
struct Seen {
    names: Vec<&'static str>,
    facets: Vec<String>,
    default: bool,
}

impl Seen {
    fn has(&self, name: &str) -> bool {
        self.names.contains(&name)
    }
}

/// CLIPS's type names and the primitive types each admits (bit set).
const TYPE_NAMES: [(&str, u16); 11] = [
    ("SYMBOL", 1),
    ("STRING", 2),
    ("LEXEME", 1 | 2),
    ("INTEGER", 4),
    ("FLOAT", 8),
    ("NUMBER", 4 | 8),
    ("INSTANCE-NAME", 16),
    ("INSTANCE-ADDRESS", 32),
    ("INSTANCE", 16 | 32),
    ("EXTERNAL-ADDRESS", 64),
    ("FACT-ADDRESS", 128),
];

impl<'s> Parser<'s> {
    /// The slots of a deftemplate, starting at `tok` (the token after the name and comment).
    pub(super) fn template_slots(
        &mut self,
        mut tok: Token,
        env: &mut dyn ParseEnv,
    ) -> PResult<Vec<SlotDef>> {
        let mut slots: Vec<SlotDef> = Vec::new();
        while tok.kind != TokenKind::RParen {
            if tok.kind != TokenKind::LParen {
                return Err(self.syntax_error(
                    "deftemplate",
                    tok,
                    "`(slot ...)` or `(multislot ...)`",
                ));
            }
            let kw = self.next_token();
            if kw.kind != TokenKind::Symbol {
                return Err(self.syntax_error("deftemplate", kw, "`slot` or `multislot`"));
            }
            let multi = match self.text(kw) {
                "slot" | "field" => false,
                "multislot" | "multifield" => true,
                _ => return Err(self.syntax_error("deftemplate", kw, "`slot` or `multislot`")),
            };
            self.pp.save(" ");
            let name_tok = self.next_token();
            if name_tok.kind != TokenKind::Symbol {
                return Err(self.syntax_error("deftemplate", name_tok, "a slot name"));
            }
            let name = self.name(name_tok);
            if slots.iter().any(|s| s.name.text == name.text) {
                return Err(super::errors::already_parsed(
                    &format!("slot '{}'", name.text),
                    name_tok.span,
                ));
            }
            let attributes = self.slot_attributes(multi, env)?;
            let slot = SlotDef {
                multi,
                name,
                attributes,
                span: Span::new(tok.span.start, self.last_end()),
            };
            let end = Span::new(slot.span.end.saturating_sub(1), slot.span.end);
            if let Some(diag) = super::slot_check::type_conflict(&slot, declared_types(&slot), end)
            {
                return Err(diag);
            }
            if let Some(diag) = super::slot_check::check_default(&slot, declared_types(&slot)) {
                return Err(diag);
            }
            env.check_slot(&slot)?;
            slots.push(slot);
            tok = self.next_token();
            if tok.kind != TokenKind::RParen {
                self.pp.backup();
                self.pp.save("\n   ");
                let form = self.print_form(tok);
                self.pp.save(&form);
            }
        }
        self.pp.save("\n");
        Ok(slots)
    }

    fn slot_attributes(
        &mut self,
        multi: bool,
        env: &mut dyn ParseEnv,
    ) -> PResult<Vec<SlotAttribute>> {
        let mut seen = Seen::default();
        let mut attributes = Vec::new();
        let mut tok = self.next_token();
        while tok.kind != TokenKind::RParen {
            self.respace(tok);
            if tok.kind != TokenKind::LParen {
                return Err(self.syntax_error("deftemplate", tok, "a slot attribute"));
            }
            let head = self.next_token();
            if head.kind != TokenKind::Symbol {
                return Err(self.syntax_error("deftemplate", head, "a slot attribute name"));
            }
            let kind = self.slot_attribute(head, multi, &mut seen, env)?;
            attributes.push(SlotAttribute {
                kind,
                span: Span::new(tok.span.start, self.last_end()),
            });
            tok = self.next_token();
        }
        Ok(attributes)
    }

    fn slot_attribute(
        &mut self,
        head: Token,
        multi: bool,
        seen: &mut Seen,
        env: &mut dyn ParseEnv,
    ) -> PResult<SlotAttributeKind> {
        let word = self.text(head);
        let standard = ["type", "range", "cardinality"]
            .into_iter()
            .chain(ALLOWED_NAMES)
            .find(|n| *n == word);
        if let Some(name) = standard {
            if seen.has(name) {
                return Err(super::errors::already_parsed(
                    &format!("attribute '{name}'"),
                    head.span,
                ));
            }
            let result = match name {
                "type" => self.type_attribute(),
                "range" | "cardinality" => self.range_attribute(name, multi, seen, head),
                _ => self.allowed_attribute(name, seen, head),
            };
            seen.names.push(name);
            return result;
        }
        match word {
            "default" | "default-dynamic" => {
                if seen.default {
                    return Err(super::errors::already_parsed(
                        "default attribute",
                        head.span,
                    ));
                }
                seen.default = true;
                self.default_attribute(word == "default-dynamic", multi, env)
            }
            "facet" | "multifacet" => self.facet_attribute(word == "multifacet", seen),
            _ => Err(self.syntax_error("slot attributes", head, "a slot attribute")),
        }
    }

    /// `(facet <name> <constant>)` / `(multifacet <name> <constant>*)`.
    fn facet_attribute(&mut self, multi: bool, seen: &mut Seen) -> PResult<SlotAttributeKind> {
        let what = if multi {
            "multifacet attribute"
        } else {
            "facet attribute"
        };
        self.pp.save(" ");
        let name_tok = self.next_token();
        if name_tok.kind != TokenKind::Symbol {
            return Err(self.syntax_error(what, name_tok, "a facet name"));
        }
        let name = self.name(name_tok);
        if seen.facets.contains(&name.text) {
            let kind = if multi { "multifacet" } else { "facet" };
            return Err(super::errors::already_parsed(
                &format!("{kind} '{}'", name.text),
                name_tok.span,
            ));
        }
        seen.facets.push(name.text.clone());
        self.pp.save(" ");
        let mut values = Vec::new();
        let mut tok = self.next_token();
        while tok.kind != TokenKind::RParen {
            if !tok.kind.is_constant() {
                return Err(self.syntax_error(what, tok, "a constant"));
            }
            values.push(self.literal(tok));
            self.pp.save(" ");
            tok = self.next_token();
            if !multi && tok.kind != TokenKind::RParen {
                return Err(self.syntax_error("facet attribute", tok, "`)`"));
            }
        }
        self.pp.rewrite_tail(")");
        if !multi && values.is_empty() {
            return Err(self.syntax_error("facet attribute", tok, "a value"));
        }
        Ok(SlotAttributeKind::Facet {
            multi,
            name,
            values,
        })
    }

    /// `(type T+)` or `(type ?VARIABLE)`.
    fn type_attribute(&mut self) -> PResult<SlotAttributeKind> {
        const WHAT: &str = "type attribute";
        self.pp.save(" ");
        let mut names = Vec::new();
        let mut allowed = 0u16;
        let mut variable = false;
        loop {
            let tok = self.next_token();
            if tok.kind == TokenKind::RParen {
                break;
            }
            self.pp.save(" ");
            match tok.kind {
                TokenKind::Symbol => {
                    if variable {
                        return Err(self.syntax_error(WHAT, tok, "nothing after ?VARIABLE"));
                    }
                    let Some((_, bits)) = TYPE_NAMES.iter().find(|(n, _)| *n == self.text(tok))
                    else {
                        return Err(self.syntax_error(
                            WHAT,
                            tok,
                            "a type name such as INTEGER or SYMBOL",
                        ));
                    };
                    if allowed & bits != 0 {
                        return Err(self.syntax_error(WHAT, tok, "each type once"));
                    }
                    allowed |= bits;
                    names.push(self.name(tok));
                }
                TokenKind::SfVar if self.text(tok) == "?VARIABLE" => {
                    if variable || !names.is_empty() {
                        return Err(self.syntax_error(WHAT, tok, "?VARIABLE alone"));
                    }
                    variable = true;
                }
                _ => return Err(self.syntax_error(WHAT, tok, "a type name")),
            }
        }
        self.pp.rewrite_tail(")");
        if names.is_empty() && !variable {
            let close = self.tokens[self.pos - 1];
            return Err(self.syntax_error(WHAT, close, "a type name"));
        }
        Ok(SlotAttributeKind::Type(names))
    }

    /// `(allowed-symbols v+)` and the other `allowed-*` attributes.
    fn allowed_attribute(
        &mut self,
        name: &'static str,
        seen: &Seen,
        head: Token,
    ) -> PResult<SlotAttributeKind> {
        let kind = AllowedKind::from_name(name).expect("caller passes an allowed-* name");
        if let Some(other) = allowed_conflict(name, seen) {
            return Err(no_conjunctive_use(name, other, head.span));
        }
        let what = format!("{name} attribute");
        self.pp.save(" ");
        let mut values = Vec::new();
        let mut variable = false;
        loop {
            let tok = self.next_token();
            if tok.kind == TokenKind::RParen {
                break;
            }
            self.pp.save(" ");
            if tok.kind == TokenKind::SfVar {
                if self.text(tok) != "?VARIABLE" {
                    return Err(self.syntax_error(&what, tok, "a constant or ?VARIABLE"));
                }
                variable = true;
            } else if tok.kind.is_constant() {
                if !allowed_accepts(kind, tok.kind) {
                    return Err(Diagnostic::error(
                        Some(ErrorId::new("CSTRNPSR", 4)),
                        format!(
                            "Value does not match the expected type for the '{name}' attribute."
                        ),
                        tok.span,
                    ));
                }
                values.push(self.literal(tok));
            } else {
                return Err(self.syntax_error(&what, tok, "a constant or ?VARIABLE"));
            }
            if variable && !values.is_empty() {
                return Err(self.syntax_error(&what, tok, "either constants or ?VARIABLE"));
            }
        }
        if !variable && values.is_empty() {
            let close = self.tokens[self.pos - 1];
            return Err(self.syntax_error(&what, close, "at least one value"));
        }
        self.pp.rewrite_tail(")");
        Ok(SlotAttributeKind::Allowed {
            kind,
            values: if variable { None } else { Some(values) },
        })
    }

    /// `(range lo hi)` or `(cardinality lo hi)`, each bound a number or ?VARIABLE.
    fn range_attribute(
        &mut self,
        name: &str,
        multi: bool,
        seen: &Seen,
        head: Token,
    ) -> PResult<SlotAttributeKind> {
        let range = name == "range";
        if !range && !multi {
            return Err(Diagnostic::error(
                Some(ErrorId::new("CSTRNPSR", 5)),
                "The 'cardinality' attribute can only be used with multifield slots.",
                head.span,
            ));
        }
        if range {
            let conflict = [
                "allowed-values",
                "allowed-integers",
                "allowed-floats",
                "allowed-numbers",
            ]
            .into_iter()
            .find(|a| seen.has(a));
            if let Some(other) = conflict {
                return Err(no_conjunctive_use("range", other, head.span));
            }
        }
        let what = format!("{name} attribute");
        let mut bounds = [None, None];
        for (i, bound) in bounds.iter_mut().enumerate() {
            self.pp.save(" ");
            let tok = self.next_token();
            match tok.kind {
                TokenKind::Integer => {
                    let value = self.literal(tok);
                    if !range && i == 0 && matches!(value, Literal::Integer(v) if v < 0) {
                        return Err(Diagnostic::error(
                            Some(ErrorId::new("CSTRNPSR", 6)),
                            "Minimum 'cardinality' value must be greater than or equal to zero.",
                            tok.span,
                        ));
                    }
                    *bound = Some(value);
                }
                TokenKind::Float if range => *bound = Some(self.literal(tok)),
                TokenKind::SfVar if self.text(tok) == "?VARIABLE" => {}
                _ => return Err(self.syntax_error(&what, tok, "a number or ?VARIABLE")),
            }
        }
        let close = self.next_token();
        if close.kind != TokenKind::RParen {
            return Err(self.syntax_error("range attribute", close, "`)`"));
        }
        let [low, high] = bounds;
        if let (Some(lo), Some(hi)) = (&low, &high) {
            if as_f64(lo) > as_f64(hi) {
                let what = if range { "range" } else { "cardinality" };
                return Err(Diagnostic::error(
                    Some(ErrorId::new("CSTRNPSR", 2)),
                    format!("Minimum '{what}' value must be less than or equal to the maximum '{what}' value."),
                    Span::new(head.span.start, close.span.end),
                ));
            }
        }
        if range {
            Ok(SlotAttributeKind::Range { low, high })
        } else {
            let int = |l: Option<Literal>| match l {
                Some(Literal::Integer(v)) => Some(v),
                _ => None,
            };
            Ok(SlotAttributeKind::Cardinality {
                low: int(low),
                high: int(high),
            })
        }
    }

    /// `(default <expr>* | ?NONE | ?DERIVE)` or `(default-dynamic <expr>*)`.
    fn default_attribute(
        &mut self,
        dynamic: bool,
        multi: bool,
        env: &mut dyn ParseEnv,
    ) -> PResult<SlotAttributeKind> {
        let what = if dynamic {
            "default-dynamic attribute"
        } else {
            "default attribute"
        };
        self.pp.save(" ");
        let mut exprs: Vec<Expr> = Vec::new();
        let mut tok = self.next_token();
        while tok.kind != TokenKind::RParen {
            let expr = self.atom_or_expression(Some(tok), env)?;
            let special = match &expr.kind {
                ExprKind::Variable(v) | ExprKind::MultiVariable(v) => {
                    Some((v.as_str(), matches!(expr.kind, ExprKind::MultiVariable(_))))
                }
                _ => None,
            };
            if let Some((var, is_multi)) = special {
                let code = match var {
                    "NONE" => Some(DefaultValue::None),
                    "DERIVE" => Some(DefaultValue::Derive),
                    _ => None,
                };
                let Some(value) = code.filter(|_| !dynamic && !is_multi && exprs.is_empty()) else {
                    return Err(Diagnostic::syntax(what, expr.span));
                };
                let close = self.next_token();
                if close.kind != TokenKind::RParen {
                    let d = Diagnostic::syntax(what, close.span);
                    self.respace(close);
                    return Err(d);
                }
                return Ok(SlotAttributeKind::Default(value));
            }
            if contains_local_variable(&expr) {
                return Err(Diagnostic::syntax(what, expr.span)
                    .with_label("a default cannot use variables"));
            }
            exprs.push(expr);
            self.pp.save(" ");
            tok = self.next_token();
        }
        self.pp.rewrite_tail(")");
        if !multi && exprs.len() != 1 {
            return Err(Diagnostic::error(
                Some(ErrorId::new("DEFAULT", 1)),
                "The default value for a single field slot must be a single field value.",
                tok.span,
            ));
        }
        env.read_default(&exprs, dynamic, multi, tok.span)?;
        if dynamic {
            Ok(SlotAttributeKind::DefaultDynamic(exprs))
        } else {
            Ok(SlotAttributeKind::Default(DefaultValue::Exprs(exprs)))
        }
    }
}

/// The type bits the slot's `type` attribute allows (0: any type).
fn declared_types(slot: &SlotDef) -> u16 {
    slot.attributes
        .iter()
        .filter_map(|a| match &a.kind {
            SlotAttributeKind::Type(names) => Some(names),
            _ => None,
        })
        .flatten()
        .filter_map(|n| {
            TYPE_NAMES
                .iter()
                .find(|(t, _)| *t == n.text)
                .map(|(_, bits)| *bits)
        })
        .fold(0, |acc, bits| acc | bits)
}

const ALLOWED_NAMES: [&str; 9] = [
    "allowed-symbols",
    "allowed-strings",
    "allowed-lexemes",
    "allowed-integers",
    "allowed-floats",
    "allowed-numbers",
    "allowed-instance-names",
    "allowed-classes",
    "allowed-values",
];

/// The attribute already given that `name` cannot be combined with, as CLIPS checks them.
fn allowed_conflict(name: &str, seen: &Seen) -> Option<&'static str> {
    let first = |list: &[&'static str]| list.iter().copied().find(|a| seen.has(a));
    match name {
        "allowed-values" => first(&[
            "allowed-symbols",
            "allowed-strings",
            "allowed-lexemes",
            "allowed-integers",
            "allowed-floats",
            "allowed-numbers",
            "allowed-instance-names",
        ])
        .or_else(|| first(&["range"])),
        _ if seen.has("allowed-values") && name != "allowed-classes" => Some("allowed-values"),
        "allowed-numbers" | "allowed-integers" | "allowed-floats" if seen.has("range") => {
            Some("range")
        }
        "allowed-numbers" => first(&["allowed-floats", "allowed-integers"]),
        "allowed-integers" | "allowed-floats" if seen.has("allowed-numbers") => {
            Some("allowed-number")
        }
        "allowed-lexemes" => first(&["allowed-symbols", "allowed-strings"]),
        "allowed-symbols" | "allowed-strings" if seen.has("allowed-lexemes") => {
            Some("allowed-lexemes")
        }
        _ => None,
    }
}

fn no_conjunctive_use(a: &str, b: &str, span: Span) -> Diagnostic {
    Diagnostic::error(
        Some(ErrorId::new("CSTRNPSR", 3)),
        format!("The '{a}' attribute cannot be used in conjunction with the '{b}' attribute."),
        span,
    )
}

fn allowed_accepts(kind: AllowedKind, tok: TokenKind) -> bool {
    use AllowedKind::*;
    match kind {
        Values => true,
        Symbols | Classes => tok == TokenKind::Symbol,
        Strings => matches!(tok, TokenKind::String | TokenKind::UnterminatedString),
        Lexemes => matches!(
            tok,
            TokenKind::Symbol | TokenKind::String | TokenKind::UnterminatedString
        ),
        Integers => tok == TokenKind::Integer,
        Floats => tok == TokenKind::Float,
        Numbers => matches!(tok, TokenKind::Integer | TokenKind::Float),
        InstanceNames => tok == TokenKind::InstanceName,
    }
}

fn as_f64(l: &Literal) -> f64 {
    match l {
        Literal::Integer(v) => *v as f64,
        Literal::Float(f) => *f,
        _ => f64::NAN,
    }
}

fn contains_local_variable(e: &Expr) -> bool {
    let mut found = false;
    super::special::visit(e, &mut |e| {
        if matches!(e.kind, ExprKind::Variable(_) | ExprKind::MultiVariable(_)) {
            found = true;
        }
    });
    found
}
