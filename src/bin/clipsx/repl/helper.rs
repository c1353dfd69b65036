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

/// The kind of construct a function's arguments name, for the functions whose arguments are
/// construct names (`(ppdefrule NAME)`, `(deftemplate-slot-names NAME)`, ...): there only
/// those names are offered.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Named {
    Rule,
    Template,
    Deffacts,
    Deffunction,
    Global,
}

fn named_by(function: &str) -> Option<Named> {
    Some(match function {
        "ppdefrule" | "undefrule" | "matches" | "refresh" | "set-break" | "remove-break" => {
            Named::Rule
        }
        "ppdeftemplate" | "undeftemplate" => Named::Template,
        f if f.starts_with("deftemplate-slot-") || f == "deftemplate-module" => Named::Template,
        "ppdeffacts" | "undeffacts" => Named::Deffacts,
        "ppdeffunction" | "undeffunction" => Named::Deffunction,
        "ppdefglobal" | "undefglobal" => Named::Global,
        _ => return None,
    })
}

/// What can be completed, by kind.
#[derive(Default)]
pub struct Names {
    /// Builtins with their doc (empty when they have none), and deffunctions and generics.
    functions: BTreeMap<String, &'static str>,
    /// Each explicit template's slots, by the template's name.
    templates: BTreeMap<String, Vec<String>>,
    rules: Vec<String>,
    deffacts: Vec<String>,
    deffunctions: Vec<String>,
    /// Globals, completed as `?*name*`.
    globals: Vec<String>,
}

/// Where the word being completed stands, as far as completion cares.
#[derive(Debug, PartialEq, Eq)]
pub enum Place<'a> {
    /// At the start of a line, after `:`: a REPL command.
    ReplCommand,
    /// Directly after `(`, as the head of a form; `slots_of` when that form sits in a form
    /// headed by a template's name (a fact or pattern), whose slots it then names.
    Head { slots_of: Option<&'a str> },
    /// An argument of the form headed by `head` (`""` outside any form).
    Argument { head: &'a str },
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
        let templates = env
            .templates()
            .explicit()
            .map(|t| {
                (
                    t.name.clone(),
                    t.slots.iter().map(|s| s.name.clone()).collect(),
                )
            })
            .collect();
        Names {
            functions,
            templates,
            rules: env.rules().iter().map(|r| r.name.clone()).collect(),
            deffacts: env.deffacts().iter().map(|d| d.name.clone()).collect(),
            deffunctions: env.deffunctions().iter().map(|f| f.name.clone()).collect(),
            globals: env.globals().iter().map(|g| g.name.clone()).collect(),
        }
    }

    /// Completions of `word` at `place`, sorted.
    pub fn complete(&self, word: &str, place: &Place) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        if let Some(rest) = word.strip_prefix("?*") {
            out.extend(self.globals.iter().map(|g| format!("?*{g}*")));
            out.retain(|g| g[2..].starts_with(rest));
            return out;
        }
        match place {
            Place::ReplCommand => {
                out.extend(super::inspect::COMMANDS.iter().map(|c| c.name.to_string()))
            }
            Place::Head {
                slots_of: Some(template),
            } if self.templates.contains_key(*template) => {
                out.extend(self.templates[*template].iter().cloned());
            }
            Place::Argument { head } if named_by(head).is_some() => match named_by(head) {
                Some(Named::Rule) => out.extend(self.rules.iter().cloned()),
                Some(Named::Template) => out.extend(self.templates.keys().cloned()),
                Some(Named::Deffacts) => out.extend(self.deffacts.iter().cloned()),
                Some(Named::Deffunction) => out.extend(self.deffunctions.iter().cloned()),
                Some(Named::Global) | None => out.extend(self.globals.iter().cloned()),
            },
            _ => {
                out.extend(self.functions.keys().cloned());
                if matches!(place, Place::Head { .. }) {
                    out.extend(CONSTRUCTS.iter().map(|c| c.to_string()));
                }
                out.extend(self.templates.keys().cloned());
                out.extend(self.templates.values().flatten().cloned());
                out.extend(self.rules.iter().cloned());
                out.extend(self.deffacts.iter().cloned());
            }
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
    /// The lines of the unfinished command typed before this one, for the context.
    pub pending: String,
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

/// The heads of the forms still open at the end of `text`, outermost first (`""` for a
/// form whose head is not written yet). Strings and comments are skipped.
fn open_heads(text: &str) -> Vec<String> {
    // Each open form's head, and whether the head is finished.
    let mut stack: Vec<(String, bool)> = Vec::new();
    let finish = |stack: &mut Vec<(String, bool)>| {
        if let Some(top) = stack.last_mut() {
            top.1 = true;
        }
    };
    let mut chars = text.chars();
    while let Some(c) = chars.next() {
        match c {
            '"' => {
                finish(&mut stack);
                while let Some(c) = chars.next() {
                    match c {
                        '\\' => {
                            chars.next();
                        }
                        '"' => break,
                        _ => {}
                    }
                }
            }
            ';' => {
                for c in chars.by_ref() {
                    if c == '\n' {
                        break;
                    }
                }
            }
            '(' => {
                finish(&mut stack);
                stack.push((String::new(), false));
            }
            ')' => {
                stack.pop();
            }
            c if c.is_whitespace() => {
                if stack.last().is_some_and(|top| !top.0.is_empty()) {
                    finish(&mut stack);
                }
            }
            c => {
                if let Some((head, false)) = stack.last_mut() {
                    head.push(c);
                }
            }
        }
    }
    stack.into_iter().map(|(head, _)| head).collect()
}

/// Where a word starting at `start` of `line` stands, after the unfinished lines `pending`.
fn place<'a>(heads: &'a [String], line: &str, start: usize, after_paren: bool) -> Place<'a> {
    let word = &line[start..];
    if heads.is_empty() && line[..start].trim().is_empty() && word.starts_with(':') {
        return Place::ReplCommand;
    }
    if after_paren {
        // The form just opened is the last head; the one it sits in comes before it.
        let parent = heads.len().checked_sub(2).map(|i| heads[i].as_str());
        return Place::Head {
            slots_of: parent.filter(|p| !p.is_empty()),
        };
    }
    Place::Argument {
        head: heads.last().map_or("", String::as_str),
    }
}

impl Completer for ReplHelper {
    type Candidate = String;

    fn complete(
        &self,
        line: &str,
        pos: usize,
        _ctx: &Context<'_>,
    ) -> rustyline::Result<(usize, Vec<String>)> {
        Ok(self.candidates(line, pos))
    }
}

impl ReplHelper {
    /// What Tab offers with the cursor at `pos` of `line`: where the completed word starts,
    /// and its completions.
    pub fn candidates(&self, line: &str, pos: usize) -> (usize, Vec<String>) {
        let (start, after_paren) = word_before(line, pos);
        let heads = open_heads(&format!("{}{}", self.pending, &line[..start]));
        let place = place(&heads, &line[..pos], start, after_paren);
        (start, self.names.complete(&line[start..pos], &place))
    }

    /// After `(name ` at the end of the line, a builtin's doc.
    pub fn hint_at(&self, line: &str, pos: usize) -> Option<String> {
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

impl Hinter for ReplHelper {
    type Hint = String;

    fn hint(&self, line: &str, pos: usize, _ctx: &Context<'_>) -> Option<String> {
        self.hint_at(line, pos)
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
             (deftemplate pet (slot kind))\n\
             (defrule greet (person (name ?n)) =>)\n\
             (defglobal ?*limit* = 3)\n\
             (deffacts people (person (name ann)))\n\
             (deffunction twice (?x) (* 2 ?x))",
        );
        Names::of(&env)
    }

    /// What Tab offers at the end of `line`, after the unfinished lines `pending`.
    fn offered(n: &Names, pending: &str, line: &str) -> Vec<String> {
        let (start, after_paren) = word_before(line, line.len());
        let heads = open_heads(&format!("{pending}{}", &line[..start]));
        n.complete(&line[start..], &place(&heads, line, start, after_paren))
    }

    #[test]
    fn completes_functions_templates_rules_and_globals() {
        let n = names();
        assert!(offered(&n, "", "(ass").contains(&"assert".to_string()));
        assert_eq!(offered(&n, "", "(tw"), vec!["twice"]);
        assert!(offered(&n, "", "(deft").contains(&"deftemplate".to_string()));
        assert_eq!(offered(&n, "", "(assert (pers"), vec!["person"]);
        assert_eq!(offered(&n, "", "(bind ?x gre"), vec!["greet"]);
        let ag = offered(&n, "", "(bind ?x ag");
        assert!(ag.contains(&"agenda".to_string()) && ag.contains(&"age".to_string()));
        assert_eq!(offered(&n, "", "(bind ?*li"), vec!["?*limit*"]);
        assert_eq!(offered(&n, "", ":f"), vec![":facts"]);
    }

    #[test]
    fn inside_a_fact_or_pattern_only_its_templates_slots() {
        let n = names();
        assert_eq!(
            offered(&n, "", "(assert (person (name ann) ("),
            ["age", "name"]
        );
        assert_eq!(offered(&n, "", "(assert (person (a"), vec!["age"]);
        assert_eq!(offered(&n, "", "(assert (pet ("), vec!["kind"]);
        // The pattern's template is on an earlier line of the unfinished command.
        assert_eq!(
            offered(&n, "(defrule r\n  (person\n", "     (na"),
            vec!["name"]
        );
        // A closed pattern no longer counts; strings and comments do not confuse it.
        assert!(offered(&n, "", "(defrule r (person (name \"(x\")) (as")
            .contains(&"assert".to_string()));
        assert_eq!(offered(&n, "; (pet\n", "(assert (person (na"), vec!["name"]);
    }

    #[test]
    fn arguments_that_name_constructs_offer_only_those_names() {
        let n = names();
        assert_eq!(offered(&n, "", "(ppdefrule "), vec!["greet"]);
        assert_eq!(offered(&n, "", "(ppdeftemplate p"), vec!["person", "pet"]);
        assert_eq!(
            offered(&n, "", "(deftemplate-slot-names pe"),
            vec!["person", "pet"]
        );
        assert_eq!(offered(&n, "", "(ppdeffunction "), vec!["twice"]);
        assert_eq!(offered(&n, "", "(ppdefglobal l"), vec!["limit"]);
        assert_eq!(offered(&n, "", "(ppdeffacts "), vec!["people"]);
    }

    #[test]
    fn the_heads_of_the_open_forms() {
        assert_eq!(open_heads("(a (b c) (d "), vec!["a", "d"]);
        assert_eq!(open_heads("(a \"(\" ("), vec!["a", ""]);
        assert_eq!(open_heads("(x) y"), Vec::<String>::new());
    }

    #[test]
    fn a_hint_gives_a_builtins_doc_after_its_name() {
        let helper = ReplHelper {
            names: names(),
            pending: String::new(),
        };
        let hint = helper.hint_at("(str-cat ", 9).expect("str-cat has a doc");
        assert!(hint.starts_with("; "), "{hint}");
        assert_eq!(helper.hint_at("(str-cat", 8), None);
        assert_eq!(helper.hint_at("(twice ", 7), None, "no doc");
    }

    #[test]
    fn the_word_before_the_cursor() {
        assert_eq!(word_before("(facts", 6), (1, true));
        assert_eq!(word_before("(assert (per", 12), (9, true));
        assert_eq!(word_before("(bind ?*l", 9), (6, false));
    }
}
