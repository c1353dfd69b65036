//! Defining a construct the reader produced: templates, rules, facts, globals, functions and
//! modules go into their tables.

use crate::env::{Environment, Global};
use crate::eval::{Frame, Unwind};
use clipsx_lang::ast::{Construct, ConstructKind};
use clipsx_lang::diagnostic::{Diagnostic, ErrorId};

/// Why a construct could not be defined. The error has been reported already.
#[derive(Debug, Clone, PartialEq)]
pub struct DefineFailed;

impl Environment {
    /// Defines `construct` (a construct that read without syntax errors).
    pub fn define(&mut self, construct: Construct) -> Result<(), DefineFailed> {
        let pretty = construct.pretty;
        match construct.kind {
            ConstructKind::Deftemplate(t) => self.define_template(t, pretty)?,
            ConstructKind::Defrule(r) => self.define_rule(r, pretty)?,
            ConstructKind::Deffacts(d) => {
                let name = d.name.name.clone();
                self.deffacts.define(&name, d, pretty);
            }
            ConstructKind::Deffunction(f) => {
                let name = f.name.name.clone();
                self.deffunctions.define(&name, f, pretty);
            }
            ConstructKind::Defglobal(g) => {
                if let Some(module) = &g.module {
                    if let Some(i) = self.modules.iter().position(|m| *m == module.text) {
                        self.current_module = i;
                    }
                }
                for def in g.globals {
                    // CLIPS evaluates the value while reading, before the closing `)`,
                    // so a failure echoes the construct without it.
                    let value = match self.eval(&def.value, &mut Frame::new()) {
                        Ok(v) | Err(Unwind::Return(v)) => v,
                        Err(Unwind::Error) | Err(Unwind::Break) => {
                            let echo = pretty.strip_suffix(')').unwrap_or(&pretty);
                            let text = format!("\nERROR:\n{echo}\n");
                            self.write("stderr", &text);
                            return Err(DefineFailed);
                        }
                    };
                    self.globals.define(Global {
                        name: def.name.text,
                        value,
                        initial: def.value,
                        pretty: pretty.clone(),
                    });
                }
            }
            ConstructKind::Defmodule(m) => {
                let name = m.name.text.clone();
                let exports = m.ports.iter().any(|p| {
                    p.import_from.is_none() && !matches!(p.items, clipsx_lang::ast::PortItems::None)
                });
                if exports && !self.exporting_modules.contains(&name) {
                    self.exporting_modules.push(name.clone());
                }
                self.module_defs.define(&name, m, pretty);
                match self.modules.iter().position(|x| *x == name) {
                    Some(i) => self.current_module = i,
                    None => {
                        self.modules.push(name);
                        self.current_module = self.modules.len() - 1;
                    }
                }
            }
            ConstructKind::Defgeneric(g) => {
                let name = g.name.name.clone();
                self.generics.define(&name, g, pretty);
            }
            ConstructKind::Defmethod(m) => {
                let name = m.name.name.clone();
                if self.generics.get(&name).is_none() {
                    let generic = clipsx_lang::ast::Defgeneric {
                        name: m.name.clone(),
                        comment: None,
                    };
                    self.generics.define(&name, generic, String::new());
                }
                self.methods.push(std::sync::Arc::new(m));
            }
            ConstructKind::Cool(_) => {
                let keyword = construct_keyword(&pretty);
                let diag = Diagnostic::error(
                    Some(ErrorId::new("CLIPSX", 2)),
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
