//! The line editor's helper: tab completion of the names the environment knows, and a hint
//! with a builtin's one-line doc once its name is typed after `(`.
//!
//! The helper keeps a snapshot of the names ([`Names`]), taken from the environment after
//! every command, so completing never touches the environment while it runs.

use clipsx_runtime::Environment;
use rustyline::completion::Completer;
use rustyline::highlight::Highlighter;
use rustyline::hint::Hinter;
use rustyline::validate::Validator;
use rustyline::{Context, Helper};
use std::borrow::Cow;
use std::collections::BTreeMap;

/// The REPL's own commands, completed at the start of a line.
pub const REPL_COMMANDS: &[&str] = &[":facts", ":help", ":quit"];

/// Construct keywords, completed after `(`.
const CONSTRUCTS: &[&str] = &[
    "defrule",
    "deftemplate",
    "deffacts",
    "defglobal",
    "deffunction",
    "defmodule",
    "defgeneric",
    "defmethod",
];

/// What can be completed, by kind.
#[derive(Default)]
pub struct Names {
    /// Builtins with their doc (empty when they have none), and deffunctions and generics.
    functions: BTreeMap<String, &'static str>,
    /// Templates, rules, deffacts, slot names: completed anywhere.
    words: Vec<String>,
    /// Globals, completed as `?*name*`.
    globals: Vec<String>,
}

impl Names {
    /// The names `env` knows now.
    pub fn of(env: &Environment) -> Names {
        let mut functions = BTreeMap::new();
        for name in env.functions().names() {
            let doc = env
                .functions()
                .lookup(name)
                .map_or("", |id| env.functions().get(id).doc);
            functions.insert(name.to_string(), doc);
        }
        for f in env.deffunctions().iter() {
            functions.insert(f.name.clone(), "");
        }
        for g in env.generics().iter() {
            functions.insert(g.name.clone(), "");
        }
        let mut words: Vec<String> = Vec::new();
        for t in env.templates().explicit() {
            words.push(t.name.clone());
            words.extend(t.slots.iter().map(|s| s.name.clone()));
        }
        words.extend(env.rules().iter().map(|r| r.name.clone()));
        words.extend(env.deffacts().iter().map(|d| d.name.clone()));
        words.sort();
        words.dedup();
        let globals = env.globals().iter().map(|g| g.name.clone()).collect();
        Names {
            functions,
            words,
            globals,
        }
    }

    /// Completions of `word`; `after_paren` when it directly follows `(`.
    pub fn complete(&self, word: &str, after_paren: bool, line_start: bool) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        if line_start && word.starts_with(':') {
            out.extend(REPL_COMMANDS.iter().map(|c| c.to_string()));
        } else if let Some(rest) = word.strip_prefix("?*") {
            out.extend(self.globals.iter().map(|g| format!("?*{g}*")));
            out.retain(|g| g[2..].starts_with(rest));
            return out;
        } else {
            out.extend(self.functions.keys().cloned());
            if after_paren {
                out.extend(CONSTRUCTS.iter().map(|c| c.to_string()));
            }
            out.extend(self.words.iter().cloned());
        }
        out.retain(|c| c.starts_with(word));
        out.sort();
        out.dedup();
        out
    }

    /// The one-line doc of a builtin function, if it has one.
    pub fn doc(&self, name: &str) -> Option<&'static str> {
        self.functions
            .get(name)
            .copied()
            .filter(|doc| !doc.is_empty())
    }
}

/// The helper installed in the line editor.
#[derive(Default)]
pub struct ReplHelper {
    pub names: Names,
}

/// Where the word that ends at `pos` starts, and whether `(` comes right before it.
fn word_before(line: &str, pos: usize) -> (usize, bool) {
    let head = &line[..pos];
    let start = head
        .rfind(|c: char| c.is_whitespace() || matches!(c, '(' | ')' | '"' | ';' | '&' | '|' | '~'))
        .map_or(0, |i| {
            i + head[i..].chars().next().map_or(1, char::len_utf8)
        });
    let after_paren = head[..start].ends_with('(');
    (start, after_paren)
}

impl Completer for ReplHelper {
    type Candidate = String;

    fn complete(
        &self,
        line: &str,
        pos: usize,
        _ctx: &Context<'_>,
    ) -> rustyline::Result<(usize, Vec<String>)> {
        let (start, after_paren) = word_before(line, pos);
        let line_start = line[..start].trim().is_empty();
        Ok((
            start,
            self.names
                .complete(&line[start..pos], after_paren, line_start),
        ))
    }
}

impl Hinter for ReplHelper {
    type Hint = String;

    /// After `(name ` at the end of the line, a builtin's doc.
    fn hint(&self, line: &str, pos: usize, _ctx: &Context<'_>) -> Option<String> {
        if pos != line.len() || !line.ends_with(' ') {
            return None;
        }
        let head = line.trim_end();
        let (start, after_paren) = word_before(head, head.len());
        if !after_paren || start == head.len() {
            return None;
        }
        let doc = self.names.doc(&head[start..])?;
        Some(format!("; {doc}"))
    }
}

impl Highlighter for ReplHelper {
    /// Hints are shown dim, so they are not taken for typed text.
    fn highlight_hint<'h>(&self, hint: &'h str) -> Cow<'h, str> {
        Cow::Owned(format!("\x1b[2m{hint}\x1b[0m"))
    }
}

impl Validator for ReplHelper {}

impl Helper for ReplHelper {}

#[cfg(test)]
mod tests {
    use super::*;

    fn names() -> Names {
        let mut env = clipsx_stdlib::environment();
        env.load_str(
            "(deftemplate person (slot name) (slot age))\n\
             (defrule greet (person (name ?n)) =>)\n\
             (defglobal ?*limit* = 3)\n\
             (deffunction twice (?x) (* 2 ?x))",
        );
        Names::of(&env)
    }

    #[test]
    fn completes_functions_templates_rules_slots_and_globals() {
        let n = names();
        assert!(n
            .complete("ass", true, false)
            .contains(&"assert".to_string()));
        assert!(n.complete("tw", true, false).contains(&"twice".to_string()));
        assert!(n
            .complete("deft", true, false)
            .contains(&"deftemplate".to_string()));
        assert_eq!(n.complete("pers", false, false), vec!["person"]);
        assert_eq!(n.complete("gre", false, false), vec!["greet"]);
        let ag = n.complete("ag", false, false);
        assert!(ag.contains(&"agenda".to_string()) && ag.contains(&"age".to_string()));
        assert_eq!(n.complete("?*li", false, false), vec!["?*limit*"]);
        assert_eq!(n.complete(":f", false, true), vec![":facts"]);
    }

    #[test]
    fn the_word_before_the_cursor() {
        assert_eq!(word_before("(facts", 6), (1, true));
        assert_eq!(word_before("(assert (per", 12), (9, true));
        assert_eq!(word_before("(bind ?*l", 9), (6, false));
    }
}
