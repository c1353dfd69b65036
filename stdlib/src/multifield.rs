//! Multifield values: construction, access, search, editing, set operations, `explode$` /
//! `implode$` and `sort`.

use crate::args::integer;
use clipsx_lang::diagnostic::ErrorId;
use clipsx_lang::lexer::{tokenize, unescape_string, TokenKind};
use clipsx_lang::Arity;
use clipsx_runtime::function::OnError;
use clipsx_runtime::{ArgTypes, Args, Environment, Eval, Multifield, Registry, Types, Value};

const MF: Types = Types::MULTIFIELD;
const INT: Types = Types::INTEGER;

pub fn install(r: &mut Registry) {
    r.strict("create$", Arity::ANY, create)
        .doc("a multifield of its arguments' fields, multifields spliced in")
        .on_error(OnError::EmptyMultifield)
        .returns(Types::MULTIFIELD);
    r.lazy("expand$", Arity::exactly(1), |e, _, _| {
        // In an argument list the evaluator splices the fields instead of calling this;
        // anywhere else CLIPS reports it without evaluating the argument.
        let _ = e.error(
            ErrorId::new("MISCFUN", 1),
            "The function 'expand$' must be used in the argument list of a function call.",
        );
        Ok(Value::boolean(false))
    })
    .doc("in an argument list, its multifield's fields as separate arguments")
    .on_error(OnError::False);
    r.strict_typed("length$", Arity::exactly(1), ArgTypes::all(MF), length)
        .doc("the number of fields of a multifield")
        .on_error(OnError::Zero)
        .returns(Types::INTEGER);
    r.strict_typed(
        "nth$",
        Arity::exactly(2),
        ArgTypes {
            default: MF,
            each: &[INT],
        },
        nth,
    )
    .doc("the field at a 1-based index, or nil when out of range")
    .on_error(OnError::EmptyString);
    r.strict_typed(
        "member$",
        Arity::exactly(2),
        ArgTypes {
            default: MF,
            each: &[Types::ANY],
        },
        member,
    )
    .doc("the index of a value (or the index range of a sequence) in a multifield, or FALSE")
    .on_error(OnError::False);
    r.strict_typed(
        "subseq$",
        Arity::exactly(3),
        ArgTypes {
            default: INT,
            each: &[MF],
        },
        subseq,
    )
    .doc("the fields between two 1-based indices, clamped to the multifield")
    .on_error(OnError::EmptyMultifield)
    .returns(Types::MULTIFIELD);
    r.strict_typed(
        "insert$",
        Arity::at_least(3),
        ArgTypes {
            default: Types::ANY,
            each: &[MF, INT],
        },
        insert,
    )
    .doc("a multifield with values inserted before a 1-based index")
    .on_error(OnError::EmptyMultifield)
    .returns(Types::MULTIFIELD);
    r.strict_typed(
        "delete$",
        Arity::exactly(3),
        ArgTypes {
            default: INT,
            each: &[MF],
        },
        delete,
    )
    .doc("a multifield without the fields of an index range")
    .on_error(OnError::EmptyMultifield)
    .returns(Types::MULTIFIELD);
    r.strict_typed(
        "replace$",
        Arity::at_least(4),
        ArgTypes {
            default: Types::ANY,
            each: &[MF, INT, INT],
        },
        replace,
    )
    .doc("a multifield with an index range replaced by values")
    .on_error(OnError::EmptyMultifield)
    .returns(Types::MULTIFIELD);
    r.strict_typed("first$", Arity::exactly(1), ArgTypes::all(MF), first)
        .doc("a multifield of the first field (empty for an empty multifield)")
        .on_error(OnError::EmptyMultifield)
        .returns(Types::MULTIFIELD);
    r.strict_typed("rest$", Arity::exactly(1), ArgTypes::all(MF), rest)
        .doc("a multifield of all fields but the first")
        .on_error(OnError::EmptyMultifield)
        .returns(Types::MULTIFIELD);
    r.strict_typed(
        "explode$",
        Arity::exactly(1),
        ArgTypes::all(Types::STRING),
        explode,
    )
    .doc("the fields a string reads as")
    .on_error(OnError::EmptyMultifield)
    .returns(Types::MULTIFIELD);
    r.strict_typed("implode$", Arity::exactly(1), ArgTypes::all(MF), implode)
        .doc("a string of a multifield's fields separated by spaces")
        .on_error(OnError::EmptyString)
        .returns(Types::STRING);
    r.strict_typed("subsetp", Arity::exactly(2), ArgTypes::all(MF), subsetp)
        .doc("TRUE when every field of the first multifield is in the second")
        .on_error(OnError::False);
    r.strict_typed(
        "delete-member$",
        Arity::at_least(2),
        ArgTypes {
            default: Types::ANY,
            each: &[MF],
        },
        delete_member,
    )
    .doc("a multifield without any occurrence of the values (or sequences) given")
    .on_error(OnError::EmptyMultifield)
    .returns(Types::MULTIFIELD);
    r.strict_typed(
        "replace-member$",
        Arity::at_least(3),
        ArgTypes {
            default: Types::ANY,
            each: &[MF],
        },
        replace_member,
    )
    .doc("a multifield with every occurrence of the values (or sequences) replaced")
    .on_error(OnError::EmptyMultifield)
    .returns(Types::MULTIFIELD);
    r.strict_typed("union$", Arity::ANY, ArgTypes::all(MF), union)
        .doc("the fields of every multifield, each once, in order of first appearance")
        .on_error(OnError::EmptyMultifield)
        .returns(Types::MULTIFIELD);
    r.strict_typed(
        "intersection$",
        Arity::at_least(1),
        ArgTypes::all(MF),
        intersection,
    )
    .doc("the fields of the first multifield found in all the others, each once")
    .on_error(OnError::EmptyMultifield)
    .returns(Types::MULTIFIELD);
    r.strict_typed(
        "difference$",
        Arity::at_least(1),
        ArgTypes::all(MF),
        difference,
    )
    .doc("the fields of the first multifield found in none of the others, each once")
    .on_error(OnError::EmptyMultifield)
    .returns(Types::MULTIFIELD);
    r.strict_typed(
        "sort",
        Arity::at_least(1),
        ArgTypes {
            default: Types::ANY,
            each: &[Types::SYMBOL],
        },
        sort,
    )
    .doc("the values sorted (stably) by a comparison function that says when two must swap")
    .on_error(OnError::False);
}

/// The fields of a list of values, multifields spliced in.
fn fields_of(values: &[Value]) -> Vec<Value> {
    let mut fields = Vec::with_capacity(values.len());
    for v in values {
        match v {
            Value::Multifield(m) => fields.extend(m.as_slice().iter().cloned()),
            Value::Void => {}
            other => fields.push(other.clone()),
        }
    }
    fields
}

fn list(fields: Vec<Value>) -> Value {
    Value::Multifield(Multifield::new(fields))
}

/// Argument `i` as a multifield, or CLIPS's type error.
fn multifield<'a>(env: &mut Environment, args: &'a Args, i: usize) -> Eval<&'a [Value]> {
    match args.get(i) {
        Value::Multifield(m) => Ok(m.as_slice()),
        _ => Err(env.type_error(args, i, "multifield")),
    }
}

/// `[MULTIFUN1]`, for one index or a range of indices outside `1..len`.
fn out_of_range(env: &mut Environment, function: &str, start: i64, end: i64, len: usize) -> Eval {
    let what = if start == end {
        format!("index {start}")
    } else {
        format!("index range {start}..{end}")
    };
    Err(env.error(
        ErrorId::new("MULTIFUN", 1),
        format!("Multifield {what} out of range 1..{len} in function '{function}'."),
    ))
}

/// The 0-based half-open range of `start..=end` when it lies inside a multifield of `len`.
fn checked_range(start: i64, end: i64, len: usize) -> Option<std::ops::Range<usize>> {
    if start < 1 || end < start || end > len as i64 {
        return None;
    }
    Some(start as usize - 1..end as usize)
}

fn create(_: &mut Environment, args: &Args) -> Eval {
    Ok(list(fields_of(&args.values)))
}

fn length(env: &mut Environment, args: &Args) -> Eval {
    Ok(Value::Integer(multifield(env, args, 0)?.len() as i64))
}

/// `(nth$ <index> <multifield>)`: the field, or `nil` when the index is out of range.
fn nth(env: &mut Environment, args: &Args) -> Eval {
    let index = integer(env, args, 0)?;
    let m = multifield(env, args, 1)?;
    let field = usize::try_from(index)
        .ok()
        .and_then(|i| i.checked_sub(1))
        .and_then(|i| m.get(i));
    Ok(field.cloned().unwrap_or_else(|| Value::symbol("nil")))
}

/// Where `needle` first occurs in `hay`, as a 0-based start.
fn find_sequence(hay: &[Value], needle: &[Value], from: usize) -> Option<usize> {
    if needle.is_empty() {
        return None;
    }
    (from..=hay.len().checked_sub(needle.len())?).find(|&i| {
        hay[i..i + needle.len()]
            .iter()
            .zip(needle)
            .all(|(a, b)| a.same(b))
    })
}

/// `(member$ <value> <multifield>)`: the 1-based index, or for a multifield value the index
/// range `(start end)` of its first occurrence (`(1 0)` for an empty one, the index for one
/// field); FALSE if absent.
fn member(env: &mut Environment, args: &Args) -> Eval {
    let hay = multifield(env, args, 1)?;
    match args.get(0) {
        Value::Multifield(needle) if needle.is_empty() => {
            Ok(list(vec![Value::Integer(1), Value::Integer(0)]))
        }
        Value::Multifield(needle) => Ok(match find_sequence(hay, needle.as_slice(), 0) {
            Some(i) if needle.len() == 1 => Value::Integer(i as i64 + 1),
            Some(i) => list(vec![
                Value::Integer(i as i64 + 1),
                Value::Integer((i + needle.len()) as i64),
            ]),
            None => Value::boolean(false),
        }),
        value => Ok(match hay.iter().position(|v| v.same(value)) {
            Some(i) => Value::Integer(i as i64 + 1),
            None => Value::boolean(false),
        }),
    }
}

/// `(subseq$ <multifield> <begin> <end>)`: indices are clamped to the multifield.
fn subseq(env: &mut Environment, args: &Args) -> Eval {
    let m = multifield(env, args, 0)?;
    let start = integer(env, args, 1)?.max(1);
    let end = integer(env, args, 2)?.min(m.len() as i64);
    if start > end {
        return Ok(list(Vec::new()));
    }
    Ok(list(m[start as usize - 1..end as usize].to_vec()))
}

/// `(insert$ <multifield> <index> <value>+)`: past the end appends; below 1 is an error.
fn insert(env: &mut Environment, args: &Args) -> Eval {
    let m = multifield(env, args, 0)?;
    let index = integer(env, args, 1)?;
    if index < 1 {
        // Unlike delete$ and replace$, CLIPS's insert$ reports this and goes on (void).
        let _ = out_of_range(env, "insert$", index, index, m.len());
        return Ok(Value::Void);
    }
    let at = usize::try_from(index - 1)
        .unwrap_or(usize::MAX)
        .min(m.len());
    let mut fields = m[..at].to_vec();
    fields.extend(fields_of(&args.values[2..]));
    fields.extend_from_slice(&m[at..]);
    Ok(list(fields))
}

fn delete(env: &mut Environment, args: &Args) -> Eval {
    let m = multifield(env, args, 0)?;
    let (start, end) = (integer(env, args, 1)?, integer(env, args, 2)?);
    let Some(range) = checked_range(start, end, m.len()) else {
        return out_of_range(env, "delete$", start, end, m.len());
    };
    let mut fields = m[..range.start].to_vec();
    fields.extend_from_slice(&m[range.end..]);
    Ok(list(fields))
}

fn replace(env: &mut Environment, args: &Args) -> Eval {
    let m = multifield(env, args, 0)?;
    let (start, end) = (integer(env, args, 1)?, integer(env, args, 2)?);
    let Some(range) = checked_range(start, end, m.len()) else {
        return out_of_range(env, "replace$", start, end, m.len());
    };
    let mut fields = m[..range.start].to_vec();
    fields.extend(fields_of(&args.values[3..]));
    fields.extend_from_slice(&m[range.end..]);
    Ok(list(fields))
}

fn first(env: &mut Environment, args: &Args) -> Eval {
    Ok(list(
        multifield(env, args, 0)?.iter().take(1).cloned().collect(),
    ))
}

fn rest(env: &mut Environment, args: &Args) -> Eval {
    Ok(list(
        multifield(env, args, 0)?.iter().skip(1).cloned().collect(),
    ))
}

/// The values CLIPS's scanner reads from `text`: symbols, strings, numbers and instance
/// names; punctuation and variables read as symbols. The flag says a string was left open.
pub fn read_fields(text: &str) -> (Vec<Value>, bool) {
    let mut fields = Vec::new();
    let mut open_string = false;
    for token in tokenize(text) {
        let piece = &text[token.span.start as usize..token.span.end as usize];
        let value = match token.kind {
            TokenKind::Eof | TokenKind::Unknown => continue,
            TokenKind::String => Value::string(&unescape_string(piece)),
            TokenKind::UnterminatedString => {
                open_string = true;
                Value::string(&unescape_string(piece))
            }
            TokenKind::Integer => Value::Integer(clipsx_lang::lexer::parse_integer(piece).0),
            TokenKind::Float => Value::Float(clipsx_lang::lexer::parse_float(piece)),
            TokenKind::InstanceName => Value::InstanceName(piece[1..piece.len() - 1].into()),
            _ => Value::symbol(piece),
        };
        fields.push(value);
    }
    (fields, open_string)
}

/// The `[SCANNER1]` message CLIPS prints when a string it reads has no closing quote.
pub fn report_open_string(env: &mut Environment) {
    env.write(
        "stderr",
        "\n[SCANNER1] Encountered End-Of-File while scanning a string\n",
    );
}

fn explode(env: &mut Environment, args: &Args) -> Eval {
    let Value::String(text) = args.get(0) else {
        return Err(env.type_error(args, 0, "string"));
    };
    let (fields, open_string) = read_fields(text);
    if open_string {
        report_open_string(env);
    }
    Ok(list(fields))
}

fn implode(env: &mut Environment, args: &Args) -> Eval {
    let m = multifield(env, args, 0)?;
    let mut text = String::new();
    let _ = clipsx_runtime::value::write_fields(&mut text, m);
    Ok(Value::string(&text))
}

fn contains(hay: &[Value], value: &Value) -> bool {
    hay.iter().any(|v| v.same(value))
}

fn subsetp(env: &mut Environment, args: &Args) -> Eval {
    let sub = multifield(env, args, 0)?;
    let of = multifield(env, args, 1)?;
    Ok(Value::boolean(sub.iter().all(|v| contains(of, v))))
}

/// `fields` with every occurrence of `what` (a value, or a multifield as a sequence)
/// replaced by `with`.
fn replace_all(fields: Vec<Value>, what: &Value, with: &[Value]) -> Vec<Value> {
    let needle: &[Value] = match what {
        Value::Multifield(m) => m.as_slice(),
        other => std::slice::from_ref(other),
    };
    if needle.is_empty() {
        return fields;
    }
    let mut out = Vec::with_capacity(fields.len());
    let mut i = 0;
    while i < fields.len() {
        if find_sequence(&fields[i..], needle, 0) == Some(0) {
            out.extend_from_slice(with);
            i += needle.len();
        } else {
            out.push(fields[i].clone());
            i += 1;
        }
    }
    out
}

/// `(delete-member$ <multifield> <value>+)`: each value in turn is removed everywhere.
fn delete_member(env: &mut Environment, args: &Args) -> Eval {
    let mut fields = multifield(env, args, 0)?.to_vec();
    for what in &args.values[1..] {
        fields = replace_all(fields, what, &[]);
    }
    Ok(list(fields))
}

/// `(replace-member$ <multifield> <replacement> <value>+)`.
fn replace_member(env: &mut Environment, args: &Args) -> Eval {
    let mut fields = multifield(env, args, 0)?.to_vec();
    let with = fields_of(std::slice::from_ref(args.get(1)));
    for what in &args.values[2..] {
        fields = replace_all(fields, what, &with);
    }
    Ok(list(fields))
}

/// Each argument checked to be a multifield, in order.
fn multifields<'a>(env: &mut Environment, args: &'a Args) -> Eval<Vec<&'a [Value]>> {
    (0..args.len()).map(|i| multifield(env, args, i)).collect()
}

fn push_once(out: &mut Vec<Value>, v: &Value) {
    if !contains(out, v) {
        out.push(v.clone());
    }
}

fn union(env: &mut Environment, args: &Args) -> Eval {
    let mut out = Vec::new();
    for m in multifields(env, args)? {
        m.iter().for_each(|v| push_once(&mut out, v));
    }
    Ok(list(out))
}

fn intersection(env: &mut Environment, args: &Args) -> Eval {
    let all = multifields(env, args)?;
    let mut out = Vec::new();
    for v in all[0] {
        if all[1..].iter().all(|m| contains(m, v)) {
            push_once(&mut out, v);
        }
    }
    Ok(list(out))
}

fn difference(env: &mut Environment, args: &Args) -> Eval {
    let all = multifields(env, args)?;
    let mut out = Vec::new();
    for v in all[0] {
        if !all[1..].iter().any(|m| contains(m, v)) {
            push_once(&mut out, v);
        }
    }
    Ok(list(out))
}

/// `(sort <function-name> <value>*)`: a stable merge sort; `(f a b)` returning anything but
/// FALSE means `a` must come after `b`.
fn sort(env: &mut Environment, args: &Args) -> Eval {
    let Value::Symbol(name) = args.get(0) else {
        return Err(env.type_error(args, 0, "symbol"));
    };
    let name = name.to_string();
    let deffunction = env
        .deffunction_key(&name)
        .and_then(|k| env.deffunctions().get(&k));
    let halts = deffunction.is_some();
    if let Some(f) = deffunction {
        let params = f.def.params.len();
        if params > 2 || (params < 2 && f.def.rest.is_none()) {
            let expected = "deffunction name expecting two arguments";
            let _ = env.type_error(args, 0, expected);
            return Ok(Value::boolean(false));
        }
    } else if env.functions().lookup(&name).is_none() && env.generic_key(&name).is_none() {
        // CLIPS reports an unknown name and answers FALSE, without stopping evaluation.
        let expected = "function name, deffunction name, or defgeneric name";
        let _ = env.type_error(args, 0, expected);
        return Ok(Value::boolean(false));
    }
    let fields = fields_of(&args.values[1..]);
    let mut sorter = Sorter {
        halts,
        name,
        failed: false,
    };
    let sorted = sorter.sort(env, fields)?;
    if sorter.failed {
        return Err(clipsx_runtime::Unwind::Error);
    }
    Ok(list(sorted))
}

/// A merge sort calling a CLIPS comparison function. As in CLIPS, a builtin comparison that
/// fails counts as "no swap" and the sort goes on (the error is reported once it is done); a
/// deffunction that fails halts it.
struct Sorter {
    name: String,
    halts: bool,
    failed: bool,
}

impl Sorter {
    fn swap(&mut self, env: &mut Environment, a: &Value, b: &Value) -> Eval<bool> {
        match env.call_by_name(&self.name, vec![a.clone(), b.clone()]) {
            Some(Ok(v)) => Ok(v.is_true()),
            Some(Err(e)) if self.halts || e != clipsx_runtime::Unwind::Error => Err(e),
            Some(Err(_)) => {
                self.failed = true;
                Ok(false)
            }
            None => {
                let message = format!("Function '{}' cannot be called by sort.", self.name);
                Err(env.error(ErrorId::CLIPSX_SORT_FUNCTION, message))
            }
        }
    }

    fn sort(&mut self, env: &mut Environment, fields: Vec<Value>) -> Eval<Vec<Value>> {
        if fields.len() < 2 {
            return Ok(fields);
        }
        let mut right = fields;
        let left = right.drain(..right.len().div_ceil(2)).collect();
        let left = self.sort(env, left)?;
        let right = self.sort(env, right)?;
        let mut out = Vec::with_capacity(left.len() + right.len());
        let (mut l, mut r) = (left.into_iter().peekable(), right.into_iter().peekable());
        while let (Some(a), Some(b)) = (l.peek(), r.peek()) {
            let next = if self.swap(env, a, b)? {
                r.next()
            } else {
                l.next()
            };
            out.extend(next);
        }
        out.extend(l);
        out.extend(r);
        Ok(out)
    }
}
