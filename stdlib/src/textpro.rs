//! CLIPS's text-processing commands: `fetch` loads a file of entries into a lookup table,
//! `print-region` and `get-region` look an entry up by a path of topics, `toss` unloads the
//! file. Also `system`, which runs a shell command.
//!
//! A file holds entries, each opened by a line `<level><M|I>BEGIN-ENTRY-<name>` and closed by
//! `END-ENTRY`; text outside entries is ignored and a text line starting with `$$` is shown
//! with two spaces in their place. `M` entries are menus, which hold the entries that follow
//! with a higher level; `I` entries hold text only. A lookup starts from the menu the
//! previous one ended in (the top of the file at first): each topic names an entry of the
//! current menu by a prefix of its name, ignoring case, and `^` (or no topic at all) goes up
//! one menu.

use clipsx_lang::diagnostic::ErrorId;
use clipsx_lang::Arity;
use clipsx_runtime::function::OnError;
use clipsx_runtime::{ArgTypes, Args, Environment, Eval, Registry, Types, Value};
use std::collections::HashMap;

pub fn install(r: &mut Registry) {
    r.strict_typed(
        "fetch",
        Arity::exactly(1),
        ArgTypes::all(Types::LEXEME),
        fetch,
    )
    .doc("the number of entries loaded from a text-lookup file, or FALSE")
    .on_error(OnError::False);
    r.strict_typed(
        "toss",
        Arity::exactly(1),
        ArgTypes::all(Types::LEXEME),
        toss,
    )
    .doc("TRUE when the text-lookup file was loaded and is now unloaded")
    .on_error(OnError::False);
    r.strict_typed(
        "print-region",
        Arity::at_least(2),
        ArgTypes {
            default: Types::ANY,
            each: &[Types::SYMBOL, Types::LEXEME],
        },
        print_region,
    )
    .doc("TRUE when the entry at the topic path of a loaded file was printed")
    .on_error(OnError::False);
    r.strict_typed(
        "get-region",
        Arity::at_least(1),
        ArgTypes {
            default: Types::ANY,
            each: &[Types::LEXEME],
        },
        get_region,
    )
    .doc("the text of the entry at the topic path of a loaded file (\"\" when there is none)")
    .on_error(OnError::EmptyString)
    .returns(Types::STRING);
    r.strict_typed("system", Arity::ANY, ArgTypes::all(Types::LEXEME), system)
        .doc("runs the arguments, joined, as a shell command; its wait status")
        .on_error(OnError::Zero);
}

/// One entry of a loaded file.
struct Entry {
    name: String,
    level: i64,
    menu: bool,
    text: String,
    /// The entries it holds (for a menu), in lookup order.
    children: Vec<usize>,
    parent: Option<usize>,
}

/// A loaded file: its entries, the top-level ones, and where the last lookup ended.
struct Table {
    entries: Vec<Entry>,
    top: Vec<usize>,
    current: Option<usize>,
}

/// The loaded files, by the name `fetch` was given.
#[derive(Default)]
struct Tables(HashMap<String, Table>);

fn file_name(args: &Args, i: usize) -> String {
    args.get(i).lexeme().unwrap_or("").to_string()
}

fn textpro_error(env: &mut Environment, n: u16, message: String) {
    env.error(ErrorId::new("TEXTPRO", n), message);
}

fn fetch(env: &mut Environment, args: &Args) -> Eval {
    let name = file_name(args, 0);
    if env.extension_mut::<Tables>().0.contains_key(&name) {
        textpro_error(env, 2, format!("File '{name}' already loaded."));
        return Ok(Value::boolean(false));
    }
    let Ok(bytes) = std::fs::read(&name) else {
        textpro_error(env, 1, format!("Could not open file '{name}'."));
        return Ok(Value::boolean(false));
    };
    let text = String::from_utf8_lossy(&bytes);
    match parse(&text) {
        Ok(table) if table.entries.is_empty() => {
            textpro_error(env, 3, "No entries found.".to_string());
            Ok(Value::boolean(false))
        }
        Ok(table) => {
            let count = table.entries.len() as i64;
            env.extension_mut::<Tables>().0.insert(name, table);
            Ok(Value::Integer(count))
        }
        Err((n, line, message)) => {
            textpro_error(env, n, format!("Line {line} : {message}"));
            Ok(Value::boolean(false))
        }
    }
}

fn toss(env: &mut Environment, args: &Args) -> Eval {
    let name = file_name(args, 0);
    let removed = env.extension_mut::<Tables>().0.remove(&name).is_some();
    Ok(Value::boolean(removed))
}

/// A problem found while loading: the message number, the line and the message.
type ParseError = (u16, usize, &'static str);

/// What a line of a text-lookup file is.
enum Line<'a> {
    Begin {
        level: i64,
        menu: bool,
        name: &'a str,
    },
    End,
    Text,
}

fn classify(line: &str) -> Result<Line<'_>, (u16, &'static str)> {
    const BEGIN: &str = "BEGIN-ENTRY-";
    if line.starts_with("$$") {
        return Ok(Line::Text);
    }
    if let Some(at) = line.find(BEGIN) {
        let head = line[..at].trim();
        let name = line[at + BEGIN.len()..].trim();
        let invalid = (5, "Invalid delimiter string.");
        let kind = head.chars().last().ok_or(invalid)?;
        let level: i64 = head[..head.len() - kind.len_utf8()]
            .trim()
            .parse()
            .map_err(|_| invalid)?;
        let menu = match kind {
            'M' => true,
            'I' => false,
            _ => return Err((6, "Invalid entry type.")),
        };
        if name.is_empty() {
            return Err(invalid);
        }
        return Ok(Line::Begin { level, menu, name });
    }
    if line.contains("END-ENTRY") {
        return Ok(Line::End);
    }
    Ok(Line::Text)
}

fn parse(text: &str) -> Result<Table, ParseError> {
    let mut table = Table {
        entries: Vec::new(),
        top: Vec::new(),
        current: None,
    };
    // The entry being read (its text still open), and the entry read before it.
    let mut open: Option<usize> = None;
    let mut previous: Option<usize> = None;
    let mut last_line = 0;
    for (i, line) in text.lines().enumerate() {
        let number = i + 1;
        last_line = number;
        let kind = classify(line).map_err(|(n, m)| (n, number, m))?;
        match (kind, open) {
            (Line::Begin { .. }, Some(_)) => return Err((4, number, "Previous entry not closed.")),
            (Line::Begin { level, menu, name }, None) => {
                let id = table.entries.len();
                let parent = place(&table, previous, level).map_err(|m| (7, number, m))?;
                table.entries.push(Entry {
                    name: name.to_string(),
                    level,
                    menu,
                    text: String::new(),
                    children: Vec::new(),
                    parent,
                });
                let siblings = match parent {
                    Some(p) => &mut table.entries[p].children,
                    None => &mut table.top,
                };
                siblings.push(id);
                // Lower levels come first; entries of one level stay in file order.
                sort_by_level(&mut table, parent);
                open = Some(id);
            }
            (Line::End, None) => return Err((8, number, "Unmatched end marker.")),
            (Line::End, Some(id)) => {
                previous = Some(id);
                open = None;
            }
            (Line::Text, None) => {}
            (Line::Text, Some(id)) => {
                let shown = match line.strip_prefix("$$") {
                    Some(rest) => format!("  {rest}"),
                    None => line.to_string(),
                };
                let entry = &mut table.entries[id].text;
                entry.push_str(&shown);
                entry.push('\n');
            }
        }
    }
    if open.is_some() {
        return Err((4, last_line, "Previous entry not closed."));
    }
    Ok(table)
}

/// The menu an entry of `level` read after `previous` belongs to (`None`: the top).
fn place(
    table: &Table,
    previous: Option<usize>,
    level: i64,
) -> Result<Option<usize>, &'static str> {
    let Some(prev) = previous else {
        return Ok(None);
    };
    let entry = &table.entries[prev];
    if level > entry.level {
        return match entry.menu {
            true => Ok(Some(prev)),
            false => Err("Non-menu entries cannot have subtopics."),
        };
    }
    // Up from the previous entry to the first menu with a lower level.
    let mut up = entry.parent;
    while let Some(p) = up {
        if table.entries[p].level < level {
            return Ok(Some(p));
        }
        up = table.entries[p].parent;
    }
    Ok(None)
}

/// Orders a menu's (or the top's) entries by level, lowest first, keeping file order
/// among equal levels.
fn sort_by_level(table: &mut Table, parent: Option<usize>) {
    let mut ids = match parent {
        Some(p) => std::mem::take(&mut table.entries[p].children),
        None => std::mem::take(&mut table.top),
    };
    ids.sort_by_key(|&id| table.entries[id].level);
    match parent {
        Some(p) => table.entries[p].children = ids,
        None => table.top = ids,
    }
}

/// The text of a topic value: a symbol, string or number as written.
fn topic_text(value: &Value) -> String {
    match value {
        Value::Symbol(s) | Value::String(s) | Value::InstanceName(s) => s.to_string(),
        other => other.display().to_string(),
    }
}

/// Follows the topics from where the last lookup ended; the text of the entry reached, or
/// `None` (the path names no entry, or ends at the top).
fn look_up(table: &mut Table, topics: &[Value]) -> Option<String> {
    let up = |table: &Table, at: Option<usize>| at.and_then(|m| table.entries[m].parent);
    if topics.is_empty() {
        table.current = up(table, table.current);
        return table.current.map(|m| table.entries[m].text.clone());
    }
    let mut shown = None;
    for topic in topics {
        let topic = topic_text(topic);
        if topic == "^" {
            table.current = up(table, table.current);
            shown = table.current;
            continue;
        }
        let wanted = topic.to_uppercase();
        let choices = match table.current {
            Some(m) => &table.entries[m].children,
            None => &table.top,
        };
        let found = choices
            .iter()
            .copied()
            .find(|&id| table.entries[id].name.to_uppercase().starts_with(&wanted))?;
        if table.entries[found].menu {
            table.current = Some(found);
        }
        shown = Some(found);
    }
    shown.map(|id| table.entries[id].text.clone())
}

fn region(env: &mut Environment, file: &str, topics: &[Value]) -> Option<String> {
    let table = env.extension_mut::<Tables>().0.get_mut(file)?;
    look_up(table, topics)
}

fn print_region(env: &mut Environment, args: &Args) -> Eval {
    let router = match crate::io::logical_name(args.get(0)).as_deref() {
        Some("t") => "stdout".to_string(),
        Some(name) if env.is_output_router(name) => name.to_string(),
        _ => return Ok(Value::boolean(false)),
    };
    let file = file_name(args, 1);
    let Some(text) = region(env, &file, &args.values[2..]) else {
        return Ok(Value::boolean(false));
    };
    env.write(&router, &format!("\n{text}"));
    Ok(Value::boolean(true))
}

fn get_region(env: &mut Environment, args: &Args) -> Eval {
    let file = file_name(args, 0);
    let text = region(env, &file, &args.values[1..]).unwrap_or_default();
    Ok(Value::string(&text))
}

/// `(system <lexeme>*)`: the arguments joined into one shell command; the value is the
/// command's wait status as C's `system` gives it (1 with no command: a shell is there).
fn system(env: &mut Environment, args: &Args) -> Eval {
    let command: String = args
        .values
        .iter()
        .map(|v| v.lexeme().unwrap_or("").to_string())
        .collect();
    if command.is_empty() {
        return Ok(Value::Integer(1));
    }
    env.flush();
    let status = std::process::Command::new("sh")
        .arg("-c")
        .arg(&command)
        .status();
    Ok(Value::Integer(match status {
        Ok(s) => wait_status(s),
        Err(_) => -1,
    }))
}

#[cfg(unix)]
fn wait_status(status: std::process::ExitStatus) -> i64 {
    use std::os::unix::process::ExitStatusExt;
    status.into_raw() as i64
}

#[cfg(not(unix))]
fn wait_status(status: std::process::ExitStatus) -> i64 {
    status.code().unwrap_or(-1) as i64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn levels_place_entries_under_menus() {
        let text = "0MBEGIN-ENTRY-A\na\nEND-ENTRY\n1IBEGIN-ENTRY-B\nb\nEND-ENTRY\n\
                    -1MBEGIN-ENTRY-C\nc\nEND-ENTRY\n";
        let table = parse(text).unwrap();
        assert_eq!(table.entries[1].parent, Some(0));
        // The lower level comes first at the top.
        assert_eq!(table.top, vec![2, 0]);
    }

    #[test]
    fn malformed_files_say_where() {
        assert_eq!(
            parse("END-ENTRY\n").err(),
            Some((8, 1, "Unmatched end marker."))
        );
        assert_eq!(
            parse("0MBEGIN-ENTRY-A\nx\n").err(),
            Some((4, 2, "Previous entry not closed."))
        );
        assert_eq!(
            parse("0QBEGIN-ENTRY-A\nEND-ENTRY\n").err(),
            Some((6, 1, "Invalid entry type."))
        );
    }
}
