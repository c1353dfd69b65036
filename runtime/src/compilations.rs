//! What `load` prints under `(watch compilations)` instead of its progress marks: a
//! `Defining <construct>: <name>` line per construct (a `[CSTRCPSR1]` warning when it
//! replaces one), the `+j`/`=j` join marks of each rule (a new join or a shared one, one
//! line per disjunct) and the `Method #N defined.` line of each method.

use crate::env::Environment;
use clipsx_lang::diagnostic::clips_line_at;
use clipsx_lang::parser::Named;
use clipsx_lang::Span;

impl Environment {
    /// Whether the construct being defined is loaded by `load` (not `load*`) while
    /// compilations are watched: CLIPS then reports the compilation.
    pub(crate) fn printing_compilations(&self) -> bool {
        self.watch.compilations && self.loading.last().is_some_and(|l| l.progress)
    }

    /// The line `load` prints once a construct's name is read. A rule's line goes on with
    /// its join marks ([`Environment::add_rule_nets`]).
    pub(crate) fn announce_compilation(&mut self, named: &Named) {
        let (construct, whole_line) = match named.keyword {
            "defmethod" => ("defgeneric", true),
            "defrule" => ("defrule", false),
            keyword => (keyword, true),
        };
        let end = if whole_line { "\n" } else { " " };
        // A method is added to its generic; it replaces nothing by its name.
        if named.keyword != "defmethod" && self.construct_exists(named.keyword, &named.name) {
            let text = format!(
                "{}Redefining {construct}: {}{end}",
                self.load_warning_prefix("CSTRCPSR1", named.span),
                named.name
            );
            self.write("stdwrn", &text);
        } else {
            self.write(
                "stdout",
                &format!("Defining {construct}: {}{end}", named.name),
            );
        }
    }

    /// After a method is defined: `Method #N defined.`, or a warning that it replaced one.
    pub(crate) fn announce_method(&mut self, index: u32, new: bool) {
        if new {
            self.write("stdout", &format!("   Method #{index} defined.\n"));
        } else {
            let at = self.loading.last().map(|l| l.at).unwrap_or_default();
            let text = format!(
                "{}Method #{index} redefined.\n",
                self.load_warning_prefix("CSTRCPSR1", at)
            );
            self.write("stdwrn", &text);
        }
    }

    /// CLIPS's warning heading while a file is loaded: `\n[ID] file, Line N, WARNING: `.
    fn load_warning_prefix(&self, id: &str, at: Span) -> String {
        match self.loading.last() {
            Some(l) => format!(
                "\n[{id}] {}, Line {}, WARNING: ",
                l.file.name(),
                clips_line_at(&l.file, at)
            ),
            None => format!("\n[{id}] WARNING: "),
        }
    }

    /// Whether `name` (as written, in the current module) names a construct of that kind.
    fn construct_exists(&self, keyword: &str, name: &str) -> bool {
        let key = self.modules.key(self.modules.current, name);
        match keyword {
            "defrule" => self.rules.get(&key).is_some(),
            "deffacts" => self.deffacts.get(&key).is_some(),
            "deffunction" => self.deffunctions.get(&key).is_some(),
            "defgeneric" => self.generics.get(&key).is_some(),
            "deftemplate" => self
                .templates
                .lookup(&key)
                .is_some_and(|t| !self.templates.get(t).implied),
            "defglobal" => self.global_key(name).is_some(),
            "defmodule" => self.modules.id(name).is_some(),
            _ => false,
        }
    }
}
