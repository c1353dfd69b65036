//! The environment: one independent CLIPS world (its constructs, globals, functions and
//! router). Several can live in one process; nothing is global.

use crate::facts::{FactStore, Templates};
use crate::function::{Args, Registry};
use crate::global_hints::GlobalHints;
use crate::modules::Portable;
use crate::procedure::Procedure;
use crate::router::{Output, Router, StdStreams};
use crate::value::Value;
use clipsx_lang::ast::{Deffacts, Defrule, Expr};
use clipsx_lang::diagnostic::{render_clips, ClipsLocation, Diagnostic, ErrorId};
use clipsx_lang::parser::{SlotShape, TemplateShape};
use clipsx_lang::{Arity, ParseEnv, SourceFile, Span};
use rustc_hash::FxHashMap as HashMap;
use std::borrow::Cow;
use std::sync::Arc;

/// A defined global variable.
pub struct Global {
    pub name: String,
    pub value: Value,
    /// The expression that gives its value at `(reset)`.
    pub initial: Expr,
    pub pretty: String,
}

/// A construct kept by name, in definition order.
pub struct Named<T> {
    pub name: String,
    pub def: Arc<T>,
    pub pretty: String,
}

/// Items by name, in definition order: the shape of every construct table.
pub struct ByName<T> {
    items: Vec<T>,
    index: HashMap<String, usize>,
    /// How many items have each name without its `MOD::` part: lets a caller rule a name out
    /// in every module with one lookup.
    bare: HashMap<String, usize>,
    /// Grows whenever a name comes or goes (not when an item is replaced in place): what
    /// a remembered index is valid for.
    generation: u64,
}

impl<T> Default for ByName<T> {
    fn default() -> Self {
        ByName {
            items: Vec::new(),
            index: HashMap::default(),
            bare: HashMap::default(),
            generation: 0,
        }
    }
}

impl<T> ByName<T> {
    /// Adds `item` as `name`, replacing an item of the same name in place.
    fn put(&mut self, name: &str, item: T) {
        match self.index.get(name) {
            Some(&i) => self.items[i] = item,
            None => {
                self.generation += 1;
                self.index.insert(name.to_string(), self.items.len());
                *self
                    .bare
                    .entry(crate::modules::bare_name(name).to_string())
                    .or_insert(0) += 1;
                self.items.push(item);
            }
        }
    }

    pub fn get(&self, name: &str) -> Option<&T> {
        self.index.get(name).map(|&i| &self.items[i])
    }

    pub fn get_mut(&mut self, name: &str) -> Option<&mut T> {
        self.index.get(name).map(|&i| &mut self.items[i])
    }

    /// Where `name` stands in definition order (valid until [`ByName::generation`] grows).
    pub fn position(&self, name: &str) -> Option<usize> {
        self.index.get(name).copied()
    }

    /// The item at a [`ByName::position`].
    pub fn at(&self, position: usize) -> Option<&T> {
        self.items.get(position)
    }

    pub(crate) fn at_mut(&mut self, position: usize) -> Option<&mut T> {
        self.items.get_mut(position)
    }

    /// A count that grows whenever an item is added or removed.
    pub fn generation(&self) -> u64 {
        self.generation
    }

    pub fn iter(&self) -> impl Iterator<Item = &T> {
        self.items.iter()
    }

    pub fn len(&self) -> usize {
        self.items.len()
    }

    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    /// Whether an item of any module is called `name` (unqualified).
    pub fn has_bare_name(&self, name: &str) -> bool {
        self.bare.contains_key(crate::modules::bare_name(name))
    }

    /// Removes the item called `name`, keeping the others in order; false if there is none.
    pub fn remove(&mut self, name: &str) -> bool {
        let Some(i) = self.index.remove(name) else {
            return false;
        };
        self.generation += 1;
        self.items.remove(i);
        let bare = crate::modules::bare_name(name);
        if let Some(n) = self.bare.get_mut(bare) {
            *n -= 1;
            if *n == 0 {
                self.bare.remove(bare);
            }
        }
        for j in self.index.values_mut() {
            if *j > i {
                *j -= 1;
            }
        }
        true
    }

    pub fn clear(&mut self) {
        self.generation += 1;
        self.items.clear();
        self.index.clear();
        self.bare.clear();
    }

    /// Gives back the room kept beyond what the table holds (`release-mem`).
    pub(crate) fn shrink_to_fit(&mut self) {
        self.items.shrink_to_fit();
        self.index.shrink_to_fit();
        self.bare.shrink_to_fit();
    }
}

/// Constructs of one kind, by name, in definition order.
pub type Table<T> = ByName<Named<T>>;

impl<T> ByName<Named<T>> {
    /// Adds `def`, replacing a construct of the same name in place.
    pub fn define(&mut self, name: &str, def: T, pretty: String) {
        let named = Named {
            name: name.to_string(),
            def: Arc::new(def),
            pretty,
        };
        self.put(name, named);
    }
}

/// The defined globals, by name, in definition order.
pub type Globals = ByName<Global>;

impl ByName<Global> {
    /// Defines (or redefines in place) a global.
    pub fn define(&mut self, global: Global) {
        let name = global.name.clone();
        self.put(&name, global);
    }
}

/// A procedure running, for the message about an unbound variable in it (CLIPS's
/// `[PRCCODE5]` names it) and for refusing to remove a deffunction while it runs. Made on
/// every call, so it holds what the text is made of, not the text.
#[derive(Clone)]
pub(crate) enum Running {
    /// A rule's actions (the message names nothing).
    Actions,
    Deffunction(Arc<crate::procedure::Procedure>),
    /// A generic function's method, with the message's text.
    Method(String),
}

impl Running {
    /// Whether this is a call of the deffunction called `bare` (its name without module).
    pub(crate) fn is_deffunction(&self, bare: &str) -> bool {
        matches!(self, Running::Deffunction(d) if d.name.name == bare)
    }
}

impl std::fmt::Display for Running {
    /// The end of the `[PRCCODE5]` message: ` in deffunction 'f'`, nothing for actions.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Running::Actions => Ok(()),
            Running::Deffunction(d) => write!(f, " in deffunction '{}'", d.name.name),
            Running::Method(text) => f.write_str(text),
        }
    }
}

/// Which traces `(watch ...)` has turned on.
#[derive(Clone, Copy, Debug, Default)]
pub struct Watch {
    pub facts: bool,
    pub rules: bool,
    pub activations: bool,
    pub globals: bool,
    pub deffunctions: bool,
    pub compilations: bool,
    pub statistics: bool,
    pub focus: bool,
    pub generic_functions: bool,
    pub methods: bool,
}

/// What is being loaded, so that messages can name the file (as CLIPS does during `load`).
pub(crate) struct Loading {
    pub file: Arc<SourceFile>,
    /// Where the construct being processed ends, for CLIPS's "Line N".
    pub at: Span,
    /// `load`, not `load*`: a progress mark per construct (or, with compilations watched,
    /// what [`Environment::announce_compilation`] prints).
    pub progress: bool,
}

pub struct Environment {
    pub(crate) router: Router,
    pub(crate) functions: Registry,
    pub(crate) deffunctions: Table<Procedure>,
    /// Validates what calls remember of the deffunction their name means.
    pub(crate) calls: crate::procedure::CallCache,
    pub(crate) templates: Templates,
    pub(crate) facts: FactStore,
    pub(crate) matcher: crate::rete::Matcher,
    pub(crate) tms: crate::tms::Tms,
    /// Set by `(halt)`: the running `run` stops after the current rule.
    pub(crate) halted: bool,
    /// When salience expressions are evaluated (`set-salience-evaluation`).
    pub salience_evaluation: crate::agenda::SalienceEvaluation,
    /// The C `rand()` stream `(random)`, `(seed)` and the random strategy share.
    pub rand: crate::random::CRand,
    /// The number the next `(gensym)` symbol gets (`setgen` sets it).
    pub gensym_next: i64,
    pub(crate) watch: Watch,
    pub(crate) rules: Table<Defrule>,
    pub(crate) deffacts: Table<Deffacts>,
    pub(crate) globals: Globals,
    pub(crate) global_hints: GlobalHints,
    /// Generic functions (their `defgeneric` text) and, by the same key, their methods.
    pub(crate) generics: Table<clipsx_lang::ast::Defgeneric>,
    pub(crate) methods: HashMap<String, crate::generic::Methods>,
    /// The generic function methods being executed, innermost last.
    pub(crate) generic_calls: Vec<crate::generic::GenericCall>,
    /// A method query failed during the method search under way (see `generic.rs`).
    pub(crate) query_failed: bool,
    /// CLIPS's evaluation depth, as watch traces show it (`ED:n`): one per deffunction call,
    /// generic function dispatch and rule firing under way.
    pub(crate) eval_depth: usize,
    /// Calls and special forms being evaluated, one inside the other (the Rust nesting the
    /// evaluator counts to know when to look at the stack; see `eval`).
    pub(crate) nesting: u32,
    /// What CLIPS's `[PRCCODE5]` names for an unbound variable in the procedure running
    /// (` in deffunction 'f'`, empty in a rule's actions); at the top level it is
    /// `[EVALUATN1]` instead.
    pub(crate) unbound_context: Vec<Running>,
    /// The deffunctions `watch deffunctions` traces (their keys).
    pub(crate) traced_deffunctions: std::collections::HashSet<String>,
    /// The expression being evaluated is a whole command (`eval_command`).
    pub(crate) command_atom: bool,
    /// The files `batch` is running, innermost last (standard input reads from them).
    pub(crate) batch_input: Vec<crate::files::BatchInput>,
    /// A `(reset)` is under way.
    pub(crate) resetting: bool,
    /// The defmodules, the current module and the focus stack.
    pub(crate) modules: crate::modules::Modules,
    pub(crate) loading: Vec<Loading>,
    /// The sources `load`/`load*` (or a host's `load_source`) read at the top level, in
    /// order, since the last `(clear)`: what [`Environment::loaded_sources`] gives a host
    /// that makes more engines of the same program (RL training from the console).
    pub(crate) loaded_sources: Vec<Arc<SourceFile>>,
    /// How many `batch` files are being read, and the files a `(batch ...)` command asked
    /// for while one was: as in CLIPS, they are read after the command that asked.
    pub(crate) batch_depth: usize,
    pub(crate) pending_batches: Vec<Arc<SourceFile>>,
    pub(crate) call_depth: usize,
    pub(crate) exit_code: Option<i32>,
    /// Evaluation steps taken so far, and the most a host allows (`None`: no limit).
    pub(crate) steps: u64,
    pub(crate) step_limit: Option<u64>,
    /// The host's limits on facts, firings and call depth (`limits.rs`).
    pub(crate) limits: crate::limits::Limits,
    /// The `set-fact-duplication`-style switches.
    pub settings: crate::settings::Settings,
    /// Set from another thread to stop `run` and evaluation (`interrupt.rs`).
    pub(crate) interrupt: crate::interrupt::InterruptHandle,
    /// State that a host crate keeps per environment (e.g. the RL selector), by type.
    pub(crate) extensions: Extensions,
    /// How many times `(reset)` ran: a host's per-episode state is stale when it changes.
    pub(crate) resets: u64,
    /// The step at which the evaluator first saw the standing interrupt request.
    pub(crate) interrupt_noticed_at: Option<u64>,
    /// True while `run` evaluates a rule's actions.
    pub(crate) in_actions: bool,
    /// Variables bound by `bind` at the console's prompt (and under `-f`): they last from
    /// one command to the next, as in CLIPS's console.
    pub(crate) console_frame: crate::Frame,
    /// The value a builtin chose for its own failure ([`Environment::fail_with`]), until its
    /// call returns.
    pub(crate) raised_value: Option<Value>,
    /// Spare vectors for builtin calls' arguments.
    pub(crate) arg_vecs: crate::arg_vecs::ArgVecs,
    /// The running fact-set queries, innermost last: their `?member:slot` references.
    pub(crate) query_scopes: Vec<crate::query::MemberSlots>,
    /// How many fact-set queries are running (their facts are in use: `(clear)` refuses).
    pub(crate) queries_running: u32,
    /// The value of the builtin call that failed last: what the console prints after the
    /// error.
    pub(crate) error_value: Option<Value>,
    /// Set by an error that CLIPS follows with the WARNING form of `[PRCCODE4]` (a fact
    /// asserted despite a failing field, a dynamic constraint violation): whether that
    /// message has an empty line before it. Cleared by each command and rule firing.
    pub(crate) halt_warning: Option<bool>,
    /// See [`Environment::argument_unbound`].
    pub(crate) argument_unbound: bool,
    /// The diagnostics reported, when a host records them (`reported.rs`).
    pub(crate) reported: crate::reported::ReportLog,
}

/// A map from a type to one value of it: per-environment state of crates built on the
/// runtime (they cannot add fields to [`Environment`]).
#[derive(Default)]
pub struct Extensions(rustc_hash::FxHashMap<std::any::TypeId, Box<dyn std::any::Any + Send>>);

impl Environment {
    /// An environment with no functions at all, writing to the process's streams. Install a
    /// function library (the `clipsx-stdlib` crate) before use.
    pub fn new_raw() -> Environment {
        Environment {
            router: Router::new(Box::new(StdStreams)),
            functions: Registry::default(),
            deffunctions: Table::default(),
            calls: Default::default(),
            templates: Templates::default(),
            facts: FactStore::new(),
            matcher: crate::rete::Matcher::default(),
            tms: crate::tms::Tms::default(),
            halted: false,
            salience_evaluation: Default::default(),
            rand: crate::random::CRand::default(),
            gensym_next: 1,
            watch: Watch::default(),
            rules: Table::default(),
            deffacts: Table::default(),
            globals: Globals::default(),
            global_hints: GlobalHints::default(),
            generics: Table::default(),
            methods: HashMap::default(),
            generic_calls: Vec::new(),
            query_failed: false,
            eval_depth: 0,
            nesting: 0,
            unbound_context: Vec::new(),
            resetting: false,
            batch_input: Vec::new(),
            command_atom: false,
            traced_deffunctions: Default::default(),
            modules: crate::modules::Modules::default(),
            loading: Vec::new(),
            loaded_sources: Vec::new(),
            batch_depth: 0,
            pending_batches: Vec::new(),
            call_depth: 0,
            exit_code: None,
            steps: 0,
            step_limit: None,
            limits: Default::default(),
            settings: Default::default(),
            interrupt: Default::default(),
            extensions: Extensions::default(),
            resets: 0,
            interrupt_noticed_at: None,
            in_actions: false,
            console_frame: Default::default(),
            raised_value: None,
            arg_vecs: Default::default(),
            query_scopes: Vec::new(),
            queries_running: 0,
            error_value: None,
            halt_warning: None,
            argument_unbound: false,
            reported: Default::default(),
        }
    }

    /// A new environment with this one's function library (builtins and host functions,
    /// not its constructs), its settings, conflict-resolution strategy and salience
    /// evaluation, writing to the process's streams: what a host loads the same program
    /// into to run it on another thread.
    pub fn sibling(&self) -> Environment {
        self.sibling_maker()()
    }

    /// What makes [`Environment::sibling`]s, on any thread.
    pub fn sibling_maker(&self) -> impl Fn() -> Environment + Send + Sync + 'static {
        let functions = self.functions.duplicate();
        let settings = self.settings;
        let salience_evaluation = self.salience_evaluation;
        let strategy = self.matcher.agenda.strategy();
        move || {
            let mut env = Environment::new_raw();
            env.functions = functions.duplicate();
            env.settings = settings;
            env.salience_evaluation = salience_evaluation;
            env.set_strategy(strategy);
            env
        }
    }

    /// The sources loaded at the top level (by `load`, `load*`, `-l` or a host's
    /// [`Environment::load_source`]; not those a loading file requires or loads itself), in
    /// order, since the last `(clear)`. Loading them into a [`Environment::sibling`] gives
    /// the same constructs, unless some were typed as commands or came from a `batch` file.
    pub fn loaded_sources(&self) -> &[Arc<SourceFile>] {
        &self.loaded_sources
    }

    /// This environment's value of type `T`, made with `T::default()` on first use.
    pub fn extension_mut<T: std::any::Any + Send + Default>(&mut self) -> &mut T {
        self.extensions
            .0
            .entry(std::any::TypeId::of::<T>())
            .or_insert_with(|| Box::new(T::default()))
            .downcast_mut::<T>()
            .expect("the map holds a T under T's TypeId")
    }

    /// Removes this environment's `T` (to use it while borrowing the environment); put it
    /// back with [`Environment::put_extension`].
    pub fn take_extension<T: std::any::Any + Send>(&mut self) -> Option<Box<T>> {
        let b = self.extensions.0.remove(&std::any::TypeId::of::<T>())?;
        b.downcast::<T>().ok()
    }

    pub fn put_extension<T: std::any::Any + Send>(&mut self, value: Box<T>) {
        self.extensions.0.insert(std::any::TypeId::of::<T>(), value);
    }

    /// How many times `(reset)` has run in this environment.
    pub fn reset_count(&self) -> u64 {
        self.resets
    }

    /// Registers a Rust closure as the CLIPS function `name`. Calls are checked against
    /// `arity` while reading and `arg_types` when evaluated, with CLIPS's messages.
    pub fn add_function(
        &mut self,
        name: &'static str,
        arity: Arity,
        arg_types: crate::function::ArgTypes,
        f: impl Fn(&mut Environment, &Args) -> crate::eval::Eval + Send + Sync + 'static,
    ) {
        self.functions.register(crate::function::Builtin {
            name,
            arity,
            arg_types,
            implementation: crate::function::Implementation::Host(std::sync::Arc::new(f)),
            doc: "",
            on_error: Default::default(),
            returns: crate::function::Types::ANY,
        });
    }

    /// Loads constructs from a string (`load` semantics, no progress marks); true when all
    /// loaded.
    pub fn load_str(&mut self, text: &str) -> bool {
        self.load_source(Arc::new(SourceFile::new("string", text)), false)
    }

    /// The value of slot `slot` of a fact (`implied` for an ordered fact's fields).
    pub fn fact_slot(&self, fact: crate::facts::FactId, slot: &str) -> Option<Value> {
        let f = self.facts.get(fact)?;
        let t = self.templates.get(f.template);
        t.slot_index(slot).map(|i| f.fields[i].clone())
    }

    /// The relation (template name) of a fact.
    pub fn fact_relation(&self, fact: crate::facts::FactId) -> Option<&str> {
        self.facts
            .get(fact)
            .map(|f| self.templates.get(f.template).name.as_str())
    }

    pub fn functions_mut(&mut self) -> &mut Registry {
        &mut self.functions
    }

    pub fn functions(&self) -> &Registry {
        &self.functions
    }

    pub fn set_output(&mut self, output: Box<dyn Output>) {
        self.router.set_output(output);
    }

    /// Writes `text` to the logical name `name` (`t`, `stdout`, `stderr`, ...).
    pub fn write(&mut self, name: &str, text: &str) {
        self.router.write(name, text);
    }

    pub fn flush(&mut self) {
        self.router.flush();
    }

    /// Limits the evaluation steps (expressions evaluated) from now on: past the limit,
    /// evaluation stops with an error, so a runaway loop cannot hang the host. `None` lifts
    /// the limit.
    pub fn set_step_limit(&mut self, limit: Option<u64>) {
        self.steps = 0;
        self.step_limit = limit;
    }

    /// Set by `(exit)`; the console stops reading commands.
    pub fn exit_code(&self) -> Option<i32> {
        self.exit_code
    }

    pub fn request_exit(&mut self, code: i32) {
        self.exit_code = Some(code);
    }

    pub fn current_module_name(&self) -> &str {
        self.modules.current_name()
    }

    pub fn global(&self, name: &str) -> Option<&Value> {
        let key = self.global_filing(name)?;
        self.globals.get(&key).map(|g| &g.value)
    }

    /// Where the global written `name` is in the table, `name` being the text of an
    /// expression that lives on (its address files a hint: see [`GlobalHints`]).
    pub(crate) fn global_position(&mut self, name: &str) -> Option<usize> {
        let only_main = self.modules.only_main();
        if only_main {
            if let Some(p) = self.global_hints.get(name) {
                if self.globals.at(p).is_some_and(|g| g.name == name) {
                    return Some(p);
                }
            }
        }
        let key = self.global_filing(name)?;
        let position = self.globals.position(&key)?;
        if only_main {
            self.global_hints.set(name, position);
        }
        Some(position)
    }

    /// The key the global written `name` would be filed under, for a lookup that follows.
    /// With MAIN alone every global is filed under its bare name, so no module resolution
    /// runs (a read or write of a global is then one lookup).
    pub(crate) fn global_filing<'n>(&self, name: &'n str) -> Option<Cow<'n, str>> {
        match self.modules.only_main() {
            true => (!crate::modules::is_qualified(name)).then_some(Cow::Borrowed(name)),
            false => self.global_key(name),
        }
    }

    pub fn templates(&self) -> &Templates {
        &self.templates
    }

    pub fn facts(&self) -> &FactStore {
        &self.facts
    }

    pub fn watch_mut(&mut self) -> &mut Watch {
        &mut self.watch
    }

    pub fn rules(&self) -> &Table<Defrule> {
        &self.rules
    }

    pub fn deffacts(&self) -> &Table<Deffacts> {
        &self.deffacts
    }

    pub fn deffunctions(&self) -> &Table<Procedure> {
        &self.deffunctions
    }

    pub fn globals(&self) -> &Globals {
        &self.globals
    }

    pub fn modules(&self) -> &crate::modules::Modules {
        &self.modules
    }

    /// The key of the template a relation name written in the current module means: the
    /// visible deftemplate (own or imported), else the current module's own (implied) one.
    pub fn template_key(&self, written: &str) -> String {
        self.template_key_of(written).into_owned()
    }

    /// [`Environment::template_key`], borrowing `written` when it is the key (a relation
    /// of MAIN, as every fact a rule asserts there names): no allocation per fact.
    pub fn template_key_of<'n>(&self, written: &'n str) -> Cow<'n, str> {
        let exists = |k: &str| self.templates.lookup(k).is_some();
        if let Some(key) = self
            .modules
            .resolve(Portable::Deftemplate, written, &exists)
        {
            return key;
        }
        match self.modules.split(written) {
            Some((module, name)) => self.modules.key(module, name),
            None => Cow::Borrowed(written),
        }
    }

    /// The template a relation name written in the current module means, if it exists.
    pub fn find_template(&self, written: &str) -> Option<crate::facts::TemplateId> {
        self.templates.lookup(&self.template_key_of(written))
    }

    /// The key of the deffunction a name written in the current module means: its own or an
    /// imported one (what the reader accepts).
    pub fn visible_deffunction<'n>(&self, written: &'n str) -> Option<Cow<'n, str>> {
        let exists = |k: &str| self.deffunctions.get(k).is_some();
        self.modules
            .resolve(Portable::Deffunction, written, &exists)
    }

    /// The key of the deffunction a call runs: as [`Environment::visible_deffunction`], or
    /// any module's of that name, since a deffunction's body runs in its caller's module.
    pub fn deffunction_key<'n>(&self, written: &'n str) -> Option<Cow<'n, str>> {
        let exists = |k: &str| self.deffunctions.get(k).is_some();
        self.modules
            .resolve_anywhere(Portable::Deffunction, written, &exists)
    }

    /// The key of the generic function a name written in the current module means: its own
    /// or an imported one (what the reader and the generic commands accept).
    pub fn visible_generic<'n>(&self, written: &'n str) -> Option<Cow<'n, str>> {
        let exists = |k: &str| self.generics.get(k).is_some();
        self.modules.resolve(Portable::Defgeneric, written, &exists)
    }

    /// The generic function a call of `written` runs: a visible one; failing that, when no
    /// builtin has the name, any module's (a method body runs in its caller's module).
    pub fn generic_to_call(&self, written: &str) -> Option<String> {
        if let Some(key) = self.visible_generic(written) {
            return Some(key.into_owned());
        }
        if self.functions.lookup(written).is_some() {
            return None;
        }
        self.generic_key(written).map(Cow::into_owned)
    }

    /// The key of the generic function a name written in the current module calls.
    pub fn generic_key<'n>(&self, written: &'n str) -> Option<Cow<'n, str>> {
        let exists = |k: &str| self.generics.get(k).is_some();
        self.modules
            .resolve_anywhere(Portable::Defgeneric, written, &exists)
    }

    /// The key of the defglobal `?*name*` written in the current module means.
    /// (CLIPS has no `?*MOD::name*` form.)
    pub fn global_key<'n>(&self, written: &'n str) -> Option<Cow<'n, str>> {
        if crate::modules::is_qualified(written) {
            return None;
        }
        let exists = |k: &str| self.globals.get(k).is_some();
        self.modules
            .resolve_anywhere(Portable::Defglobal, written, &exists)
    }

    /// The key a construct defined now under `name` (maybe `MOD::name`) is filed under; a
    /// qualified name makes its module current.
    pub(crate) fn defining_key(&mut self, name: &clipsx_lang::ast::QualifiedName) -> String {
        if let Some(m) = name.module.as_ref().and_then(|m| self.modules.id(m)) {
            self.modules.current = m;
        }
        self.modules
            .key(self.modules.current, &name.name)
            .into_owned()
    }

    /// The implied template of the ordered relation `written` (in the current module,
    /// unless a template of that name is visible), made as soon as it is read.
    pub(crate) fn imply_relation(&mut self, written: &str) {
        if self.find_template(written).is_none() && !written.starts_with('?') {
            let key = self.template_key(written);
            self.implied_template(&key);
        }
    }

    /// The implied template filed under `key`, created on first use.
    pub(crate) fn implied_template(&mut self, key: &str) -> crate::facts::TemplateId {
        let module = self.modules.module_of_key(key);
        self.templates.implied(key, module)
    }

    pub fn generics(&self) -> &Table<clipsx_lang::ast::Defgeneric> {
        &self.generics
    }

    /// Prints a diagnostic as CLIPS does, naming the file when one is being loaded.
    pub fn report(&mut self, diag: &Diagnostic) {
        self.report_placed(diag, true);
    }

    /// [`Environment::report`]; `positioned`: the diagnostic's span is a real place.
    fn report_placed(&mut self, diag: &Diagnostic, positioned: bool) {
        self.log_report(diag, positioned);
        let text = match self.loading.last() {
            Some(l) => render_clips(diag, ClipsLocation::Loading(&l.file)),
            None => render_clips(diag, ClipsLocation::Command),
        };
        let name = if diag.is_error() { "stderr" } else { "stdwrn" };
        self.router.write(name, &text);
    }

    /// Reports a run-time error (the id, its message, no echo) and returns the unwind that
    /// stops evaluation.
    pub fn error(&mut self, id: ErrorId, message: impl Into<String>) -> crate::eval::Unwind {
        let span = self.loading.last().map_or(Span::default(), |l| l.at);
        let diag = Diagnostic::error(Some(id), message, span).without_newline();
        let positioned = !self.loading.is_empty();
        self.report_placed(&diag, positioned);
        crate::eval::Unwind::Error
    }

    /// True while a rule's actions, a deffunction, a method or a fact-set query run:
    /// constructs are in use then, and `(clear)` refuses.
    pub fn constructs_in_use(&self) -> bool {
        self.in_actions || self.call_depth > 0 || self.queries_running > 0
    }

    /// Whether the builtin running was given an unbound variable (reported already; FALSE
    /// stands in its place).
    pub fn argument_unbound(&self) -> bool {
        self.argument_unbound
    }

    /// Makes the `[PRCCODE4]` that follows the error under way CLIPS's WARNING form (with an
    /// empty line before it when `newline_before`).
    pub fn halt_with_warning(&mut self, newline_before: bool) {
        self.halt_warning = Some(newline_before);
    }

    /// `[PRCCODE4]`: the actions of `what` were halted by an error.
    pub(crate) fn execution_halted(&mut self, what: &str) {
        let id = Some(ErrorId::new("PRCCODE", 4));
        let message = format!("Execution halted during the actions of {what}.");
        let span = self.loading.last().map_or(Span::default(), |l| l.at);
        let diag = match self.halt_warning {
            Some(newline_before) => {
                let diag = Diagnostic::warning(id, message, span);
                match newline_before {
                    true => diag,
                    false => diag.without_newline(),
                }
            }
            None => Diagnostic::error(id, message, span).without_newline(),
        };
        self.report(&diag);
    }

    /// `[ARGACCES2]`: argument `index` (0-based) of the call is not of an accepted type.
    pub fn type_error(&mut self, args: &Args, index: usize, expected: &str) -> crate::eval::Unwind {
        let message = format!(
            "Function '{}' expected argument #{} to be of type {}.",
            args.function,
            index + 1,
            expected
        );
        self.error(ErrorId::new("ARGACCES", 2), message)
    }

    /// What the reader may ask about this environment.
    pub fn parse_env(&mut self) -> EnvView<'_> {
        EnvView { env: self }
    }
}

/// The environment as the reader sees it: which functions, modules and templates exist.
pub struct EnvView<'a> {
    env: &'a mut Environment,
}

impl ParseEnv for EnvView<'_> {
    fn current_module(&self) -> &str {
        self.env.current_module_name()
    }

    fn function_arity(&self, name: &str) -> Option<Arity> {
        let deffunction = self.env.visible_deffunction(name);
        if let Some(f) = deffunction.and_then(|k| self.env.deffunctions.get(&k)) {
            let n = f.def.params.len();
            return Some(if f.def.rest.is_some() {
                Arity::at_least(n)
            } else {
                Arity::exactly(n)
            });
        }
        // A generic function (one overloading a builtin too) takes any count: dispatch,
        // not the reader, decides.
        if self.env.visible_generic(name).is_some() {
            return Some(Arity::ANY);
        }
        self.env
            .functions
            .lookup(name)
            .map(|id| self.env.functions.get(id).arity)
    }

    fn ordered_relation_read(&mut self, name: &str) {
        self.env.imply_relation(name);
    }

    fn set_current_module(&mut self, name: &str) {
        if let Some(id) = self.env.modules.id(name) {
            self.env.modules.current = id;
        }
    }

    fn module_exists(&self, name: &str) -> bool {
        self.env.modules.id(name).is_some()
    }

    fn module_defined(&self, name: &str) -> bool {
        self.env.modules.id(name).is_some()
    }

    fn check_constant_arguments(&self, name: &str, args: &[Expr]) -> Option<Diagnostic> {
        if self.env.visible_deffunction(name).is_some() || self.env.visible_generic(name).is_some()
        {
            return None;
        }
        let builtin = self.env.functions.get(self.env.functions.lookup(name)?);
        args.iter().enumerate().find_map(|(i, arg)| {
            let expected = builtin.arg_types.of(i);
            let actual = match &arg.kind {
                clipsx_lang::ast::ExprKind::Literal(lit) => {
                    crate::function::Types::of(&crate::eval::literal_value(lit))
                }
                // A call of a builtin: the types it can return.
                clipsx_lang::ast::ExprKind::Call(call) if call.builtin && !call.expands() => {
                    let id = self.env.functions.lookup(&call.name.text)?;
                    self.env.functions.get(id).returns
                }
                _ => return None,
            };
            (!expected.contains(actual)).then(|| {
                Diagnostic::error(
                    Some(ErrorId::new("ARGACCES", 2)),
                    format!(
                        "Function '{name}' expected argument #{} to be of type {}.",
                        i + 1,
                        expected.describe()
                    ),
                    arg.span,
                )
                .without_newline()
            })
        })
    }

    fn returns_multifield(&self, name: &str) -> bool {
        self.binds_to_builtin(name)
            && self.env.functions.lookup(name).is_some_and(|id| {
                self.env.functions.get(id).returns == crate::function::Types::MULTIFIELD
            })
    }

    fn returns_no_single_field(&self, name: &str) -> bool {
        use crate::function::Types;
        self.binds_to_builtin(name)
            && self.env.functions.lookup(name).is_some_and(|id| {
                let returns = self.env.functions.get(id).returns;
                returns.within(Types::MULTIFIELD.or(Types::VOID))
            })
    }

    fn binds_to_builtin(&self, name: &str) -> bool {
        self.env.functions.lookup(name).is_some()
            && self.env.visible_deffunction(name).is_none()
            && self.env.visible_generic(name).is_none()
    }

    fn sequence_expansion(&self) -> bool {
        self.env.settings.sequence_operator_recognition
    }

    fn check_import_conflict(&self, keyword: &str, name: &str) -> Option<Diagnostic> {
        self.env.import_conflict(keyword, name)
    }

    fn check_procedure_name(&self, keyword: &str, name: &str) -> Option<Diagnostic> {
        self.env.procedure_name_error(keyword, name)
    }

    fn check_method(
        &self,
        name: &str,
        index: Option<i64>,
        params: &[clipsx_lang::ast::MethodParam],
        rest: Option<&clipsx_lang::ast::MethodParam>,
    ) -> Option<Diagnostic> {
        self.env.method_error(name, index, params, rest)
    }

    fn module_exports_constructs(&self, name: &str) -> bool {
        self.env
            .modules
            .id(name)
            .is_some_and(|id| self.env.modules.get(id).exports_something())
    }

    fn template_exists(&self, name: &str) -> bool {
        self.env.find_template(name).is_some()
    }

    fn global_exists(&self, name: &str) -> bool {
        self.env.global_key(name).is_some()
    }

    fn read_default(
        &mut self,
        exprs: &[Expr],
        dynamic: bool,
        multi: bool,
        at: clipsx_lang::Span,
    ) -> Result<(), Diagnostic> {
        self.env.read_default(exprs, dynamic, multi, at)
    }

    fn check_rule_constraints(
        &self,
        lhs: &[clipsx_lang::ast::CondElem],
        actions: &[Expr],
        at: clipsx_lang::Span,
    ) -> Option<Diagnostic> {
        self.env.check_rule_constraints(lhs, actions, at)
    }

    fn check_slot(&mut self, slot: &clipsx_lang::ast::SlotDef) -> Result<(), Diagnostic> {
        self.env.check_slot_default(slot)
    }

    /// Salience expressions are evaluated when read, as CLIPS does.
    fn check_salience(&mut self, salience: &Expr) -> Result<(), Diagnostic> {
        if matches!(salience.kind, clipsx_lang::ast::ExprKind::Literal(_)) {
            return Ok(());
        }
        let value = match self.env.eval(salience, &mut crate::eval::Frame::new()) {
            Ok(v) | Err(crate::eval::Unwind::Return(v)) => v,
            Err(_) => {
                return Err(Diagnostic::error(
                    Some(ErrorId::new("PRNTUTIL", 8)),
                    "This error occurred while evaluating the salience.",
                    salience.span,
                ))
            }
        };
        match value {
            Value::Integer(i) if (-10000..=10000).contains(&i) => Ok(()),
            Value::Integer(_) => Err(Diagnostic::error(
                Some(ErrorId::new("PRNTUTIL", 9)),
                "Salience value out of range -10000 to 10000.",
                salience.span,
            )),
            _ => Err(Diagnostic::error(
                Some(ErrorId::new("PRNTUTIL", 10)),
                "Salience value must be an integer value.",
                salience.span,
            )),
        }
    }

    fn check_fact(&self, fact: &Expr, _context: &str) -> Option<Diagnostic> {
        let clipsx_lang::ast::ExprKind::Call(call) = &fact.kind else {
            return None;
        };
        let template = self
            .env
            .find_template(&call.name.text)
            .map(|id| self.env.templates.get(id))
            .filter(|t| !t.implied)?;
        let given = |name: &str| {
            call.args.iter().any(
                |a| matches!(&a.kind, clipsx_lang::ast::ExprKind::Call(c) if c.name.text == name),
            )
        };
        let missing = template
            .slots
            .iter()
            .find(|s| s.default == crate::facts::SlotDefault::Required && !given(&s.name))?;
        Some(Diagnostic::error(
            Some(ErrorId::new("TMPLTRHS", 1)),
            format!(
                "Slot '{}' requires a value because of its (default ?NONE) attribute.",
                missing.name
            ),
            fact.span,
        ))
    }

    fn check_fact_slot(&self, relation: &str, slot: &Expr) -> Option<Diagnostic> {
        let clipsx_lang::ast::ExprKind::Call(call) = &slot.kind else {
            return None;
        };
        let template = self
            .env
            .find_template(relation)
            .map(|id| self.env.templates.get(id))
            .filter(|t| !t.implied)?;
        let spec = &template.slots[template.slot_index(&call.name.text)?];
        let problem = call.args.iter().find_map(|arg| {
            let clipsx_lang::ast::ExprKind::Literal(lit) = &arg.kind else {
                return None;
            };
            crate::facts::template::violation(&spec.constraints, &crate::eval::literal_value(lit))
        })?;
        Some(Diagnostic::error(
            Some(ErrorId::new("CSTRNCHK", 1)),
            format!(
                "A literal slot value found in the 'assert' command {problem} for slot '{}'.",
                spec.name
            ),
            slot.span,
        ))
    }

    fn template_shape(&self, name: &str) -> TemplateShape {
        match self
            .env
            .find_template(name)
            .map(|id| self.env.templates.get(id))
        {
            Some(t) if !t.implied => TemplateShape::Slots(
                t.slots
                    .iter()
                    .map(|s| SlotShape {
                        name: s.name.clone(),
                        multi: s.multi,
                    })
                    .collect(),
            ),
            _ => TemplateShape::Ordered,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::ByName;

    #[test]
    fn bare_names_count_every_module_and_follow_removal() {
        let mut table: ByName<u32> = ByName::default();
        table.put("f", 1);
        table.put("A::f", 2);
        table.put("A::g", 3);
        table.put("f", 4);
        assert!(table.has_bare_name("f") && table.has_bare_name("B::f"));
        assert!(table.has_bare_name("g") && !table.has_bare_name("h"));
        assert!(table.remove("f"));
        assert!(table.has_bare_name("f"), "A::f is still there");
        assert!(table.remove("A::f"));
        assert!(!table.has_bare_name("f"));
        table.clear();
        assert!(!table.has_bare_name("g"));
    }

    #[test]
    fn top_level_loads_are_recorded_and_a_sibling_has_the_functions_only() {
        use crate::{Environment, Value};
        use clipsx_lang::Arity;
        let mut env = Environment::new_raw();
        env.set_output(Box::new(crate::router::Capture::default()));
        env.functions_mut()
            .strict("answer", Arity::exactly(0), |_, _| Ok(Value::Integer(42)));
        assert!(env.load_str("(deftemplate a (slot x))"));
        assert!(env.load_str("(deffacts f (a (x 1)))"));
        let names: Vec<&str> = env.loaded_sources().iter().map(|s| s.text()).collect();
        assert_eq!(
            names,
            ["(deftemplate a (slot x))", "(deffacts f (a (x 1)))"]
        );
        let mut sib = env.sibling();
        sib.set_output(Box::new(crate::router::Capture::default()));
        assert_eq!(sib.eval_str("(answer)"), Some(Value::Integer(42)));
        assert!(sib.loaded_sources().is_empty() && sib.templates.lookup("a").is_none());
        // Loading the recorded sources into it gives the same facts.
        for s in env.loaded_sources() {
            assert!(sib.load_source(s.clone(), false));
        }
        sib.reset();
        env.reset();
        assert_eq!(sib.facts().len(), env.facts().len());
        env.clear();
        assert!(env.loaded_sources().is_empty());
    }
}
