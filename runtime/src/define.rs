//! Defining a construct the reader produced: templates, rules, facts, globals, functions and
//! modules go into their tables.

use crate::env::{Environment, Global};
use crate::eval::{Frame, Unwind};
use crate::value::Value;
use clipsx_lang::ast::{Construct, ConstructKind};
use clipsx_lang::diagnostic::{Diagnostic, ErrorId};

/// Why a construct could not be defined. The error has been reported already.
#[derive(Debug, Clone, PartialEq)]
pub struct DefineFailed;

impl Environment {
    /// Defines `construct` (a construct that read without syntax errors).
    pub fn define(&mut self, construct: Construct) -> Result<(), DefineFailed> {
        // The text as read (for messages), and the text kept (none under conserve-mem).
        let full = construct.pretty;
        let pretty = match self.settings.conserve_memory {
            true => String::new(),
            false => full.clone(),
        };
        match construct.kind {
            ConstructKind::Deftemplate(t) => {
                let defined = self.define_template(t, pretty);
                self.forget_read_defaults();
                defined?
            }
            ConstructKind::Defrule(r) => self.define_rule(r, pretty)?,
            ConstructKind::Deffacts(d) => {
                let key = self.defining_key(&d.name);
                self.deffacts.define(&key, d, pretty);
            }
            ConstructKind::Deffunction(f) => {
                let key = self.defining_key(&f.name);
                if self.watch.deffunctions {
                    self.traced_deffunctions.insert(key.clone());
                } else {
                    self.traced_deffunctions.remove(&key);
                }
                self.deffunctions
                    .define(&key, crate::procedure::Procedure::new(f), pretty);
            }
            ConstructKind::Defglobal(g) => {
                if let Some(module) = g.module.as_ref().and_then(|m| self.modules.id(&m.text)) {
                    self.modules.current = module;
                }
                for def in g.globals {
                    // CLIPS evaluates the value while reading, before the closing `)`,
                    // so a failure echoes the construct without it.
                    let value = match self.eval(&def.value, &mut Frame::new()) {
                        Ok(v) | Err(Unwind::Return(v)) => v,
                        Err(Unwind::Error) | Err(Unwind::Break) => {
                            let echo = full.strip_suffix(')').unwrap_or(&full);
                            let text = format!("\nERROR:\n{echo}\n");
                            self.write("stderr", &text);
                            return Err(DefineFailed);
                        }
                    };
                    let key = self.modules.key(self.modules.current, &def.name.text);
                    self.globals.define(Global {
                        name: key.into_owned(),
                        value,
                        initial: def.value,
                        pretty: pretty.clone(),
                    });
                }
            }
            ConstructKind::Defmodule(m) => {
                self.modules.define(m, pretty);
            }
            ConstructKind::Defgeneric(g) => self.define_generic(g, pretty),
            ConstructKind::Defmethod(m) => self.define_method(m, pretty),
            ConstructKind::Require(libraries) => {
                for library in libraries {
                    let loaded = self.call_by_name("require", vec![Value::symbol(&library.text)]);
                    match loaded {
                        Some(Ok(v)) if v.is_true() => {}
                        Some(_) => return Err(DefineFailed),
                        None => {
                            let diag = Diagnostic::error(
                                Some(ErrorId::CLIPSX_NO_LIBRARY_LOADER),
                                "No library loader: install the clipsx function library.",
                                library.span,
                            );
                            self.report(&diag);
                            return Err(DefineFailed);
                        }
                    }
                }
            }
            ConstructKind::Cool(_) => {
                let keyword = construct_keyword(&full);
                let diag = Diagnostic::error(
                    Some(ErrorId::CLIPSX_COOL),
                    format!("The {keyword} construct is read but not supported yet."),
                    construct.span,
                );
                self.report(&diag);
                return Err(DefineFailed);
            }
        }
        Ok(())
    }
}

fn construct_keyword(pretty: &str) -> &str {
    pretty
        .trim_start_matches('(')
        .split(' ')
        .next()
        .unwrap_or("")
}
