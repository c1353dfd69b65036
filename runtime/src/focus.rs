//! The focus stack at run time: `focus`, `pop-focus`, `clear-focus-stack`, with the
//! `(watch focus)` trace. The stack itself lives in [`crate::modules::Modules`].

use crate::env::Environment;
use crate::modules::ModuleId;

impl Environment {
    /// `(focus MODULE)`: `module`'s agenda fires next; it becomes the current module.
    pub fn focus(&mut self, module: ModuleId) {
        let Some(previous) = self.modules.push_focus(module) else {
            return;
        };
        if self.watch.focus {
            let name = self.modules.name(module);
            let line = match previous {
                Some(p) => format!("==> Focus {name} from {}\n", self.modules.name(p)),
                None => format!("==> Focus {name}\n"),
            };
            self.write("wtrace", &line);
        }
    }

    /// `(pop-focus)`: removes the focus; returns it.
    pub fn pop_focus(&mut self) -> Option<ModuleId> {
        let popped = self.modules.pop_focus()?;
        if self.watch.focus {
            let name = self.modules.name(popped);
            let line = match self.modules.focus() {
                Some(top) => format!("<== Focus {name} to {}\n", self.modules.name(top)),
                None => format!("<== Focus {name}\n"),
            };
            self.write("wtrace", &line);
        }
        Some(popped)
    }

    /// `(clear-focus-stack)`: pops every module, tracing each.
    pub fn clear_focus_stack(&mut self) {
        if !self.watch.focus {
            self.modules.clear_focus();
            return;
        }
        let current = self.modules.current;
        while self.pop_focus().is_some() {}
        self.modules.current = current;
    }

    /// `(set-current-module NAME)`: where names resolve and constructs are defined.
    pub fn set_current_module(&mut self, module: ModuleId) {
        self.modules.current = module;
    }

    /// What `(reset)` and `(clear)` do to the focus: an empty stack, then MAIN.
    pub(crate) fn restart_focus(&mut self) {
        self.clear_focus_stack();
        self.focus(ModuleId::MAIN);
    }
}
