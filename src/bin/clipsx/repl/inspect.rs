//! The REPL's own commands, beyond CLIPS: lines that start with `:` (at the prompt CLIPS would
//! only echo such a symbol back, so they take nothing away from CLIPS's syntax).
//!
//! Each command is one entry of [`COMMANDS`]; a new inspection is one more entry and its
//! function.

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
        usage: ":facts TEMPLATE [FILTER ...]",
        help: "a table of TEMPLATE's facts, those that pass every FILTER: SLOT=VALUE,\n\
               SLOT!=VALUE (VALUE as CLIPS prints it, or a string's text), SLOT<N,\n\
               SLOT<=N, SLOT>N, SLOT>=N (N a number)",
        run: facts_table,
    },
    ReplCommand {
        name: ":goals",
        usage: ":goals",
        help: "the goals a selector may choose now (executable, FORMULATED, no\n\
               parent): id, class, params, priority; with an RL policy in use\n\
               (--policy, rl-use-policy), each goal's action and the probability\n\
               the policy gives it",
        run: goals_table,
    },
    ReplCommand {
        name: ":help",
        usage: ":help [NAME]",
        help: "these commands, or what the function or REPL command NAME does",
        run: help,
    },
    ReplCommand {
        name: ":quit",
        usage: ":quit",
        help: "leave the REPL (as Ctrl-D or (exit) do)",
        run: |_, _| Next::Quit,
    },
];

/// `:goals`: the selection candidates, and the loaded policy's view of them.
fn goals_table(env: &mut Environment, _: &[&str]) -> Next {
    let Some(template) = env.find_template("goal") else {
        say(env, "No goal template: load a goal-reasoning domain.\n");
        return Next::Continue;
    };
    let slot = |env: &Environment, id, name: &str| env.fact_slot(id, name).unwrap_or(Value::Void);
    let ids: Vec<_> = env.facts().of_template(template).map(|f| f.id).collect();
    let candidates: Vec<[String; 4]> = ids
        .into_iter()
        .filter(|&id| {
            slot(env, id, "mode").lexeme() == Some("FORMULATED")
                && slot(env, id, "is-executable").lexeme() == Some("TRUE")
                && slot(env, id, "parent").lexeme() == Some("nil")
        })
        .map(|id| ["id", "class", "params", "priority"].map(|name| cell(&slot(env, id, name))))
        .collect();
    if candidates.is_empty() {
        say(env, "No goal is executable now.\n");
        return Next::Continue;
    }
    let policy = policy_view(env);
    let mut header: Vec<String> = ["id", "class", "params", "priority"]
        .map(String::from)
        .to_vec();
    if policy.is_some() {
        header.extend(["action".to_string(), "probability".to_string()]);
    }
    let rows: Vec<Vec<String>> = candidates
        .into_iter()
        .map(|row| {
            let mut cells = row.to_vec();
            if let Some(view) = &policy {
                match view.iter().find(|(goal, _, _)| *goal == cells[0]) {
                    Some((_, action, p)) => cells.extend([action.clone(), format!("{p:.3}")]),
                    None => cells.extend(["(not in the space)".to_string(), "-".to_string()]),
                }
            }
            cells
        })
        .collect();
    say(env, &table(&header, &rows));
    Next::Continue
}

/// For each goal the loaded policy may choose now: (goal id, action name, probability).
/// `None` without a policy in use, or when the domain has no RL spaces.
fn policy_view(env: &mut Environment) -> Option<Vec<(String, String, f32)>> {
    clipsx_rl::select::with_state(env, |state, env| {
        state.observe(env, None).ok()?;
        let policy = state.policy()?;
        let mut scratch = Default::default();
        let logits = policy.logits(&state.decision.obs, &mut scratch);
        let mask = &state.decision.mask;
        let distribution = clipsx_rl::nn::masked(&logits, mask);
        Some(
            (0..logits.len())
                .filter(|&a| mask.get(a).copied().unwrap_or(false))
                .filter_map(|a| {
                    let goal = state.decision.goal.get(a)?.as_ref()?;
                    Some((
                        goal.print_form().to_string(),
                        policy.actions[a].clone(),
                        distribution.logp[a].exp(),
                    ))
                })
                .collect(),
        )
    })
}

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
    let text = match args.first() {
        None => help_text(super::history::path().as_deref()),
        Some(name) => help_on(env, name),
    };
    say(env, &text);
    Next::Continue
}

/// What `:help` prints; `history` is the history file.
fn help_text(history: Option<&std::path::Path>) -> String {
    let mut text = String::from(
        "Type CLIPS commands and constructs as at CLIPS's prompt. A command runs once\n\
         every parenthesis it opened is closed (until then the prompt is `  ...> `), and\n\
         every form of it runs. Tab completes names: functions, constructs, templates,\n\
         slots (in a fact or pattern), rules, ?*globals*. Ctrl-C stops a running command\n\
         (facts, rules and agenda stay) or clears the line; Ctrl-D or (exit) leaves.\n\
         \n\
         REPL commands (at the start of a line):\n",
    );
    for c in COMMANDS {
        text.push_str(&format!("  {}\n", c.usage));
        for line in c.help.lines() {
            text.push_str(&format!("      {line}\n"));
        }
    }
    text.push('\n');
    match history {
        Some(path) => text.push_str(&format!(
            "History: {} (${} sets another file).\n",
            path.display(),
            super::history::HISTORY_VAR
        )),
        None => text.push_str(&format!(
            "History is not kept: set ${} or $HOME.\n",
            super::history::HISTORY_VAR
        )),
    }
    text
}

/// `:help name`: a builtin's one-line doc, a deffunction's pretty form, a REPL command.
fn help_on(env: &Environment, name: &str) -> String {
    if let Some(c) = COMMANDS.iter().find(|c| c.name == name) {
        let mut text = format!("{}\n", c.usage);
        for line in c.help.lines() {
            text.push_str(&format!("    {line}\n"));
        }
        return text;
    }
    let names = Names::of(env);
    if let Some(doc) = names.doc(name) {
        format!("({name} ...): {doc}\n")
    } else if env.functions().lookup(name).is_some() {
        format!("({name} ...): a builtin function (no description yet)\n")
    } else if let Some(f) = env.deffunctions().get(name) {
        f.pretty.clone()
    } else {
        format!("No function or REPL command named {name}.\n")
    }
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
        return Err("Usage: :facts TEMPLATE [FILTER ...]\n".into());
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
    let mut wanted: Vec<(usize, Filter)> = Vec::new();
    for written in filters {
        let Some((slot, filter)) = Filter::parse(written) else {
            return Err(format!(
                "Expected SLOT=VALUE, SLOT!=VALUE, SLOT<N, SLOT<=N, SLOT>N or SLOT>=N, found {written}.\n"
            ));
        };
        let Some(i) = columns.iter().position(|c| c == slot) else {
            return Err(format!("Template {} has no slot {slot}.\n", template.name));
        };
        wanted.push((i, filter));
    }
    let mut rows: Vec<Vec<String>> = Vec::new();
    for fact in env.facts().iter().filter(|f| f.template == template.id) {
        if wanted.iter().all(|(i, f)| f.accepts(&fact.fields[*i])) {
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

/// One `:facts` filter on a slot's value.
#[derive(Debug, PartialEq)]
enum Filter<'a> {
    Is(&'a str),
    IsNot(&'a str),
    /// A comparison with a number: `<`, `<=`, `>`, `>=`.
    Compare(&'static str, f64),
}

impl<'a> Filter<'a> {
    /// `slot=value` and the others: the slot's name and the filter.
    fn parse(text: &'a str) -> Option<(&'a str, Filter<'a>)> {
        let at = text.find(['=', '!', '<', '>'])?;
        let (slot, rest) = text.split_at(at);
        if slot.is_empty() {
            return None;
        }
        for op in ["!=", "<=", ">=", "=", "<", ">"] {
            if let Some(value) = rest.strip_prefix(op) {
                let filter = match op {
                    "=" => Filter::Is(value),
                    "!=" => Filter::IsNot(value),
                    _ => Filter::Compare(op, value.parse().ok()?),
                };
                return Some((slot, filter));
            }
        }
        None
    }

    fn accepts(&self, value: &Value) -> bool {
        match self {
            Filter::Is(text) => is(value, text),
            Filter::IsNot(text) => !is(value, text),
            Filter::Compare(op, n) => {
                let x = match value {
                    Value::Integer(i) => *i as f64,
                    Value::Float(f) => *f,
                    _ => return false,
                };
                match *op {
                    "<" => x < *n,
                    "<=" => x <= *n,
                    ">" => x > *n,
                    _ => x >= *n,
                }
            }
        }
    }
}

/// A filter's text matches a value written as CLIPS prints it, or a string's bare text.
fn is(value: &Value, text: &str) -> bool {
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
    fn filters_compare_numbers_and_exclude_values() {
        let env = env();
        let rows = |args: &[&str]| -> Vec<String> {
            facts_text(&env, args)
                .unwrap()
                .lines()
                .filter(|l| l.starts_with("f-"))
                .map(|l| l[..3].to_string())
                .collect()
        };
        assert_eq!(rows(&["person", "age>10"]), ["f-1"]);
        assert_eq!(rows(&["person", "age<=41"]), ["f-1", "f-2"]);
        assert_eq!(rows(&["person", "age>=41.5"]), Vec::<String>::new());
        assert_eq!(rows(&["person", "age<7"]), Vec::<String>::new());
        assert_eq!(rows(&["person", "name!=ann"]), ["f-2"]);
        assert_eq!(rows(&["person", "kids=bo"]), Vec::<String>::new());
        assert_eq!(
            rows(&["person", "name>3"]),
            Vec::<String>::new(),
            "not a number"
        );
    }

    #[test]
    fn help_lists_the_commands_and_the_history_file() {
        let text = help_text(Some(std::path::Path::new("/tmp/h")));
        for c in COMMANDS {
            assert!(text.contains(&format!("\n  {}\n", c.usage)), "{text}");
        }
        assert!(text.ends_with("History: /tmp/h ($CLIPSX_HISTORY sets another file).\n"));
        assert!(help_text(None).ends_with("History is not kept: set $CLIPSX_HISTORY or $HOME.\n"));
        assert!(text.lines().all(|l| l.chars().count() <= 80), "{text}");
        let env = env();
        assert_eq!(
            help_on(&env, ":quit"),
            ":quit\n    leave the REPL (as Ctrl-D or (exit) do)\n"
        );
        assert_eq!(
            help_on(&env, "nothing"),
            "No function or REPL command named nothing.\n"
        );
    }

    #[test]
    fn bad_requests_say_what_is_wrong() {
        let env = env();
        assert_eq!(
            facts_text(&env, &[]).unwrap_err(),
            "Usage: :facts TEMPLATE [FILTER ...]\n"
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
            "Expected SLOT=VALUE, SLOT!=VALUE, SLOT<N, SLOT<=N, SLOT>N or SLOT>=N, found age.\n"
        );
        assert!(facts_text(&env, &["person", "age<old"]).is_err());
        assert!(facts_text(&env, &["person", "=3"]).is_err());
    }

    #[test]
    fn goals_lists_the_candidates_and_the_policys_probabilities() {
        let mut env = clipsx_stdlib::environment();
        let out = clipsx_runtime::router::SharedCapture::default();
        env.set_output(Box::new(out.clone()));
        assert!(env.load_str(include_str!("../../../../tests/rl/bandit.clp")));
        env.reset();
        goals_table(&mut env, &[]);
        assert_eq!(out.take(), "No goal is executable now.\n");
        env.run(Some(1)); // bandit-start formulates the two goals
        goals_table(&mut env, &[]);
        assert_eq!(
            out.take(),
            "id          class  params     priority\n\
             ----------  -----  ---------  --------\n\
             PULL-left   PULL   arm left   0.0\n\
             PULL-right  PULL   arm right  0.0\n"
        );
        // An untrained policy for these spaces: two actions, probabilities that sum to 1.
        let spaces = clipsx_rl::select::with_state(&mut env, |s, e| s.spaces(e)).unwrap();
        let policy = clipsx_rl::Policy::new(&spaces, &[4], &[4], 7);
        clipsx_rl::select::set_selector(
            &mut env,
            Box::new(clipsx_rl::select::PolicySelector::new(std::sync::Arc::new(
                policy,
            ))),
        );
        goals_table(&mut env, &[]);
        let text = out.take();
        assert!(
            text.starts_with(
                "id          class  params     priority  action          probability\n"
            ),
            "{text}"
        );
        let probability = |line: &str| -> f32 { line.rsplit(' ').next().unwrap().parse().unwrap() };
        let rows: Vec<&str> = text.lines().skip(2).collect();
        assert!(
            rows[0].contains("PULL#arm#left") && rows[1].contains("PULL#arm#right"),
            "{text}"
        );
        let sum = probability(rows[0]) + probability(rows[1]);
        assert!((sum - 1.0).abs() < 0.002, "{text}");
    }
}
