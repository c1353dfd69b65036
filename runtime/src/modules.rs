//! Modules: the defmodules, which constructs each one can see, the current module and the
//! focus stack.
//!
//! Every construct belongs to one module. It is filed under its *key*: its bare name in MAIN,
//! `MODULE::name` in any other module (names cannot contain `::`, so keys never collide).
//! A bare name written in module M means the construct of that name in M, else the one an
//! `(import ...)` of M brings in from a module that `(export ...)`s it; `MODULE::name` means
//! that module's construct.

use clipsx_lang::ast::{Defmodule, PortItems, PortSpec};
use std::borrow::Cow;
use std::sync::Arc;

/// Index of a module; MAIN is always 0.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub struct ModuleId(pub u16);

impl ModuleId {
    pub const MAIN: ModuleId = ModuleId(0);

    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// The construct kinds a module can export and import.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Portable {
    Deftemplate,
    Defglobal,
    Deffunction,
    Defgeneric,
}

impl Portable {
    pub fn keyword(self) -> &'static str {
        match self {
            Portable::Deftemplate => "deftemplate",
            Portable::Defglobal => "defglobal",
            Portable::Deffunction => "deffunction",
            Portable::Defgeneric => "defgeneric",
        }
    }
}

pub struct Module {
    pub name: String,
    /// The defmodule construct and its pretty form (MAIN has none unless redefined).
    pub def: Option<Arc<Defmodule>>,
    pub pretty: String,
}

impl Module {
    fn ports(&self) -> &[PortSpec] {
        self.def.as_deref().map_or(&[], |d| d.ports.as_slice())
    }

    fn port_covers(port: &PortSpec, kind: Portable, name: &str) -> bool {
        let kind_matches = port
            .construct
            .as_ref()
            .is_none_or(|c| c.text == kind.keyword());
        kind_matches
            && match &port.items {
                PortItems::All => true,
                PortItems::None => false,
                PortItems::Names(names) => names.iter().any(|n| n.text == name),
            }
    }

    /// Whether `(export ...)` makes the construct `name` of kind `kind` visible to importers.
    pub fn exports(&self, kind: Portable, name: &str) -> bool {
        self.ports()
            .iter()
            .filter(|p| p.import_from.is_none())
            .any(|p| Module::port_covers(p, kind, name))
    }

    /// Whether the module exports anything at all (importing from one that does not is an
    /// error).
    pub fn exports_something(&self) -> bool {
        self.ports()
            .iter()
            .any(|p| p.import_from.is_none() && !matches!(p.items, PortItems::None))
    }
}

/// The modules of an environment, the current module and the focus stack.
pub struct Modules {
    list: Vec<Module>,
    pub current: ModuleId,
    /// Bottom first; the last entry is the focus, whose agenda fires.
    focus: Vec<ModuleId>,
    /// Grows whenever a module is defined or the modules are cleared: what a name resolved
    /// through the modules' imports is valid for.
    generation: u64,
}

impl Default for Modules {
    fn default() -> Self {
        Modules {
            list: vec![Module {
                name: "MAIN".to_string(),
                def: None,
                pretty: String::new(),
            }],
            current: ModuleId::MAIN,
            focus: vec![ModuleId::MAIN],
            generation: 0,
        }
    }
}

impl Modules {
    pub fn id(&self, name: &str) -> Option<ModuleId> {
        self.list
            .iter()
            .position(|m| m.name == name)
            .map(|i| ModuleId(i as u16))
    }

    pub fn get(&self, id: ModuleId) -> &Module {
        &self.list[id.index()]
    }

    pub fn name(&self, id: ModuleId) -> &str {
        &self.list[id.index()].name
    }

    /// Whether MAIN is the only module (no defmodule was read): every key is a bare name.
    pub fn only_main(&self) -> bool {
        self.list.len() == 1
    }

    pub fn current_name(&self) -> &str {
        self.name(self.current)
    }

    /// A count that grows whenever a module is defined or the modules are cleared.
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// Every module, in definition order (MAIN first).
    pub fn iter(&self) -> impl Iterator<Item = (ModuleId, &Module)> {
        self.list
            .iter()
            .enumerate()
            .map(|(i, m)| (ModuleId(i as u16), m))
    }

    /// Files a defmodule (or redefines MAIN) and makes it the current module.
    pub fn define(&mut self, def: Defmodule, pretty: String) -> ModuleId {
        let name = def.name.text.clone();
        let module = Module {
            name: name.clone(),
            def: Some(Arc::new(def)),
            pretty,
        };
        self.generation += 1;
        let id = match self.id(&name) {
            Some(id) => {
                self.list[id.index()] = module;
                id
            }
            None => {
                self.list.push(module);
                ModuleId(self.list.len() as u16 - 1)
            }
        };
        self.current = id;
        id
    }

    /// `(clear)`: only MAIN, as at start.
    pub fn clear(&mut self) {
        let generation = self.generation + 1;
        *self = Modules::default();
        self.generation = generation;
    }

    /// The key a construct called `name` in `module` is filed under.
    pub fn key<'n>(&self, module: ModuleId, name: &'n str) -> Cow<'n, str> {
        if module == ModuleId::MAIN {
            Cow::Borrowed(name)
        } else {
            Cow::Owned(format!("{}::{name}", self.name(module)))
        }
    }

    /// The module of the construct filed under `key`.
    pub fn module_of_key(&self, key: &str) -> ModuleId {
        key.split_once("::")
            .and_then(|(m, _)| self.id(m))
            .unwrap_or(ModuleId::MAIN)
    }

    /// The module a written name refers to and its bare name: `A::x` is A's `x`, a bare name
    /// belongs to the current module. `None` when the module does not exist.
    pub fn split<'n>(&self, written: &'n str) -> Option<(ModuleId, &'n str)> {
        match written.split_once("::") {
            Some((module, name)) => Some((self.id(module)?, name)),
            None => Some((self.current, written)),
        }
    }

    /// The key of the construct a name written in the current module's code means: `exists`
    /// tells whether a key is filed. `MOD::name` is MOD's construct if MOD is current or
    /// exports it; a bare name is looked up in the current module, then through its imports.
    pub fn resolve<'n>(
        &self,
        kind: Portable,
        written: &'n str,
        exists: &dyn Fn(&str) -> bool,
    ) -> Option<Cow<'n, str>> {
        if is_qualified(written) {
            let (module, name) = self.split(written)?;
            let key = self.key(module, name);
            let reachable = module == self.current || self.get(module).exports(kind, name);
            return (reachable && exists(&key)).then_some(key);
        }
        let mut visited = Vec::new();
        self.find_from(self.current, kind, written, exists, &mut visited)
    }

    /// As [`Modules::resolve`], falling back to a construct of that name in any module: code
    /// runs with the current module of its caller, so a deffunction or global that its own
    /// module's code names may not be visible from there.
    pub fn resolve_anywhere<'n>(
        &self,
        kind: Portable,
        written: &'n str,
        exists: &dyn Fn(&str) -> bool,
    ) -> Option<Cow<'n, str>> {
        if let Some(key) = self.resolve(kind, written, exists) {
            return Some(key);
        }
        if is_qualified(written) {
            return None;
        }
        self.iter()
            .map(|(id, _)| self.key(id, written))
            .find(|k| exists(k))
    }

    /// The key for a construct in `module` or imported into it.
    fn find_from<'n>(
        &self,
        module: ModuleId,
        kind: Portable,
        name: &'n str,
        exists: &dyn Fn(&str) -> bool,
        visited: &mut Vec<ModuleId>,
    ) -> Option<Cow<'n, str>> {
        if visited.contains(&module) {
            return None;
        }
        let own = self.key(module, name);
        if exists(&own) {
            return Some(own);
        }
        let ports = self.get(module).ports();
        if ports.iter().all(|p| p.import_from.is_none()) {
            // Nothing imported (every program without defmodules): no walk to remember.
            return None;
        }
        visited.push(module);
        for port in ports {
            let Some(from) = &port.import_from else {
                continue;
            };
            let Some(source) = self.id(&from.text) else {
                continue;
            };
            if !Module::port_covers(port, kind, name) || !self.get(source).exports(kind, name) {
                continue;
            }
            if let Some(found) = self.find_from(source, kind, name, exists, visited) {
                return Some(found);
            }
        }
        None
    }

    /// Whether the construct filed under `key` is what its bare name means in the current
    /// module (`(facts)` lists only the facts of visible templates).
    pub fn is_visible(&self, kind: Portable, key: &str, exists: &dyn Fn(&str) -> bool) -> bool {
        let name = bare_name(key);
        let mut visited = Vec::new();
        self.find_from(self.current, kind, name, exists, &mut visited)
            .is_some_and(|k| *k == *key)
    }

    // The focus stack.

    /// The module whose agenda fires next.
    pub fn focus(&self) -> Option<ModuleId> {
        self.focus.last().copied()
    }

    /// Top first, as `get-focus-stack` lists it.
    pub fn focus_stack(&self) -> impl Iterator<Item = ModuleId> + '_ {
        self.focus.iter().rev().copied()
    }

    /// Makes `module` the focus (unless it already is) and the current module. Returns the
    /// previous focus when the stack changed, for the trace.
    pub fn push_focus(&mut self, module: ModuleId) -> Option<Option<ModuleId>> {
        self.current = module;
        let previous = self.focus();
        if previous == Some(module) {
            return None;
        }
        self.focus.push(module);
        Some(previous)
    }

    /// Removes the focus; the module below becomes the focus and the current module.
    pub fn pop_focus(&mut self) -> Option<ModuleId> {
        let popped = self.focus.pop()?;
        if let Some(top) = self.focus() {
            self.current = top;
        }
        Some(popped)
    }

    pub fn clear_focus(&mut self) -> Vec<ModuleId> {
        let mut popped = std::mem::take(&mut self.focus);
        popped.reverse();
        popped
    }
}

/// The name part of a key (`A::x` → `x`).
pub fn bare_name(key: &str) -> &str {
    // Names are looked up on every call: a byte search for ':' rules out most of them
    // before the substring search runs.
    if !is_qualified(key) {
        return key;
    }
    key.rsplit_once("::").map_or(key, |(_, n)| n)
}

/// Whether a written name carries a module (`A::x`).
pub fn is_qualified(name: &str) -> bool {
    name.as_bytes().contains(&b':') && name.contains("::")
}

#[cfg(test)]
mod tests {
    use super::*;
    use clipsx_lang::ast::Name;
    use clipsx_lang::Span;

    fn name(text: &str) -> Name {
        Name {
            text: text.to_string(),
            span: Span::default(),
        }
    }

    fn port(from: Option<&str>, kind: Option<&str>, items: PortItems) -> PortSpec {
        PortSpec {
            import_from: from.map(name),
            construct: kind.map(name),
            items,
            span: Span::default(),
        }
    }

    fn module(modules: &mut Modules, n: &str, ports: Vec<PortSpec>) -> ModuleId {
        modules.define(
            Defmodule {
                name: name(n),
                comment: None,
                ports,
            },
            String::new(),
        )
    }

    #[test]
    fn keys_are_bare_in_main_and_qualified_elsewhere() {
        let mut m = Modules::default();
        let a = module(&mut m, "A", vec![]);
        assert_eq!(m.key(ModuleId::MAIN, "x"), "x");
        assert_eq!(m.key(a, "x"), "A::x");
        assert_eq!(bare_name("A::x"), "x");
        assert_eq!(m.split("A::x"), Some((a, "x")));
        assert_eq!(m.split("NOPE::x"), None);
    }

    #[test]
    fn bare_names_resolve_through_imports_that_the_source_exports() {
        let mut m = Modules::default();
        module(
            &mut m,
            "MAIN",
            vec![port(
                None,
                Some("deftemplate"),
                PortItems::Names(vec![name("t")]),
            )],
        );
        module(&mut m, "A", vec![port(Some("MAIN"), None, PortItems::All)]);
        let filed = ["t", "u", "A::own"];
        let exists = |k: &str| filed.contains(&k);
        assert_eq!(
            m.resolve(Portable::Deftemplate, "t", &exists).as_deref(),
            Some("t")
        );
        // MAIN does not export u, nor any deffunction.
        assert_eq!(m.resolve(Portable::Deftemplate, "u", &exists), None);
        assert_eq!(m.resolve(Portable::Deffunction, "t", &exists), None);
        assert_eq!(
            m.resolve(Portable::Deftemplate, "own", &exists).as_deref(),
            Some("A::own")
        );
        assert!(m.is_visible(Portable::Deftemplate, "t", &exists));
        assert!(!m.is_visible(Portable::Deftemplate, "u", &exists));
    }

    #[test]
    fn focus_changes_the_current_module_except_when_the_stack_empties() {
        let mut m = Modules::default();
        let a = module(&mut m, "A", vec![]);
        m.current = ModuleId::MAIN;
        assert_eq!(m.push_focus(a), Some(Some(ModuleId::MAIN)));
        assert_eq!(m.current, a);
        assert_eq!(m.push_focus(a), None, "already the focus");
        assert_eq!(m.pop_focus(), Some(a));
        assert_eq!(m.current, ModuleId::MAIN);
        m.current = a;
        assert_eq!(m.pop_focus(), Some(ModuleId::MAIN));
        assert_eq!(m.current, a, "an empty stack leaves the current module");
        assert_eq!(m.pop_focus(), None);
    }
}
