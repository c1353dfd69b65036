//! `(watch generic-functions [<generic>...])` and `(watch methods [<generic> [<index>...]])`:
//! which generics and methods are traced. As in CLIPS each generic and method has its own
//! flag; the item without names sets every flag and the default that new ones get.

use crate::env::Environment;
use crate::value::Value;
use std::collections::HashSet;

/// The trace flags of one generic function and its methods.
#[derive(Debug, Default)]
pub struct Traces {
    pub generic: bool,
    pub methods: HashSet<u32>,
}

/// Why a watch argument was refused: the argument's position and what it should be.
pub struct BadWatchArgument {
    pub position: usize,
    pub expected: &'static str,
    /// CLIPS names the function called (`unwatch` too) for the methods item; for construct
    /// names it always says `watch`.
    pub names_caller: bool,
}

impl Environment {
    /// Whether calls of the generic `key` are traced.
    pub(crate) fn generic_traced(&self, key: &str) -> bool {
        self.methods.get(key).is_some_and(|m| m.traces.generic)
    }

    /// Whether the method `index` of the generic `key` is traced.
    pub(crate) fn method_traced(&self, key: &str, index: u32) -> bool {
        self.methods
            .get(key)
            .is_some_and(|m| m.traces.methods.contains(&index))
    }

    /// Every generic (`methods` false) or method (`methods` true) traced or not, and the
    /// default for those defined later: the item without names.
    pub fn watch_all_generics(&mut self, methods: bool, on: bool) {
        if methods {
            self.watch.methods = on;
        } else {
            self.watch.generic_functions = on;
        }
        for m in self.methods.values_mut() {
            if methods {
                m.traces.methods = if on {
                    m.list.iter().map(|x| x.index).collect()
                } else {
                    HashSet::new()
                };
            } else {
                m.traces.generic = on;
            }
        }
    }

    /// The item with names: `args` are what follows the item (positions count from the
    /// item's own, 1). generic-functions takes generic names; methods takes one generic
    /// name and optionally method indices.
    pub fn watch_generics_named(
        &mut self,
        methods: bool,
        on: bool,
        args: &[Value],
    ) -> Result<(), BadWatchArgument> {
        let key_of = |env: &Environment, v: &Value| {
            v.lexeme()
                .and_then(|n| env.visible_generic(n))
                .map(|k| k.into_owned())
        };
        if !methods {
            let mut keys = Vec::new();
            for (i, v) in args.iter().enumerate() {
                let key = key_of(self, v).ok_or(BadWatchArgument {
                    position: i + 2,
                    expected: "defgeneric",
                    names_caller: false,
                })?;
                keys.push(key);
            }
            for key in keys {
                if let Some(m) = self.methods.get_mut(&key) {
                    m.traces.generic = on;
                }
            }
            return Ok(());
        }
        let Some(key) = args.first().and_then(|v| key_of(self, v)) else {
            return Err(BadWatchArgument {
                position: 2,
                expected: "'generic function name'",
                names_caller: true,
            });
        };
        let Some(m) = self.methods.get_mut(&key) else {
            return Ok(());
        };
        let mut indices = Vec::new();
        for (i, v) in args.iter().enumerate().skip(1) {
            match v {
                Value::Integer(n) if m.list.iter().any(|x| i64::from(x.index) == *n) => {
                    indices.push(*n as u32)
                }
                _ => {
                    return Err(BadWatchArgument {
                        position: i + 2,
                        expected: "'method index'",
                        names_caller: true,
                    })
                }
            }
        }
        if args.len() == 1 {
            indices = m.list.iter().map(|x| x.index).collect();
        }
        for i in indices {
            if on {
                m.traces.methods.insert(i);
            } else {
                m.traces.methods.remove(&i);
            }
        }
        Ok(())
    }
}

impl Environment {
    /// `(watch deffunctions)` / `(unwatch deffunctions)`: every deffunction, and the default
    /// for those defined later.
    pub fn watch_all_deffunctions(&mut self, on: bool) {
        self.watch.deffunctions = on;
        self.traced_deffunctions = if on {
            self.deffunctions.iter().map(|d| d.name.clone()).collect()
        } else {
            HashSet::new()
        };
    }

    /// `(watch deffunctions <name>...)`: positions of `args` count from the item's, 1.
    pub fn watch_deffunctions_named(
        &mut self,
        on: bool,
        args: &[Value],
    ) -> Result<(), BadWatchArgument> {
        let mut keys = Vec::new();
        for (i, v) in args.iter().enumerate() {
            let key = v
                .lexeme()
                .and_then(|n| self.visible_deffunction(n))
                .map(|k| k.into_owned())
                .ok_or(BadWatchArgument {
                    position: i + 2,
                    expected: "deffunction",
                    names_caller: false,
                })?;
            keys.push(key);
        }
        for key in keys {
            if on {
                self.traced_deffunctions.insert(key);
            } else {
                self.traced_deffunctions.remove(&key);
            }
        }
        Ok(())
    }

    /// Whether calls of the deffunction `key` are traced.
    pub fn deffunction_traced(&self, key: &str) -> bool {
        self.traced_deffunctions.contains(key)
    }
}
