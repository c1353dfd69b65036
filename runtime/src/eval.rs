//! The expression evaluator: variables, calls (builtins and deffunctions) and the special
//! forms. Errors are reported through the router where they happen, as in CLIPS, and then
//! unwind the evaluation with [`Unwind::Error`].

use crate::env::Environment;
use crate::function::{ArgValues, Args, FunctionId, Implementation};
use crate::procedure::Procedure;
use crate::value::{Multifield, Value};
use clipsx_lang::ast::*;
use clipsx_lang::diagnostic::ErrorId;
use clipsx_lang::Arity;
use std::sync::Arc;

/// The deepest nesting of deffunction calls; deeper recursion is an error, not a crash.
pub const MAX_CALL_DEPTH: usize = 512;

/// Evaluations nested between two looks at the room left on the stack.
const STACK_CHECK_EVERY: u32 = 8;
/// The room below which an evaluation continues on a new stack segment: enough for
/// [`STACK_CHECK_EVERY`] levels (an `eval_here` frame is about 1 KiB, and the builtins between
/// two levels add a few more).
const STACK_RED_ZONE: usize = 256 * 1024;
/// The size of each new stack segment.
const STACK_SEGMENT: usize = 2 * 1024 * 1024;

/// Why an evaluation stopped early.
#[derive(Clone, Debug, PartialEq)]
pub enum Unwind {
    /// An error was reported; everything up to the command is abandoned.
    Error,
    /// `(return <value>)` from a deffunction or rule.
    Return(Value),
    /// `(break)` out of a loop.
    Break,
}

pub type Eval<T = Value> = Result<T, Unwind>;

pub use crate::frame::Frame;

impl Environment {
    pub fn eval(&mut self, expr: &Expr, frame: &mut Frame) -> Eval {
        self.steps += 1;
        if self.interrupted_in_eval() {
            return Err(Unwind::Error);
        }
        if let Some(limit) = self.step_limit {
            if self.steps > limit {
                return Err(self.error(
                    ErrorId::CLIPSX_STEP_LIMIT,
                    format!("Evaluation stopped after {limit} steps (the host's step limit)."),
                ));
            }
        }
        match &expr.kind {
            // A leaf evaluates nothing beneath it: no stack to grow, and no call of the large
            // `eval_here` (whose entry and exit alone cost as much as a variable's lookup).
            ExprKind::Literal(lit) => Ok(literal_value(lit)),
            ExprKind::Variable(name) | ExprKind::MultiVariable(name) => match frame.get(name) {
                Some(v) => Ok(v.clone()),
                None => self.variable_not_in_frame(expr, name, frame),
            },
            ExprKind::Global(name) | ExprKind::MultiGlobal(name) => self.global_value(name),
            // Deep expressions and deffunction recursion continue on a fresh stack segment
            // instead of overflowing the caller's thread. The room left is looked at every
            // few levels only (it costs a thread-local read and a call); the red zone covers
            // the levels in between.
            _ => {
                self.nesting += 1;
                let result = match self.nesting % STACK_CHECK_EVERY {
                    0 => stacker::maybe_grow(STACK_RED_ZONE, STACK_SEGMENT, || {
                        self.eval_nested(expr, frame)
                    }),
                    _ => self.eval_nested(expr, frame),
                };
                self.nesting -= 1;
                result
            }
        }
    }

    /// A call or special form: a call goes straight to [`Environment::call`], without the
    /// special forms' large `eval_here` around it.
    #[inline(always)]
    fn eval_nested(&mut self, expr: &Expr, frame: &mut Frame) -> Eval {
        match &expr.kind {
            ExprKind::Call(call) => self.call(call, frame),
            _ => self.eval_here(expr, frame),
        }
    }

    /// A variable the frame does not bind: a fact-set query member's slot (`?f:slot`), or
    /// the unbound variable error.
    #[inline(never)]
    fn variable_not_in_frame(&mut self, expr: &Expr, name: &str, frame: &mut Frame) -> Eval {
        // A running query lists its own references (all `?f:slot`), found by address.
        if let Some(v) = self.listed_member_slot(expr, name) {
            return Ok(v);
        }
        if name.contains(':') {
            return self.member_slot(name, frame);
        }
        // CLIPS names a multifield variable `$?x` only when it is the whole command (see
        // `eval_command`); anywhere else it is `?x`.
        let sigil = if self.command_atom && matches!(expr.kind, ExprKind::MultiVariable(_)) {
            "$?"
        } else {
            "?"
        };
        if let Some(context) = self.unbound_context.last() {
            let message = format!("Variable {sigil}{name} unbound{context}.");
            return Err(self.error(ErrorId::new("PRCCODE", 5), message));
        }
        Err(self.error(
            ErrorId::new("EVALUATN", 1),
            format!("Variable {sigil}{name} is unbound."),
        ))
    }

    /// The value of the global written `name`, or `[GLOBLDEF1]`.
    fn global_value(&mut self, name: &str) -> Eval {
        match self.global_position(name).and_then(|p| self.globals.at(p)) {
            Some(g) => Ok(g.value.clone()),
            None => Err(self.error(
                ErrorId::new("GLOBLDEF", 1),
                format!("Global variable ?*{name}* is unbound."),
            )),
        }
    }

    /// Evaluates a call or special form (`eval` answers the leaves itself).
    fn eval_here(&mut self, expr: &Expr, frame: &mut Frame) -> Eval {
        match &expr.kind {
            ExprKind::Literal(_)
            | ExprKind::Variable(_)
            | ExprKind::MultiVariable(_)
            | ExprKind::Global(_)
            | ExprKind::MultiGlobal(_) => self.eval(expr, frame),
            ExprKind::Call(call) => self.call(call, frame),
            ExprKind::If(form) => {
                if self.eval(&form.condition, frame)?.is_true() {
                    self.eval_actions(&form.then_actions, frame)
                } else if let Some(actions) = &form.else_actions {
                    self.eval_actions(actions, frame)
                } else {
                    Ok(Value::boolean(false))
                }
            }
            ExprKind::While(form) => {
                while self.eval(&form.condition, frame)?.is_true() {
                    match self.eval_actions(&form.body, frame) {
                        Err(Unwind::Break) => break,
                        other => other?,
                    };
                }
                Ok(Value::boolean(false))
            }
            ExprKind::LoopForCount(form) => self.loop_for_count(form, frame),
            ExprKind::Switch(form) => self.switch(form, frame),
            ExprKind::Foreach(form) => self.foreach(form, frame),
            ExprKind::Bind(form) => self.bind(form, frame),
            ExprKind::Query(query) => self.query(query, frame),
        }
    }

    /// Evaluates actions in order; the value is the last one's (FALSE when there are none).
    pub fn eval_actions(&mut self, actions: &[Expr], frame: &mut Frame) -> Eval {
        let mut last = Value::boolean(false);
        for action in actions {
            last = self.eval(action, frame)?;
        }
        Ok(last)
    }

    #[inline(never)]
    fn call(&mut self, call: &Call, frame: &mut Frame) -> Eval {
        let name = call.name.text.as_str();
        if call.is_hidden_expansion() {
            // Outside an argument list the expansion is its value.
            return match call.args.first() {
                Some(e) => self.eval(e, frame),
                None => Ok(Value::Void),
            };
        }
        // Most calls are of builtins, which the reader bound to theirs.
        let deffunction = match call.builtin {
            true => None,
            false => self.deffunction_of(call),
        };
        // As in CLIPS, a procedure's arguments are evaluated one level deeper (watch traces
        // show the depth).
        if let Some(def) = deffunction {
            self.eval_depth += 1;
            let values = self.procedure_args(&call.args, frame, "deffunction", name);
            self.eval_depth -= 1;
            let values = values?;
            if call.expands() {
                let n = def.params.len();
                let arity = if def.rest.is_some() {
                    Arity::at_least(n)
                } else {
                    Arity::exactly(n)
                };
                self.check_spliced_arity(name, arity, values.len())?;
            }
            let result = self.call_deffunction(name, &def, values);
            return self.procedure_failed(result);
        }
        let generic = match !call.builtin && self.generics.has_bare_name(name) {
            true => self.generic_to_call(name),
            false => None,
        };
        if let Some(key) = generic {
            self.eval_depth += 1;
            let values = self.procedure_args(&call.args, frame, "generic function", name);
            self.eval_depth -= 1;
            let result = self.call_generic(&key, values?);
            return self.procedure_failed(result);
        }
        let Some(id) = self.functions.lookup_cached(name, &call.resolved) else {
            return Err(self.error(
                ErrorId::new("EVALUATN", 2),
                format!("No function, generic function or deffunction of name {name} exists for external call."),
            ));
        };
        self.raised_value = None;
        let result = self.call_builtin_expr(id, call, frame);
        if let Err(Unwind::Error) = result {
            // What the console prints after the error: the value the function chose for its
            // own failure, else its usual error value (a failing argument included).
            let chosen = self.raised_value.take();
            self.error_value = chosen.or_else(|| self.functions.get(id).on_error.value());
        }
        result
    }

    /// The deffunction `call`'s name means in the current module. A call remembers it until
    /// the deffunctions or modules change; otherwise one lookup rules out a deffunction of
    /// that name in any module before the module-aware resolution runs.
    fn deffunction_of(&mut self, call: &Call) -> Option<Arc<Procedure>> {
        let generation = self.procedure_generation();
        let module = self.modules.current.index();
        let position = match self.calls.lookup(&call.resolved, generation, module) {
            Some(position) => position,
            None => {
                let name = call.name.text.as_str();
                if !self.deffunctions.has_bare_name(name) {
                    return None;
                }
                let position = self.deffunctions.position(&self.deffunction_key(name)?)?;
                self.calls
                    .store(&call.resolved, generation, module, position);
                position
            }
        };
        self.deffunctions.at(position).map(|d| Arc::clone(&d.def))
    }

    /// Grows whenever what a deffunction name resolves to may have changed.
    fn procedure_generation(&self) -> u64 {
        self.deffunctions.generation() + self.modules.generation()
    }

    /// A deffunction or generic function that fails has FALSE for its value.
    fn procedure_failed(&mut self, result: Eval) -> Eval {
        if let Err(Unwind::Error) = result {
            self.error_value = Some(Value::boolean(false));
        }
        result
    }

    /// Makes the builtin that is running fail with `value` for its value (CLIPS's `/` answers
    /// 1.0 after a division by zero): returns the error to propagate.
    pub fn fail_with(&mut self, error: Unwind, value: Value) -> Unwind {
        self.raised_value = Some(value);
        error
    }

    /// The value of the builtin call that failed last (see [`Environment::fail_with`]).
    pub fn take_error_value(&mut self) -> Option<Value> {
        self.error_value.take()
    }

    fn call_builtin_expr(&mut self, id: FunctionId, call: &Call, frame: &mut Frame) -> Eval {
        let name = call.name.text.as_str();
        // Only function pointers are copied out of the registry (not a host closure's `Arc`).
        match self.functions.get(id).implementation {
            Implementation::Strict(f) => {
                // As in CLIPS, an unbound variable is reported and the function still runs
                // with FALSE in its place (so its own type check may report too); the call
                // then fails all the same.
                // Made first and filled in place: a finished SmallVec is not moved.
                let mut args = Args {
                    function: name,
                    values: ArgValues::new(),
                };
                let unbound = self.eval_args_into(&call.args, frame, true, &mut args.values)?;
                if call.expands() {
                    let arity = self.functions.get(id).arity;
                    self.check_spliced_arity(name, arity, args.values.len())?;
                }
                self.argument_unbound = unbound;
                let result = f(self, &args);
                self.argument_unbound = false;
                if unbound {
                    return Err(Unwind::Error);
                }
                result
            }
            Implementation::Host(_) => {
                let values = self.eval_args(&call.args, frame)?;
                if call.expands() {
                    let arity = self.functions.get(id).arity;
                    self.check_spliced_arity(name, arity, values.len())?;
                }
                self.call_builtin(name, values)
            }
            Implementation::Lazy(f) if call.expands() => {
                // As CLIPS does, a call with sequence expansions gets its arguments evaluated
                // first and passed as values (here through frame variables no source can
                // name).
                let values = self.eval_args(&call.args, frame)?;
                let args = values_as_args(values, frame, call.name.span);
                f(self, frame, &args)
            }
            Implementation::Lazy(f) => f(self, frame, &call.args),
            Implementation::SpecialForm => self.special_call(name, &call.args, frame),
        }
    }

    /// Calls the builtin `name` with arguments already evaluated (a generic's implicit
    /// method). Host functions get their argument types checked first.
    pub(crate) fn call_builtin(&mut self, name: &str, values: Vec<Value>) -> Eval {
        let Some(id) = self.functions.lookup(name) else {
            return Err(self.error(
                ErrorId::new("EVALUATN", 2),
                format!("No function, generic function or deffunction of name {name} exists for external call."),
            ));
        };
        let builtin = self.functions.get(id);
        let types = builtin.arg_types;
        let args = Args::new(name, values);
        match builtin.implementation.clone() {
            Implementation::Strict(f) => f(self, &args),
            Implementation::Host(f) => {
                for (i, v) in args.values.iter().enumerate() {
                    let expected = types.of(i);
                    if !expected.contains(crate::function::Types::of(v)) {
                        return Err(self.type_error(&args, i, &expected.describe()));
                    }
                }
                f(self, &args)
            }
            Implementation::Lazy(f) => {
                // Its arguments, already values, reach it through frame variables no source
                // can name.
                let mut frame = Frame::new();
                let values = args.values.into_vec();
                let exprs = values_as_args(values, &mut frame, clipsx_lang::Span::default());
                f(self, &mut frame, &exprs)
            }
            Implementation::SpecialForm => Ok(Value::boolean(false)),
        }
    }

    /// The calls the reader keeps in call shape but that control evaluation.
    fn special_call(&mut self, name: &str, args: &[Expr], frame: &mut Frame) -> Eval {
        match name {
            "return" => {
                let value = match args.first() {
                    Some(e) => self.eval(e, frame)?,
                    None => Value::Void,
                };
                Err(Unwind::Return(value))
            }
            "break" => Err(Unwind::Break),
            _ => self.eval_actions(args, frame),
        }
    }

    /// The arguments of a deffunction or generic function call; an error while evaluating
    /// them is followed by CLIPS's `[PRCCODE6]` naming the procedure.
    fn procedure_args(
        &mut self,
        args: &[Expr],
        frame: &mut Frame,
        kind: &str,
        name: &str,
    ) -> Eval<Vec<Value>> {
        let mut values = self.arg_vecs.take(args.len());
        let evaluated = self.procedure_args_into(args, frame, kind, name, &mut values);
        match evaluated {
            Ok(()) => Ok(values),
            Err(e) => {
                self.arg_vecs.give(values);
                Err(e)
            }
        }
    }

    /// [`Environment::procedure_args`] into `values`.
    fn procedure_args_into(
        &mut self,
        args: &[Expr],
        frame: &mut Frame,
        kind: &str,
        name: &str,
        values: &mut Vec<Value>,
    ) -> Eval<()> {
        for arg in args {
            let start = values.len();
            let one = std::slice::from_ref(arg);
            let failed = match self.eval_args_into(one, frame, false, values) {
                Ok(_) if values[start..].iter().any(|v| matches!(v, Value::Void)) => {
                    let message = format!(
                        "Functions without a return value are illegal as {kind} arguments."
                    );
                    let _ = self.error(ErrorId::new("PRCCODE", 2), message);
                    true
                }
                Ok(_) => false,
                Err(Unwind::Error) => true,
                Err(other) => return Err(other),
            };
            if failed {
                let bare = name.rsplit("::").next().unwrap_or(name);
                return Err(self.error(
                    ErrorId::new("PRCCODE", 6),
                    format!(
                        "This error occurred while evaluating arguments for the {kind} '{bare}'."
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The arity check of a call whose arguments were spliced (the reader could not count
    /// them): CLIPS's `[ARGACCES1]`.
    fn check_spliced_arity(&mut self, name: &str, arity: Arity, count: usize) -> Eval<()> {
        if count < arity.min || arity.max.is_some_and(|max| count > max) {
            return Err(self.error(
                ErrorId::new("ARGACCES", 1),
                format!("Function '{name}' {}.", arity_phrase(arity, count)),
            ));
        }
        Ok(())
    }

    /// Evaluates `expr` as a whole command (typed at the prompt, or given to `eval`).
    /// (`eval` from a procedure too: its expression is no part of the procedure, so an unbound
    /// variable there is `[EVALUATN1]`.)
    pub fn eval_command(&mut self, expr: &Expr, frame: &mut Frame) -> Eval {
        let procedures = std::mem::take(&mut self.unbound_context);
        self.command_atom = matches!(expr.kind, ExprKind::MultiVariable(_));
        let result = self.eval(expr, frame);
        self.command_atom = false;
        self.unbound_context = procedures;
        result
    }

    /// `eval_args` one evaluation level deeper, as CLIPS evaluates the arguments of a
    /// dispatch such as `override-next-method`.
    pub fn eval_args_deeper(&mut self, args: &[Expr], frame: &mut Frame) -> Eval<Vec<Value>> {
        self.eval_depth += 1;
        let values = self.eval_args(args, frame);
        self.eval_depth -= 1;
        values
    }

    /// Evaluates arguments. A `$?x` argument is passed as one multifield value: CLIPS 6.4
    /// does not expand it into the call (`(nth$ 1 $?x)`, `(length$ $?x)`).
    pub fn eval_args(&mut self, args: &[Expr], frame: &mut Frame) -> Eval<Vec<Value>> {
        self.eval_args_inner(args, frame, false)
            .map(|(values, _)| values)
    }

    /// `eval_args`; with `past_unbound`, an unbound single-field variable (already reported)
    /// stands as FALSE and the second value says one was met.
    fn eval_args_inner(
        &mut self,
        args: &[Expr],
        frame: &mut Frame,
        past_unbound: bool,
    ) -> Eval<(Vec<Value>, bool)> {
        let mut values = Vec::with_capacity(args.len());
        let unbound = self.eval_args_into(args, frame, past_unbound, &mut values)?;
        Ok((values, unbound))
    }

    /// `eval_args_inner`, appending to `values` (a spare vector, the arguments so far, or a
    /// builtin call's arguments in place).
    fn eval_args_into(
        &mut self,
        args: &[Expr],
        frame: &mut Frame,
        past_unbound: bool,
        values: &mut impl ValueSink,
    ) -> Eval<bool> {
        let mut unbound = false;
        for arg in args {
            // After an unbound variable, CLIPS's function stops reading its arguments at its
            // first type check, so the rest are not evaluated (nor reported) at all.
            if unbound {
                values.push(Value::boolean(false));
                continue;
            }
            if let ExprKind::Call(c) = &arg.kind {
                if c.is_expansion() {
                    match c.args.first().map(|e| self.eval(e, frame)).transpose()? {
                        Some(Value::Multifield(m)) => values.push_all(m.as_slice()),
                        Some(v) => values.push(v),
                        None => {}
                    }
                    continue;
                }
            }
            // Each arm pushes its own value: a value chosen between the arms is copied to
            // the stack in halves and read back whole, which stalls the store buffer.
            match self.eval(arg, frame) {
                Ok(value) => values.push(value),
                Err(Unwind::Error)
                    if past_unbound
                        && matches!(
                            arg.kind,
                            ExprKind::Variable(_) | ExprKind::MultiVariable(_)
                        ) =>
                {
                    unbound = true;
                    values.push(Value::boolean(false));
                }
                Err(e) => return Err(e),
            }
        }
        Ok(unbound)
    }

    pub fn call_deffunction(
        &mut self,
        name: &str,
        def: &Arc<Procedure>,
        values: Vec<Value>,
    ) -> Eval {
        let max_depth = self.limits.max_call_depth;
        if self.call_depth >= max_depth {
            return Err(self.error(
                ErrorId::CLIPSX_CALL_DEPTH,
                format!("Deffunction calls nested more than {max_depth} deep (in '{name}')."),
            ));
        }
        let traced = !self.traced_deffunctions.is_empty()
            && self
                .deffunction_key(name)
                .is_some_and(|k| self.traced_deffunctions.contains(k.as_ref()));
        let arguments = if traced { values.clone() } else { Vec::new() };
        let mut frame = Frame::with_capacity(def.params.len() + usize::from(def.rest.is_some()));
        let mut values = values;
        let mut given = values.drain(..);
        for param in &def.params {
            frame.bind_distinct(param, given.next().unwrap_or(Value::Void));
        }
        if let Some(rest) = &def.rest {
            // Multifield arguments are spliced into the wildcard: multifields do not nest.
            let mut fields = Vec::new();
            for v in given.by_ref() {
                match v {
                    Value::Multifield(m) => fields.extend(m.as_slice().iter().cloned()),
                    other => fields.push(other),
                }
            }
            frame.bind_distinct(rest, Value::Multifield(Multifield::new(fields)));
        }
        drop(given);
        // The emptied vector serves a later call's arguments.
        self.arg_vecs.give(values);
        self.call_depth += 1;
        self.eval_depth += 1;
        if traced {
            let bare = crate::modules::bare_name(name);
            self.trace_call(&format!("DFN >> {bare} "), &arguments);
        }
        self.unbound_context
            .push(crate::env::Running::Deffunction(Arc::clone(def)));
        let result = self.eval_actions(&def.body, &mut frame);
        self.unbound_context.pop();
        if traced {
            let bare = crate::modules::bare_name(name);
            self.trace_call(&format!("DFN << {bare} "), &arguments);
        }
        self.eval_depth -= 1;
        self.call_depth -= 1;
        match result {
            Ok(v) | Err(Unwind::Return(v)) => Ok(v),
            Err(Unwind::Break) => Ok(Value::boolean(false)),
            Err(Unwind::Error) => {
                self.execution_halted(&format!("deffunction '{name}'"));
                Err(Unwind::Error)
            }
        }
    }

    /// `(undeffunction name)`: whether the deffunction `name` (as written in the current
    /// module) exists, and if so whether it could be removed (not while it runs, nor while
    /// another construct calls it).
    pub fn undefine_deffunction(&mut self, name: &str) -> Option<bool> {
        let key = self.visible_deffunction(name)?.into_owned();
        let bare = bare_name_of(&key);
        let running = self.unbound_context.iter().any(|r| r.is_deffunction(bare));
        if running || self.procedure_referenced(&key) {
            return Some(false);
        }
        self.deffunctions.remove(&key);
        self.traced_deffunctions.remove(&key);
        Some(true)
    }

    /// A watch trace line: `head`, the evaluation depth and the arguments (`ED:1 (a "b")`).
    pub(crate) fn trace_call(&mut self, head: &str, args: &[Value]) {
        let mut line = format!("{head}ED:{} (", self.eval_depth);
        for (i, v) in args.iter().enumerate() {
            if i > 0 {
                line.push(' ');
            }
            line.push_str(&v.listing_form().to_string());
        }
        line.push_str(")\n");
        self.write("stdout", &line);
    }

    /// Calls the function called `name` (a deffunction or a builtin that takes evaluated
    /// arguments) with already evaluated arguments, as builtins such as `sort` or `funcall`
    /// need. `None` when no such function can be called this way (none of that name, or a
    /// special form or a builtin that evaluates its own arguments).
    pub fn call_by_name(&mut self, name: &str, values: Vec<Value>) -> Option<Eval> {
        let deffunction = self
            .deffunction_key(name)
            .and_then(|k| self.deffunctions.get(&k))
            .map(|d| Arc::clone(&d.def));
        if let Some(def) = deffunction {
            return Some(self.call_deffunction(name, &def, values));
        }
        if let Some(key) = self.generic_to_call(name) {
            return Some(self.call_generic(&key, values));
        }
        let id = self.functions.lookup(name)?;
        let builtin = self.functions.get(id);
        let (arity, types) = (builtin.arity, builtin.arg_types);
        let implementation = builtin.implementation.clone();
        let args = Args::new(name, values);
        if args.len() < arity.min || arity.max.is_some_and(|max| args.len() > max) {
            return Some(Err(self.error(
                ErrorId::new("ARGACCES", 1),
                format!("Function '{name}' {}.", arity_phrase(arity, args.len())),
            )));
        }
        for (i, v) in args.values.iter().enumerate() {
            let expected = types.of(i);
            if !expected.contains(crate::function::Types::of(v)) {
                return Some(Err(self.type_error(&args, i, &expected.describe())));
            }
        }
        match implementation {
            Implementation::Strict(f) => Some(f(self, &args)),
            Implementation::Host(f) => Some(f(self, &args)),
            Implementation::Lazy(_) | Implementation::SpecialForm => None,
        }
    }

    fn integer_of(
        &mut self,
        expr: &Expr,
        frame: &mut Frame,
        function: &str,
        index: usize,
    ) -> Eval<i64> {
        match self.eval(expr, frame)? {
            Value::Integer(i) => Ok(i),
            Value::Float(f) => Ok(f as i64),
            _ => {
                let args = Args {
                    function,
                    values: ArgValues::new(),
                };
                Err(self.type_error(&args, index, "integer"))
            }
        }
    }

    /// `?f:slot` inside a fact-set query: the slot of the fact bound to `?f`.
    fn member_slot(&mut self, name: &str, frame: &Frame) -> Eval {
        let (var, slot) = name.split_once(':').expect("caller checked");
        let id = match frame.get(var) {
            Some(Value::Fact(id)) => *id,
            _ => {
                return Err(self.error(
                    ErrorId::new("EVALUATN", 1),
                    format!("Variable ?{name} is unbound."),
                ))
            }
        };
        // Read in place: this runs for every fact a query visits.
        let found = self.facts.get(id).map(|fact| {
            self.templates
                .get(fact.template)
                .slot_index(slot)
                .map(|i| fact.fields[i].clone())
        });
        match found {
            Some(Some(value)) => Ok(value),
            None => {
                let message = format!(
                    "The variable/slot reference ?{name} cannot be resolved because the referenced fact f-{} has been retracted.",
                    id.0
                );
                Err(self.error(ErrorId::new("PRNTUTIL", 12), message))
            }
            Some(None) => {
                let message = format!(
                    "The variable/slot reference ?{name} is invalid because the referenced fact f-{} does not contain the specified slot.",
                    id.0
                );
                Err(self.error(ErrorId::new("PRNTUTIL", 13), message))
            }
        }
    }

    /// A slot of `fact`, or CLIPS's `[TMPLTDEF1]` error when its template has no such slot.
    pub fn slot_value(&mut self, fact: &crate::facts::Fact, slot: &str) -> Eval {
        let template = self.templates.get(fact.template);
        match template.slot_index(slot) {
            Some(i) => Ok(fact.fields[i].clone()),
            None => {
                let message = format!(
                    "Invalid slot '{slot}' not defined in corresponding deftemplate '{}'.",
                    template.name
                );
                Err(self.error(ErrorId::new("TMPLTDEF", 1), message))
            }
        }
    }

    fn loop_for_count(&mut self, form: &LoopForCount, frame: &mut Frame) -> Eval {
        let start = match &form.start {
            Some(e) => self.integer_of(e, frame, "loop-for-count", 0)?,
            None => 1,
        };
        let end = self.integer_of(&form.end, frame, "loop-for-count", 1)?;
        let mut i = start;
        let mut hint = usize::MAX;
        while i <= end {
            if let Some(var) = &form.variable {
                frame.set_hinted(&mut hint, &var.text, Value::Integer(i));
            }
            match self.eval_actions(&form.body, frame) {
                Err(Unwind::Break) => break,
                other => other?,
            };
            i += 1;
        }
        if let Some(var) = &form.variable {
            frame.unset(&var.text);
        }
        Ok(Value::boolean(false))
    }

    fn switch(&mut self, form: &Switch, frame: &mut Frame) -> Eval {
        let subject = self.eval(&form.subject, frame)?;
        for case in &form.cases {
            if self.eval(&case.value, frame)? == subject {
                return self.eval_actions(&case.actions, frame);
            }
        }
        match &form.default {
            Some(actions) => self.eval_actions(actions, frame),
            None => Ok(Value::boolean(false)),
        }
    }

    fn foreach(&mut self, form: &Foreach, frame: &mut Frame) -> Eval {
        let list = match self.eval(&form.list, frame)? {
            Value::Multifield(m) => m,
            other => Multifield::new(vec![other]),
        };
        let var = form.variable.as_ref().map(|v| v.text.clone());
        let index_name = var.as_ref().map(|v| format!("{v}-index"));
        // The value is the last action's in the last iteration (FALSE when there is none, no
        // value after a break), as in CLIPS.
        let mut result = Ok(Value::boolean(false));
        for (i, value) in list.as_slice().iter().enumerate() {
            if let (Some(v), Some(ix)) = (&var, &index_name) {
                frame.set(v, value.clone());
                frame.set(ix, Value::Integer(i as i64 + 1));
            }
            match self.eval_actions(&form.body, frame) {
                Err(Unwind::Break) => {
                    result = Ok(Value::Void);
                    break;
                }
                Err(e) => {
                    result = Err(e);
                    break;
                }
                Ok(v) => result = Ok(v),
            }
        }
        if let (Some(v), Some(ix)) = (&var, &index_name) {
            frame.unset(v);
            frame.unset(ix);
        }
        result
    }

    /// The value `bind` gives from its value expressions: none (the variable is unbound),
    /// one, or one multifield of several, multifield values spliced in.
    fn bind_values(&mut self, exprs: &[Expr], frame: &mut Frame) -> Eval<Option<Value>> {
        let mut values = self.eval_args(exprs, frame)?;
        Ok(match values.len() {
            0 => None,
            1 => values.pop(),
            _ => {
                let mut fields = Vec::with_capacity(values.len());
                for v in values {
                    match v {
                        Value::Multifield(m) => fields.extend(m.as_slice().iter().cloned()),
                        other => fields.push(other),
                    }
                }
                Some(Value::Multifield(Multifield::new(fields)))
            }
        })
    }

    fn bind(&mut self, form: &Bind, frame: &mut Frame) -> Eval {
        let value = match &form.values[..] {
            // The usual one value, not spliced: no vector to collect it in.
            [one] if !matches!(&one.kind, ExprKind::Call(c) if c.is_expansion()) => {
                Some(self.eval(one, frame)?)
            }
            values => self.bind_values(values, frame)?,
        };
        match &form.target {
            BindTarget::Local(name) => match value {
                Some(v) => {
                    frame.set(&name.text, v.clone());
                    Ok(v)
                }
                None => {
                    frame.unset(&name.text);
                    Ok(Value::boolean(false))
                }
            },
            BindTarget::Global(name) => {
                let v = match value {
                    Some(v) => v,
                    None => match self
                        .global_key(&name.text)
                        .and_then(|k| self.globals.get(&k))
                    {
                        Some(g) => {
                            let initial = g.initial.clone();
                            self.eval(&initial, &mut Frame::new())?
                        }
                        None => Value::boolean(false),
                    },
                };
                if !self.set_global(&name.text, v.clone()) {
                    return Err(self.error(
                        ErrorId::new("GLOBLDEF", 1),
                        format!("Global variable ?*{}* is unbound.", name.text),
                    ));
                }
                Ok(v)
            }
        }
    }

    /// Sets a defined global; false if there is none of that name.
    pub fn set_global(&mut self, name: &str, value: Value) -> bool {
        match self
            .global_position(name)
            .and_then(|p| self.globals.at_mut(p))
        {
            Some(g) => {
                g.value = value;
                true
            }
            None => false,
        }
    }
}

/// Where [`Environment::eval_args_into`] puts the values it evaluates.
trait ValueSink {
    fn push(&mut self, value: Value);
    fn push_all(&mut self, values: &[Value]);
}

impl ValueSink for Vec<Value> {
    #[inline]
    fn push(&mut self, value: Value) {
        Vec::push(self, value)
    }
    fn push_all(&mut self, values: &[Value]) {
        self.extend_from_slice(values)
    }
}

impl ValueSink for ArgValues {
    #[inline]
    fn push(&mut self, value: Value) {
        smallvec::SmallVec::push(self, value)
    }
    fn push_all(&mut self, values: &[Value]) {
        self.extend(values.iter().cloned())
    }
}

/// CLIPS's `[ARGACCES1]` wording for `count` arguments: "expected exactly 2 arguments",
/// "expected at least 1 argument", "expected no more than 3 arguments".
fn bare_name_of(key: &str) -> &str {
    crate::modules::bare_name(key)
}

/// Argument expressions standing for `values`: variables of `frame` that no source can
/// name (`(arg0)`, ...), for a lazily evaluated builtin called with values.
fn values_as_args(values: Vec<Value>, frame: &mut Frame, span: clipsx_lang::Span) -> Vec<Expr> {
    values
        .into_iter()
        .enumerate()
        .map(|(i, v)| {
            let name = format!("(arg{i})");
            frame.set(&name, v);
            Expr {
                kind: ExprKind::Variable(name),
                span,
            }
        })
        .collect()
}

fn arity_phrase(arity: clipsx_lang::Arity, count: usize) -> String {
    let n = |n: usize| {
        if n == 1 {
            "1 argument".to_string()
        } else {
            format!("{n} arguments")
        }
    };
    match arity.max {
        Some(max) if max == arity.min => format!("expected exactly {}", n(max)),
        Some(max) if count > max => format!("expected no more than {}", n(max)),
        _ => format!("expected at least {}", n(arity.min)),
    }
}

pub fn literal_value(lit: &Literal) -> Value {
    match lit {
        Literal::Symbol(s) => Value::Symbol(s.clone()),
        Literal::String(s) => Value::String(s.clone()),
        Literal::Integer(i) => Value::Integer(*i),
        Literal::Float(f) => Value::Float(*f),
        Literal::InstanceName(s) => Value::InstanceName(s.clone()),
    }
}

#[cfg(test)]
mod tests {
    use crate::router::SharedCapture;
    use crate::Environment;
    use clipsx_lang::ast::{Expr, ExprKind, Literal};

    #[test]
    fn the_step_limit_stops_a_runaway_loop_and_the_environment_stays_usable() {
        let mut env = Environment::new_raw();
        let out = SharedCapture::default();
        env.set_output(Box::new(out.clone()));
        env.set_step_limit(Some(1000));
        let forever = crate::interrupt::tests::forever();
        assert!(env.eval(&forever, &mut super::Frame::new()).is_err());
        assert!(out.take().contains("[CLIPSX4]"));
        env.set_step_limit(None);
        let one = Expr {
            kind: ExprKind::Literal(Literal::Integer(1)),
            span: Default::default(),
        };
        assert_eq!(
            env.eval(&one, &mut super::Frame::new()),
            Ok(crate::Value::Integer(1))
        );
    }
}
