"""``clipsx.Environment``: the engine API, close to clipspy's.

Every engine call runs in Rust with the GIL released; what CLIPS prints goes to Python's
``sys.stdout``/``sys.stderr`` unless :meth:`Environment.set_output` or
:meth:`Environment.capture_output` says otherwise. A failed call raises
:class:`clipsx.CLIPSError` with ``id`` (``"PRNTUTIL2"``), ``file``, ``line``, ``column``.
"""

import os
from typing import Callable, Iterator, List, NamedTuple, Optional

from . import _native
from .values import Fact


class Template(NamedTuple):
    name: str
    slots: List[str]
    pp: str


class Rule(NamedTuple):
    name: str
    pp: str


class Environment:
    """One CLIPS environment (constructs, facts, agenda, globals, router)."""

    def __init__(self, output: Optional[Callable[[str, str], None]] = None):
        self._env = _native.Environment()
        if output is not None:
            self._env.set_output(output)

    # Loading and defining
    def load(self, path) -> None:
        """Loads the constructs of a ``.clp`` file (CLIPS ``load*``)."""
        self._env.load(os.fspath(path))

    def load_string(self, text: str, name: str = "string") -> None:
        """Loads constructs from text, as if it were a file called ``name``."""
        self._env.load_string(text, name)

    def build(self, construct: str) -> None:
        """Defines one construct: ``env.build("(deftemplate point (slot x))")``."""
        self._env.build(construct)

    def eval(self, expression: str):
        """Evaluates a CLIPS expression or command and returns its value."""
        return self._env.eval(expression)

    # Facts and running
    def assert_string(self, fact: str) -> Optional[Fact]:
        """Asserts ``(relation ...)`` written as CLIPS text; returns the new fact."""
        return self._env.assert_string(fact)

    def reset(self) -> None:
        self._env.reset()

    def clear(self) -> None:
        self._env.clear()

    def run(self, limit: Optional[int] = None) -> int:
        """Fires rules (at most ``limit``); returns how many fired."""
        return self._env.run(limit)

    def facts(self) -> Iterator[Fact]:
        """The facts, in index order (snapshots: slot values as they are now)."""
        return iter(self._env.facts())

    def templates(self) -> List[Template]:
        return [Template(n, s, pp) for n, s, pp in self._env.templates()]

    def find_template(self, name: str) -> Template:
        for t in self.templates():
            if t.name == name:
                return t
        raise LookupError(f"there is no deftemplate {name}")

    def rules(self) -> List[Rule]:
        return [Rule(n, pp) for n, pp in self._env.rules()]

    def find_rule(self, name: str) -> Rule:
        for r in self.rules():
            if r.name == name:
                return r
        raise LookupError(f"there is no defrule {name}")

    def get_global(self, name: str):
        """The value of ``?*name*``."""
        return self._env.get_global(name)

    def set_global(self, name: str, value) -> None:
        self._env.set_global(name, value)

    # Python functions and output
    def define_function(self, function: Callable, name: Optional[str] = None) -> None:
        """Makes ``function`` callable from CLIPS as ``(name args...)`` (default: its
        ``__name__``). Define it before loading rules that call it."""
        self._env.define_function(name or function.__name__, function)

    def set_output(self, callback: Optional[Callable[[str, str], None]]) -> None:
        """Routes output to ``callback(logical_name, text)``; None: back to sys.stdout."""
        self._env.set_output(callback)

    def capture_output(self) -> None:
        """Keeps output in a buffer from now on; read it with :meth:`take_output`."""
        self._env.capture_output()

    def take_output(self) -> str:
        """The output captured since the last call."""
        return self._env.take_output()
