//! The checks CLIPS makes while a deffunction, defgeneric or defmethod is read: names that
//! cannot be procedures (constructs, builtins, functions that cannot be overloaded, running
//! procedures), import conflicts, and where a new method may go (indices, indistinguishable
//! methods, implicit system methods).

use crate::env::Environment;
use crate::function::Implementation;
use crate::generic::{implicit_method, placement, restrictions_of, Method, Placement};
use clipsx_lang::ast::MethodParam;
use clipsx_lang::diagnostic::{Diagnostic, ErrorId};
use clipsx_lang::Span;
use std::sync::Arc;

/// The construct keywords, which no deffunction or generic function may be named.
const CONSTRUCTS: &[&str] = &[
    "defmodule",
    "defrule",
    "deffacts",
    "deftemplate",
    "defglobal",
    "deffunction",
    "defgeneric",
    "defmethod",
    "defclass",
    "defmessage-handler",
    "definstances",
];

/// System functions CLIPS does not let methods overload beyond those that parse their own
/// arguments (which clipsx knows by their implementation): the method-calling functions,
/// `expand$`, and COOL's, which clipsx does not have yet.
const NOT_OVERLOADABLE: &[&str] = &[
    "call-next-method",
    "next-methodp",
    "expand$",
    "call-next-handler",
    "next-handlerp",
    "override-next-handler",
    "any-instancep",
    "find-instance",
    "find-all-instances",
    "do-for-instance",
    "do-for-all-instances",
    "delayed-do-for-all-instances",
    "make-instance",
    "initialize-instance",
];

/// Builtins that clipsx evaluates lazily but CLIPS lets methods overload (their implicit
/// method gets its arguments as values).
const OVERLOADABLE_LAZY: &[&str] = &["and", "or", "printout", "print", "println"];

impl Environment {
    /// `[CSTRCPSR3]`: defining the generic `name` in the current module while another
    /// module's generic of that name is imported. (Generics only, so far.)
    pub(crate) fn import_conflict(&self, keyword: &str, name: &str) -> Option<Diagnostic> {
        if keyword != "defgeneric" {
            return None;
        }
        let key = self.modules.key(self.modules.current, name);
        let visible = self.visible_generic(name)?;
        if *visible == *key {
            return None;
        }
        Some(Diagnostic::error(
            Some(ErrorId::new("CSTRCPSR", 3)),
            format!("Cannot define {keyword} '{name}' because of an import/export conflict."),
            Span::default(),
        ))
    }

    /// The error CLIPS gives for a deffunction, defgeneric or defmethod of this name.
    pub(crate) fn procedure_name_error(&self, keyword: &str, name: &str) -> Option<Diagnostic> {
        let key = self.modules.key(self.modules.current, name);
        if CONSTRUCTS.contains(&name) {
            let (id, what) = match keyword {
                "deffunction" => (ErrorId::new("DFFNXPSR", 1), "Deffunctions"),
                _ => (ErrorId::new("GENRCPSR", 3), "Defgenerics"),
            };
            let message = format!("{what} are not allowed to replace constructs.");
            return Some(Diagnostic::error(Some(id), message, Span::default()).without_newline());
        }
        let (id, message) = if keyword == "deffunction" {
            if self.functions.lookup(name).is_some() {
                return Some(
                    Diagnostic::error(
                        Some(ErrorId::new("DFFNXPSR", 2)),
                        "Deffunctions are not allowed to replace external functions.",
                        Span::default(),
                    )
                    .without_newline(),
                );
            }
            let running = self
                .unbound_context
                .iter()
                .any(|r| r.is_deffunction(crate::modules::bare_name(name)));
            if self.deffunctions.get(&key).is_some() && running {
                return Some(
                    Diagnostic::error(
                        Some(ErrorId::new("DFFNXPSR", 4)),
                        format!("Deffunction '{name}' may not be redefined while it is executing."),
                        Span::default(),
                    )
                    .without_newline(),
                );
            }
            self.generics.get(&key)?;
            (
                ErrorId::new("DFFNXPSR", 3),
                "Deffunctions are not allowed to replace generic functions.".to_string(),
            )
        } else if self.generic_busy(&key) {
            (
                ErrorId::new("GENRCFUN", 1),
                format!(
                    "Defgeneric '{name}' cannot be modified while one of its methods is executing."
                ),
            )
        } else if self.deffunctions.get(&key).is_some() {
            (
                ErrorId::new("GENRCPSR", 5),
                "Defgenerics are not allowed to replace deffunctions.".to_string(),
            )
        } else if NOT_OVERLOADABLE.contains(&name) {
            (
                ErrorId::new("GENRCPSR", 16),
                format!("The system function '{name}' cannot be overloaded."),
            )
        } else {
            let id = self.functions.lookup(name)?;
            match self.functions.get(id).implementation {
                Implementation::Strict(_) | Implementation::Host(_) => return None,
                Implementation::Lazy(_) if OVERLOADABLE_LAZY.contains(&name) => return None,
                _ => (
                    ErrorId::new("GENRCPSR", 16),
                    format!("The system function '{name}' cannot be overloaded."),
                ),
            }
        };
        Some(Diagnostic::error(Some(id), message, Span::default()).without_newline())
    }

    /// The error CLIPS gives when a method with this index and these parameters cannot be
    /// added to the generic `name`.
    pub(crate) fn method_error(
        &self,
        name: &str,
        index: Option<i64>,
        params: &[MethodParam],
        rest: Option<&MethodParam>,
    ) -> Option<Diagnostic> {
        let key = self.modules.key(self.modules.current, name);
        let implicit;
        let list: &[Arc<Method>] = match self.methods.get(key.as_ref()) {
            Some(m) => &m.list,
            None => {
                implicit = self
                    .functions
                    .lookup(name)
                    .map(|id| {
                        let mut m = implicit_method(self.functions.get(id));
                        m.index = 1;
                        vec![Arc::new(m)]
                    })
                    .unwrap_or_default();
                &implicit
            }
        };
        let restrictions = restrictions_of(params, rest);
        let system = |i: u32| format!("Cannot replace the implicit system method #{i}.");
        let (id, message) = match placement(list, &restrictions, rest.is_some()) {
            Placement::Same(at) => {
                let old = &list[at];
                if old.system {
                    (17, system(old.index))
                } else if index.is_some_and(|i| i as u32 != old.index) {
                    (
                        2,
                        format!(
                            "New method #{} would be indistinguishable from method #{}.",
                            index.unwrap_or(0),
                            old.index
                        ),
                    )
                } else {
                    return None;
                }
            }
            Placement::Insert(_) => {
                let i = index? as u32;
                if !list.iter().any(|m| m.index == i && m.system) {
                    return None;
                }
                (17, system(i))
            }
        };
        Some(
            Diagnostic::error(Some(ErrorId::new("GENRCPSR", id)), message, Span::default())
                .without_newline(),
        )
    }
}
