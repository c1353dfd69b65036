//! Generic functions: each generic's methods, kept in CLIPS's precedence order (most
//! specific first), dispatch to the first applicable method, and the `call-next-method`
//! family. A generic that overloads a builtin gets implicit "system" methods that call it.
//!
//! Precedence between two methods (Basic Programming Guide, "Method Precedence"): their
//! parameters are compared left to right. A regular parameter precedes a wildcard one; a
//! more specific class list precedes a more general one (a subclass precedes its
//! superclass, a restricted parameter an unrestricted one, a shorter list a longer one);
//! a parameter with a query precedes one without. When every compared parameter ties, the
//! method with more required parameters precedes, then the one without a wildcard. A new
//! method that ties with none goes after every method it does not precede.

use crate::env::Environment;
use crate::eval::{Eval, Frame, Unwind};
use crate::function::{Builtin, Types};
use crate::value::{Multifield, Value};
use clipsx_lang::ast::{Defgeneric, Defmethod, Expr, MethodParam, QualifiedName};
use clipsx_lang::classes::{is_a, is_subclass};
use clipsx_lang::diagnostic::ErrorId;
use std::sync::Arc;

/// A parameter's query.
#[derive(Clone, Debug)]
pub enum Query {
    /// The user's expression, with its shape (the expression without source positions)
    /// for telling restrictions apart.
    Expr { expr: Expr, shape: String },
    /// An implicit method's wildcard takes at most this many arguments.
    AtMost(usize),
}

impl Query {
    fn shape(&self) -> String {
        match self {
            Query::Expr { shape, .. } => shape.clone(),
            Query::AtMost(n) => format!("at most {n}"),
        }
    }
}

/// What one parameter accepts: any of `classes` (any value when empty) that passes `query`.
#[derive(Clone, Debug, Default)]
pub struct Restriction {
    pub classes: Vec<String>,
    pub query: Option<Query>,
}

#[derive(Debug)]
pub struct Method {
    pub index: u32,
    /// An implicit method standing for the builtin the generic overloads.
    pub system: bool,
    /// One per parameter; the last is the wildcard's when `wildcard`.
    pub restrictions: Vec<Restriction>,
    /// The parameters' names, as `restrictions` (none for a system method).
    pub names: Vec<String>,
    pub wildcard: bool,
    pub body: Vec<Expr>,
    pub pretty: String,
}

impl Method {
    fn required(&self) -> usize {
        self.restrictions.len() - usize::from(self.wildcard)
    }
}

/// A generic's methods in precedence order, and the index the next new method gets.
#[derive(Debug)]
pub struct Methods {
    pub list: Vec<Arc<Method>>,
    next_index: u32,
    /// What `watch generic-functions` / `watch methods` trace.
    pub traces: crate::generic_watch::Traces,
}

impl Default for Methods {
    fn default() -> Self {
        Methods {
            list: Vec::new(),
            next_index: 1,
            traces: Default::default(),
        }
    }
}

impl Methods {
    pub fn by_index(&self, index: u32) -> Option<&Arc<Method>> {
        self.list.iter().find(|m| m.index == index)
    }
}

/// A method being executed: its generic, its index and the arguments of the call.
#[derive(Clone, Debug)]
pub(crate) struct GenericCall {
    key: String,
    method: u32,
    args: Vec<Value>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Precedence {
    Higher,
    Identical,
    Lower,
}

/// Where a new method goes among `methods`.
pub(crate) enum Placement {
    /// It has the same restrictions as the method at this position.
    Same(usize),
    Insert(usize),
}

fn compare_classes(new: &[String], old: &[String]) -> Precedence {
    match (new.is_empty(), old.is_empty()) {
        (true, true) => return Precedence::Identical,
        (true, false) => return Precedence::Lower,
        (false, true) => return Precedence::Higher,
        _ => {}
    }
    let mut differ = false;
    for (a, b) in new.iter().zip(old) {
        if a != b {
            differ = true;
            if is_subclass(a, b) {
                return Precedence::Higher;
            }
            if is_subclass(b, a) {
                return Precedence::Lower;
            }
        }
    }
    match new.len().cmp(&old.len()) {
        std::cmp::Ordering::Less => Precedence::Higher,
        std::cmp::Ordering::Greater => Precedence::Lower,
        _ if differ => Precedence::Lower,
        _ => Precedence::Identical,
    }
}

/// How a new method with `new` restrictions ranks against `old`.
fn compare(new: &[Restriction], wildcard: bool, old: &Method) -> Precedence {
    let (n, o) = (new.len(), old.restrictions.len());
    let mut differ = false;
    for i in 0..n.min(o) {
        if wildcard && i == n - 1 && !old.wildcard {
            return Precedence::Lower;
        }
        if old.wildcard && i == o - 1 && !wildcard {
            return Precedence::Higher;
        }
        let (a, b) = (&new[i], &old.restrictions[i]);
        let by_class = compare_classes(&a.classes, &b.classes);
        if by_class != Precedence::Identical {
            return by_class;
        }
        match (&a.query, &b.query) {
            (None, Some(_)) => return Precedence::Lower,
            (Some(_), None) => return Precedence::Higher,
            (Some(x), Some(y)) if x.shape() != y.shape() => differ = true,
            _ => {}
        }
    }
    if n == o {
        return if differ {
            Precedence::Lower
        } else {
            Precedence::Identical
        };
    }
    // With equal leading parameters, more required parameters rank higher; otherwise, as
    // CLIPS 6.4 decides it, a method with a wildcard ranks lower and one without higher.
    if n - usize::from(wildcard) > old.required() || !wildcard {
        Precedence::Higher
    } else {
        Precedence::Lower
    }
}

pub(crate) fn placement(methods: &[Arc<Method>], new: &[Restriction], wildcard: bool) -> Placement {
    for (i, m) in methods.iter().enumerate() {
        match compare(new, wildcard, m) {
            Precedence::Identical => return Placement::Same(i),
            Precedence::Higher => return Placement::Insert(i),
            Precedence::Lower => {}
        }
    }
    Placement::Insert(methods.len())
}

/// The class a value belongs to, as method restrictions see it.
pub fn class_of(value: &Value) -> &'static str {
    match value {
        Value::Integer(_) => "INTEGER",
        Value::Float(_) => "FLOAT",
        Value::Symbol(_) => "SYMBOL",
        Value::String(_) => "STRING",
        Value::InstanceName(_) => "INSTANCE-NAME",
        Value::Multifield(_) => "MULTIFIELD",
        Value::Fact(_) | Value::DummyFact => "FACT-ADDRESS",
        Value::DummyInstance => "INSTANCE-ADDRESS",
        Value::NullPointer => "EXTERNAL-ADDRESS",
        Value::Void => "",
    }
}

/// The classes of an implicit method's parameter that accepts `types`, in the order CLIPS
/// lists them.
fn classes_of(types: Types) -> Vec<String> {
    let every = [
        Types::INTEGER,
        Types::FLOAT,
        Types::SYMBOL,
        Types::STRING,
        Types::INSTANCE_NAME,
        Types::MULTIFIELD,
        Types::FACT_ADDRESS,
    ];
    if every.iter().all(|t| types.contains(*t)) {
        return Vec::new();
    }
    let mut classes = Vec::new();
    let mut group = |both: &str, parts: [(Types, &str); 2]| {
        // (`contains` tells whether types overlap: both parts must be there.)
        if parts.iter().all(|(t, _)| types.contains(*t)) {
            classes.push(both.to_string());
        } else {
            for (t, name) in parts {
                if types.contains(t) {
                    classes.push(name.to_string());
                }
            }
        }
    };
    group(
        "LEXEME",
        [(Types::SYMBOL, "SYMBOL"), (Types::STRING, "STRING")],
    );
    group(
        "NUMBER",
        [(Types::INTEGER, "INTEGER"), (Types::FLOAT, "FLOAT")],
    );
    for (t, name) in [
        (Types::INSTANCE_NAME, "INSTANCE-NAME"),
        (Types::FACT_ADDRESS, "FACT-ADDRESS"),
        (Types::MULTIFIELD, "MULTIFIELD"),
    ] {
        if types.contains(t) {
            classes.push(name.to_string());
        }
    }
    classes.reverse();
    classes
}

/// The implicit method of a generic that overloads `builtin`: its arity and argument
/// types as restrictions.
pub(crate) fn implicit_method(builtin: &Builtin) -> Method {
    let min = builtin.arity.min;
    let mut restrictions: Vec<Restriction> = (0..min)
        .map(|i| Restriction {
            classes: classes_of(builtin.arg_types.of(i)),
            query: None,
        })
        .collect();
    let wildcard = builtin.arity.max != Some(min);
    if wildcard {
        restrictions.push(Restriction {
            classes: classes_of(builtin.arg_types.of(min)),
            query: builtin.arity.max.map(|max| Query::AtMost(max - min)),
        });
    }
    Method {
        index: 0,
        system: true,
        restrictions,
        names: Vec::new(),
        wildcard,
        body: Vec::new(),
        pretty: String::new(),
    }
}

/// The `Debug` text of an expression without its source positions (`span: 3..9`).
fn shape_of(expr: &Expr) -> String {
    let text = format!("{expr:?}");
    let mut out = String::with_capacity(text.len());
    let mut rest = text.as_str();
    while let Some(at) = rest.find("span: ") {
        out.push_str(&rest[..at]);
        rest = &rest[at + "span: ".len()..];
        let end = rest
            .find(|c: char| !(c.is_ascii_digit() || c == '.'))
            .unwrap_or(rest.len());
        rest = &rest[end..];
    }
    out.push_str(rest);
    out
}

pub(crate) fn restrictions_of(
    params: &[MethodParam],
    rest: Option<&MethodParam>,
) -> Vec<Restriction> {
    params
        .iter()
        .chain(rest)
        .map(|p| Restriction {
            classes: p.types.iter().map(|t| t.text.clone()).collect(),
            query: p.query.as_ref().map(|q| Query::Expr {
                expr: q.clone(),
                shape: shape_of(q),
            }),
        })
        .collect()
}

/// `name #N  (TYPE ...) ...`: a method as `list-defmethods` and `preview-generic` show it.
pub fn describe_method(name: &str, method: &Method) -> String {
    let mut text = format!("{name} #");
    if method.system {
        text.push_str("SYS");
    }
    text.push_str(&format!("{:<2} ", method.index));
    let n = method.restrictions.len();
    let parts: Vec<String> = method
        .restrictions
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let last_wild = method.wildcard && i + 1 == n;
            if last_wild && r.classes.is_empty() && r.query.is_none() {
                return "$?".to_string();
            }
            let mut items = r.classes.clone();
            if r.query.is_some() {
                items.push("<qry>".to_string());
            }
            let open = if last_wild { "($? " } else { "(" };
            format!("{open}{})", items.join(" "))
        })
        .collect();
    text.push_str(&parts.join(" "));
    text
}

pub(crate) fn bare(key: &str) -> &str {
    crate::modules::bare_name(key)
}

impl Environment {
    /// The methods of the generic filed under `key`.
    pub fn generic_methods(&self, key: &str) -> Option<&Methods> {
        self.methods.get(key)
    }

    /// The generic filed under `key` exists from now on: a new one gets the implicit
    /// method of the builtin it overloads.
    fn ensure_generic(&mut self, key: &str, name: &QualifiedName) {
        if self.generics.get(key).is_some() {
            return;
        }
        let module = self
            .modules
            .name(self.modules.module_of_key(key))
            .to_string();
        let pretty = format!("(defgeneric {module}::{})\n", name.name);
        let generic = Defgeneric {
            name: name.clone(),
            comment: None,
        };
        self.generics.define(key, generic, pretty);
        let mut methods = Methods::default();
        methods.traces.generic = self.watch.generic_functions;
        if let Some(id) = self.functions.lookup(bare(key)) {
            let mut method = implicit_method(self.functions.get(id));
            method.index = methods.next_index;
            methods.next_index += 1;
            if self.watch.methods {
                methods.traces.methods.insert(method.index);
            }
            methods.list.push(Arc::new(method));
        }
        self.methods.insert(key.to_string(), methods);
    }

    pub(crate) fn define_generic(&mut self, g: Defgeneric, pretty: String) {
        let key = self.defining_key(&g.name);
        self.ensure_generic(&key, &g.name);
        self.generics.define(&key, g, pretty);
    }

    pub(crate) fn define_method(&mut self, m: Defmethod, pretty: String) {
        let key = self.defining_key(&m.name);
        self.ensure_generic(&key, &m.name);
        let restrictions = restrictions_of(&m.params, m.rest.as_ref());
        let names = m
            .params
            .iter()
            .chain(m.rest.as_ref())
            .map(|p| p.name.text.clone())
            .collect();
        let wildcard = m.rest.is_some();
        let watched = self.watch.methods;
        let methods = self.methods.entry(key).or_default();
        let mut method = Method {
            index: 0,
            system: false,
            restrictions,
            names,
            wildcard,
            body: m.body,
            pretty,
        };
        let announced = match placement(&methods.list, &method.restrictions, wildcard) {
            Placement::Same(i) => {
                method.index = methods.list[i].index;
                let index = method.index;
                methods.list[i] = Arc::new(method);
                (index, false)
            }
            Placement::Insert(mut at) => {
                let wanted = m.index.map(|i| i as u32);
                let replaced = wanted.and_then(|i| methods.list.iter().position(|x| x.index == i));
                if let Some(old) = replaced {
                    methods.list.remove(old);
                    if old < at {
                        at -= 1;
                    }
                }
                method.index = match wanted {
                    Some(i) => {
                        methods.next_index = methods.next_index.max(i + 1);
                        i
                    }
                    None => {
                        methods.next_index += 1;
                        methods.next_index - 1
                    }
                };
                if watched {
                    methods.traces.methods.insert(method.index);
                }
                let index = method.index;
                methods.list.insert(at, Arc::new(method));
                (index, replaced.is_none())
            }
        };
        if self.printing_compilations() {
            self.announce_method(announced.0, announced.1);
        }
    }

    /// Whether `method` applies to `args`: arity, classes, then queries (evaluated with the
    /// parameters bound and `?current-argument` the argument being tested).
    fn applicable(&mut self, key: &str, method: &Method, args: &[Value]) -> Eval<bool> {
        let n = method.restrictions.len();
        let arity_ok = if method.wildcard {
            args.len() + 1 >= n
        } else {
            args.len() == n
        };
        if !arity_ok {
            return Ok(false);
        }
        let mut frame: Option<Frame> = None;
        for (i, arg) in args.iter().enumerate() {
            let r = &method.restrictions[i.min(n - 1)];
            if !r.classes.is_empty() {
                if let Value::InstanceName(name) = arg {
                    // Its class is the class of the instance it names, and clipsx has no
                    // instances (COOL): CLIPS's error when there is none, which halts the
                    // dispatch as a failing query does.
                    self.error(
                        ErrorId::new("GENRCEXE", 3),
                        format!(
                            "Unable to determine class of [{name}] in generic function '{}'.",
                            bare(key)
                        ),
                    );
                    self.query_failed = true;
                    return Ok(false);
                }
                if !r.classes.iter().any(|c| is_a(class_of(arg), c)) {
                    return Ok(false);
                }
            }
            match &r.query {
                None => {}
                // An implicit method's wildcard takes at most `k` arguments.
                Some(Query::AtMost(k)) if args.len() + 1 - n > *k => return Ok(false),
                Some(Query::AtMost(_)) => {}
                Some(Query::Expr { expr, .. }) => {
                    let frame = frame.get_or_insert_with(|| bind_parameters(method, args));
                    frame.set("current-argument", arg.clone());
                    let value = match self.eval(expr, frame) {
                        Ok(v) | Err(Unwind::Return(v)) => v,
                        Err(Unwind::Error) => {
                            // As in CLIPS, a failing query makes its method not applicable
                            // and leaves the error set for the rest of the dispatch.
                            self.query_failed = true;
                            return Ok(false);
                        }
                        Err(e) => return Err(e),
                    };
                    if value == Value::boolean(false) {
                        return Ok(false);
                    }
                }
            }
        }
        Ok(true)
    }

    /// The first method of the generic `key` after the one with index `after` (from the
    /// start when `None`) that applies to `args`.
    fn next_applicable(
        &mut self,
        key: &str,
        after: Option<u32>,
        args: &[Value],
    ) -> Eval<Option<Arc<Method>>> {
        let list = match self.methods.get(key) {
            Some(m) => m.list.clone(),
            None => return Ok(None),
        };
        let start = match after {
            Some(i) => list
                .iter()
                .position(|m| m.index == i)
                .map_or(list.len(), |p| p + 1),
            None => 0,
        };
        let outer = std::mem::replace(&mut self.query_failed, false);
        let mut found = None;
        for method in &list[start..] {
            match self.applicable(key, method, args) {
                Ok(false) => {}
                Ok(true) => {
                    found = Some(Arc::clone(method));
                    break;
                }
                Err(e) => {
                    self.query_failed = outer;
                    return Err(e);
                }
            }
        }
        if !std::mem::replace(&mut self.query_failed, outer) {
            return Ok(found);
        }
        // A query failed on the way: the method found starts with the error set, so it
        // halts at once, as CLIPS reports it; with none found there is no other message.
        if let Some(method) = found.filter(|m| !m.system) {
            self.execution_halted(&format!(
                "generic function '{}' method #{}",
                bare(key),
                method.index
            ));
        }
        Err(Unwind::Error)
    }

    /// Every method of the generic `key` that applies to `args`, most specific first.
    pub fn applicable_methods(&mut self, key: &str, args: &[Value]) -> Eval<Vec<Arc<Method>>> {
        let list = self
            .methods
            .get(key)
            .map(|m| m.list.clone())
            .unwrap_or_default();
        let outer = std::mem::replace(&mut self.query_failed, false);
        let mut found = Vec::new();
        for method in list {
            match self.applicable(key, &method, args) {
                Ok(true) => found.push(method),
                Ok(false) => {}
                Err(e) => {
                    self.query_failed = outer;
                    return Err(e);
                }
            }
        }
        if std::mem::replace(&mut self.query_failed, outer) {
            return Err(Unwind::Error);
        }
        Ok(found)
    }

    /// A call of the generic `key`: its most specific applicable method runs.
    pub(crate) fn call_generic(&mut self, key: &str, args: Vec<Value>) -> Eval {
        self.dispatch(key, None, args)
    }

    fn dispatch(&mut self, key: &str, after: Option<u32>, args: Vec<Value>) -> Eval {
        self.eval_depth += 1;
        let found = self.next_applicable(key, after, &args);
        self.eval_depth -= 1;
        match found? {
            Some(method) => self.run_dispatched(key, &method, args),
            None => Err(self.error(
                ErrorId::new("GENRCEXE", 1),
                format!("No applicable methods for '{}'.", bare(key)),
            )),
        }
    }

    /// A method chosen by a dispatch runs one evaluation level deeper, traced by
    /// `(watch generic-functions)`.
    fn run_dispatched(&mut self, key: &str, method: &Method, args: Vec<Value>) -> Eval {
        self.eval_depth += 1;
        let traced = self.generic_traced(key).then(|| args.clone());
        if let Some(args) = &traced {
            self.trace_call(&format!("GNC >> {}  ", bare(key)), args);
        }
        let result = self.run_method(key, method, args);
        if let Some(args) = &traced {
            self.trace_call(&format!("GNC << {}  ", bare(key)), args);
        }
        self.eval_depth -= 1;
        result
    }

    fn run_method(&mut self, key: &str, method: &Method, args: Vec<Value>) -> Eval {
        let name = bare(key).to_string();
        let max_depth = self.limits.max_call_depth;
        if self.call_depth >= max_depth {
            return Err(self.error(
                ErrorId::CLIPSX_CALL_DEPTH,
                format!("Generic function calls nested more than {max_depth} deep (in '{name}')."),
            ));
        }
        self.generic_calls.push(GenericCall {
            key: key.to_string(),
            method: method.index,
            args: args.clone(),
        });
        let traced = self.method_traced(key, method.index).then(|| {
            let index = if method.system {
                format!("SYS{}", method.index)
            } else {
                method.index.to_string()
            };
            (format!("{name}:#{index}  "), args.clone())
        });
        if let Some((head, args)) = &traced {
            self.trace_call(&format!("MTH >> {head}"), args);
        }
        self.call_depth += 1;
        let result = if method.system {
            self.call_builtin(&name, args)
        } else {
            let mut frame = bind_parameters(method, &args);
            let context = format!(" in generic function '{name}' method #{}", method.index);
            self.unbound_context
                .push(crate::env::Running::Method(context));
            let result = self.eval_actions(&method.body, &mut frame);
            self.unbound_context.pop();
            result
        };
        self.call_depth -= 1;
        if let Some((head, args)) = &traced {
            self.trace_call(&format!("MTH << {head}"), args);
        }
        self.generic_calls.pop();
        match result {
            Ok(v) | Err(Unwind::Return(v)) => Ok(v),
            Err(Unwind::Break) => Ok(Value::boolean(false)),
            Err(Unwind::Error) => {
                if !method.system {
                    self.execution_halted(&format!(
                        "generic function '{name}' method #{}",
                        method.index
                    ));
                }
                Err(Unwind::Error)
            }
        }
    }

    fn shadowed_error(&mut self) -> Unwind {
        self.error(
            ErrorId::new("GENRCEXE", 2),
            "Shadowed methods not applicable in current context.",
        )
    }

    /// `(call-next-method)`: the next applicable method, with the same arguments.
    pub fn call_next_method(&mut self) -> Eval {
        let Some(call) = self.generic_calls.last().cloned() else {
            return Err(self.shadowed_error());
        };
        match self.next_applicable(&call.key, Some(call.method), &call.args)? {
            Some(method) => self.run_method(&call.key, &method, call.args),
            None => Err(self.shadowed_error()),
        }
    }

    /// `(override-next-method <arg>*)`: the next applicable method for new arguments.
    pub fn override_next_method(&mut self, args: Vec<Value>) -> Eval {
        let Some(call) = self.generic_calls.last().cloned() else {
            return Err(self.shadowed_error());
        };
        self.dispatch(&call.key, Some(call.method), args)
    }

    /// `(next-methodp)`: whether a shadowed method applies.
    pub fn next_methodp(&mut self) -> Eval<bool> {
        let Some(call) = self.generic_calls.last().cloned() else {
            return Ok(false);
        };
        Ok(self
            .next_applicable(&call.key, Some(call.method), &call.args)?
            .is_some())
    }

    /// `(call-specific-method <generic> <index> <arg>*)`, the method already found.
    pub fn call_specific_method(&mut self, key: &str, index: u32, args: Vec<Value>) -> Eval {
        let Some(method) = self
            .methods
            .get(key)
            .and_then(|m| m.by_index(index))
            .cloned()
        else {
            return Ok(Value::boolean(false));
        };
        let outer = std::mem::replace(&mut self.query_failed, false);
        let applies = self.applicable(key, &method, &args);
        self.query_failed = outer;
        if !applies? {
            return Err(self.error(
                ErrorId::new("GENRCEXE", 4),
                format!(
                    "Generic function '{}' method #{index} is not applicable to the given arguments.",
                    bare(key)
                ),
            ));
        }
        self.run_dispatched(key, &method, args)
    }

    /// Removes method `index` of the generic `key` (every user method for `None`). The
    /// implicit method of an overloaded builtin stays: false if it was asked for.
    pub fn undefine_method(&mut self, key: &str, index: Option<u32>) -> bool {
        let Some(methods) = self.methods.get_mut(key) else {
            return false;
        };
        match index {
            None => {
                methods.list.retain(|m| m.system);
                let kept: Vec<u32> = methods.list.iter().map(|m| m.index).collect();
                methods.traces.methods.retain(|i| kept.contains(i));
                true
            }
            Some(i) => match methods.list.iter().position(|m| m.index == i) {
                Some(at) if !methods.list[at].system => {
                    methods.list.remove(at);
                    methods.traces.methods.remove(&i);
                    true
                }
                _ => false,
            },
        }
    }

    /// Removes the generic `key` and its methods; false if there is none.
    pub fn undefine_generic(&mut self, key: &str) -> bool {
        self.methods.remove(key);
        self.generics.remove(key)
    }

    /// Whether a method of a generic is running (CLIPS refuses to change it then).
    pub fn generic_busy(&self, key: &str) -> bool {
        self.generic_calls.iter().any(|c| c.key == key)
    }
}

/// A frame with a method's parameters bound to `args` (the wildcard to the rest).
fn bind_parameters(method: &Method, args: &[Value]) -> Frame {
    let mut frame = Frame::new();
    let required = method.required();
    for (name, value) in method.names.iter().zip(args).take(required) {
        frame.set(name, value.clone());
    }
    if method.wildcard {
        if let Some(name) = method.names.last() {
            // Multifield arguments are spliced into the wildcard (multifields do not nest),
            // as for deffunctions.
            let mut rest = Vec::new();
            for v in args.get(required..).unwrap_or(&[]) {
                match v {
                    Value::Multifield(m) => rest.extend(m.as_slice().iter().cloned()),
                    other => rest.push(other.clone()),
                }
            }
            frame.set(name, Value::Multifield(Multifield::new(rest)));
        }
    }
    frame
}

#[cfg(test)]
mod tests {
    use super::*;

    fn r(classes: &[&str]) -> Restriction {
        Restriction {
            classes: classes.iter().map(|c| c.to_string()).collect(),
            query: None,
        }
    }

    fn method(restrictions: Vec<Restriction>, wildcard: bool) -> Method {
        Method {
            index: 1,
            system: false,
            restrictions,
            names: Vec::new(),
            wildcard,
            body: Vec::new(),
            pretty: String::new(),
        }
    }

    #[test]
    fn a_subclass_precedes_its_superclass_and_a_regular_parameter_a_wildcard() {
        let number = method(vec![r(&["NUMBER"])], false);
        assert_eq!(
            compare(&[r(&["INTEGER"])], false, &number),
            Precedence::Higher
        );
        assert_eq!(compare(&[r(&[])], false, &number), Precedence::Lower);
        assert_eq!(
            compare(&[r(&["NUMBER"])], false, &number),
            Precedence::Identical
        );
        assert_eq!(
            compare(&[r(&["INTEGER"])], true, &number),
            Precedence::Lower
        );
    }

    #[test]
    fn implicit_methods_list_their_classes_as_clips_does() {
        assert_eq!(
            classes_of(Types::LEXEME.or(Types::INSTANCE_NAME)),
            ["INSTANCE-NAME", "LEXEME"]
        );
        assert!(classes_of(Types::ANY).is_empty());
    }
}
