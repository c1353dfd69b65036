"""The Python types of CLIPS values the engine hands out (see the native ``values.rs``).

INTEGER is ``int``, FLOAT ``float``, STRING ``str``, SYMBOL :class:`Symbol` and
INSTANCE-NAME :class:`InstanceName` (both ``str`` subclasses, so they compare equal to
plain strings), a multifield is a ``list``, a fact address a :class:`Fact`. Going the
other way, ``True``/``False``/``None`` become the symbols TRUE, FALSE and nil.
"""


class Symbol(str):
    """A CLIPS SYMBOL (a plain ``str`` is passed to CLIPS as a STRING)."""

    __slots__ = ()

    def __repr__(self):
        return f"Symbol({str.__repr__(self)})"


class InstanceName(str):
    """A CLIPS INSTANCE-NAME, ``[name]``."""

    __slots__ = ()

    def __repr__(self):
        return f"InstanceName({str.__repr__(self)})"


class Fact:
    """A snapshot of one fact: its index, relation and slot values when it was read.

    An ordered fact (``(point 1 2)``) is a sequence of its fields: ``fact[0]``, ``list(fact)``.
    A template fact is a mapping-like object of its slots: ``fact["x"]``, ``dict(fact)``.
    """

    __slots__ = ("index", "template", "implied", "_slots", "exists", "_text")

    def __init__(self, index, template, implied, slots, exists, text):
        self.index = index
        self.template = template
        self.implied = implied
        self._slots = list(slots)
        self.exists = exists
        self._text = text

    @property
    def slots(self):
        """The slot values by name (ordered facts: the fields under the name ``""``)."""
        return dict(self._slots)

    def _fields(self):
        return self._slots[0][1] if self._slots else []

    def __getitem__(self, key):
        if self.implied:
            return self._fields()[key]
        for name, value in self._slots:
            if name == key:
                return value
        raise KeyError(key)

    def __iter__(self):
        if self.implied:
            return iter(self._fields())
        return iter(self._slots)

    def __len__(self):
        return len(self._fields()) if self.implied else len(self._slots)

    def __eq__(self, other):
        return isinstance(other, Fact) and other.index == self.index and other._slots == self._slots

    def __hash__(self):
        return hash(self.index)

    def __str__(self):
        return self._text

    def __repr__(self):
        return f"Fact(f-{self.index} {self._text})" if self.exists else f"Fact(f-{self.index}, retracted)"
