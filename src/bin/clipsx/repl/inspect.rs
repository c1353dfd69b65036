//! The REPL's own commands, beyond CLIPS: lines that start with `:` (at the prompt CLIPS would
//! only echo such a symbol back, so they take nothing away from CLIPS's syntax).
//!
//! Each command is one entry of [`COMMANDS`]; a new inspection (the RL issue's `:goals`, a
//! view of executable goals and the policy's choice) is one more entry and its function.

use super::helper::Names;
use clipsx_runtime::{Environment, Value};

/// What the loop does after a REPL command.
#[derive(Debug, PartialEq, Eq)]
pub enum Next {
    Continue,
    Quit,
}

/// One REPL command: its name (with the `:`), its argument synopsis, what it does.
pub struct ReplCommand {
    pub name: &'static str,
    pub usage: &'static str,
    pub help: &'static str,
    pub run: fn(&mut Environment, &[&str]) -> Next,
}

/// Every REPL command, in the order `:help` lists them. Add new inspections here.
pub const COMMANDS: &[ReplCommand] = &[
    ReplCommand {
        name: ":facts",
        usage: ":facts TEMPLATE [slot=value ...]",
        help: "a table of the facts of TEMPLATE whose slots have the given values",
        run: facts_table,
    },
    ReplCommand {
        name: ":help",
        usage: ":help [name]",
        help: "these commands, or what the function `name` does",
        run: help,
    },
    ReplCommand {
        name: ":quit",
        usage: ":quit",
        help: "leave the REPL (also Ctrl-D or (exit))",
        run: |_, _| Next::Quit,
    },
];

/// Runs the REPL command `line` (which starts with `:`).
pub fn run(env: &mut Environment, line: &str) -> Next {
    let mut words = line.split_whitespace();
    let name = words.next().unwrap_or(":");
    let args: Vec<&str> = words.collect();
    match COMMANDS.iter().find(|c| c.name == name) {
        Some(command) => (command.run)(env, &args),
        None => {
            say(
                env,
                &format!("Unknown REPL command {name}; :help lists them.\n"),
            );
            Next::Continue
        }
    }
}

fn say(env: &mut Environment, text: &str) {
    env.write("stdout", text);
}

/// `:help` and `:help name`.
fn help(env: &mut Environment, args: &[&str]) -> Next {
    let Some(name) = args.first() else {
        let mut text = String::from(
            "Type CLIPS commands and constructs; a form spanning lines runs when its \
             parentheses balance.\nTab completes names. Ctrl-C stops a running command or \
             clears the line; Ctrl-D leaves.\n",
        );
        let width = COMMANDS.iter().map(|c| c.usage.len()).max().unwrap_or(0);
        for c in COMMANDS {
            text.push_str(&format!("  {:width$}  {}\n", c.usage, c.help));
        }
        say(env, &text);
        return Next::Continue;
    };
    let names = Names::of(env);
    let text = if let Some(doc) = names.doc(name) {
        format!("({name} ...): {doc}\n")
    } else if env.functions().lookup(name).is_some() {
        format!("({name} ...): a builtin function (no description yet)\n")
    } else if let Some(f) = env.deffunctions().get(name) {
        f.pretty.clone()
    } else if COMMANDS.iter().any(|c| c.name == *name) {
        let c = COMMANDS.iter().find(|c| c.name == *name).expect("found");
        format!("{}: {}\n", c.usage, c.help)
    } else {
        format!("No function named {name}.\n")
    };
    say(env, &text);
    Next::Continue
}

/// `:facts TEMPLATE [slot=value ...]`.
fn facts_table(env: &mut Environment, args: &[&str]) -> Next {
    match facts_text(env, args) {
        Ok(text) | Err(text) => say(env, &text),
    }
    Next::Continue
}

/// The table, or the message saying why there is none.
fn facts_text(env: &Environment, args: &[&str]) -> Result<String, String> {
    let Some((written, filters)) = args.split_first() else {
        return Err("Usage: :facts TEMPLATE [slot=value ...]\n".into());
    };
    let key = env.template_key(written);
    let Some(template) = env.templates().by_name(&key) else {
        return Err(format!("No template named {written}.\n"));
    };
    // An ordered fact's one field is its implied multifield slot.
    let columns: Vec<String> = if template.implied {
        vec!["fields".to_string()]
    } else {
        template.slots.iter().map(|s| s.name.clone()).collect()
    };
    let mut wanted: Vec<(usize, &str)> = Vec::new();
    for filter in filters {
        let Some((slot, value)) = filter.split_once('=') else {
            return Err(format!("Expected slot=value, found {filter}.\n"));
        };
        let Some(i) = columns.iter().position(|c| c == slot) else {
            return Err(format!("Template {written} has no slot {slot}.\n"));
        };
        wanted.push((i, value));
    }
    let mut rows: Vec<Vec<String>> = Vec::new();
    for fact in env.facts().iter().filter(|f| f.template == template.id) {
        if wanted.iter().all(|(i, v)| matches(&fact.fields[*i], v)) {
            let mut row = vec![format!("f-{}", fact.id.0)];
            row.extend(fact.fields.iter().map(cell));
            rows.push(row);
        }
    }
    let mut header = vec!["fact".to_string()];
    header.extend(columns);
    let count = rows.len();
    let mut text = table(&header, &rows);
    let noun = if count == 1 { "fact" } else { "facts" };
    text.push_str(&format!("{count} {noun} of {}.\n", template.name));
    Ok(text)
}

/// A slot's value as a cell: CLIPS's print form, a multifield without its parentheses.
fn cell(value: &Value) -> String {
    match value {
        Value::Multifield(m) => m
            .as_slice()
            .iter()
            .map(|v| v.print_form().to_string())
            .collect::<Vec<_>>()
            .join(" "),
        v => v.print_form().to_string(),
    }
}

/// A filter's text matches a value written as CLIPS prints it, or a string's bare text.
fn matches(value: &Value, text: &str) -> bool {
    cell(value) == text || matches!(value, Value::String(s) if &**s == text)
}

/// Left-aligned columns two spaces apart, a rule under the header.
fn table(header: &[String], rows: &[Vec<String>]) -> String {
    let widths: Vec<usize> = (0..header.len())
        .map(|c| {
            rows.iter()
                .map(|r| r[c].chars().count())
                .chain([header[c].chars().count()])
                .max()
                .unwrap_or(0)
        })
        .collect();
    let line = |cells: &[String]| {
        let mut out = String::new();
        for (c, cell) in cells.iter().enumerate() {
            if c + 1 == cells.len() {
                out.push_str(cell);
            } else {
                let pad = widths[c] - cell.chars().count();
                out.push_str(cell);
                out.push_str(&" ".repeat(pad + 2));
            }
        }
        let mut out = out.trim_end().to_string();
        out.push('\n');
        out
    };
    let mut text = line(header);
    let rule: Vec<String> = widths.iter().map(|w| "-".repeat(*w)).collect();
    text.push_str(&line(&rule));
    for r in rows {
        text.push_str(&line(r));
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env() -> Environment {
        let mut env = clipsx_stdlib::environment();
        env.load_str(
            "(deftemplate person (slot name) (slot age) (multislot kids))\n\
             (deffacts people (person (name ann) (age 41) (kids bo cy))\n\
                              (person (name \"Bob Smith\") (age 7)) (point 1 2))",
        );
        env.reset();
        env
    }

    #[test]
    fn a_table_of_one_templates_facts() {
        let env = env();
        assert_eq!(
            facts_text(&env, &["person"]).unwrap(),
            "fact  name         age  kids\n\
             ----  -----------  ---  -----\n\
             f-1   ann          41   bo cy\n\
             f-2   \"Bob Smith\"  7\n\
             2 facts of person.\n"
        );
        assert_eq!(
            facts_text(&env, &["point"]).unwrap(),
            "fact  fields\n----  ------\nf-3   1 2\n1 fact of point.\n"
        );
    }

    #[test]
    fn filters_select_facts_by_slot_value() {
        let env = env();
        let t = facts_text(&env, &["person", "age=7"]).unwrap();
        assert!(t.contains("f-2") && !t.contains("f-1"), "{t}");
        let t = facts_text(&env, &["person", "name=ann", "age=41"]).unwrap();
        assert!(t.ends_with("1 fact of person.\n"), "{t}");
        assert!(facts_text(&env, &["person", "name=zed"])
            .unwrap()
            .ends_with("0 facts of person.\n"));
    }

    #[test]
    fn bad_requests_say_what_is_wrong() {
        let env = env();
        assert_eq!(
            facts_text(&env, &[]).unwrap_err(),
            "Usage: :facts TEMPLATE [slot=value ...]\n"
        );
        assert_eq!(
            facts_text(&env, &["nobody"]).unwrap_err(),
            "No template named nobody.\n"
        );
        assert_eq!(
            facts_text(&env, &["person", "height=3"]).unwrap_err(),
            "Template person has no slot height.\n"
        );
        assert_eq!(
            facts_text(&env, &["person", "age"]).unwrap_err(),
            "Expected slot=value, found age.\n"
        );
    }
}
