"""clipsx: a CLIPS 6.4-compatible rules engine (Rust) with reinforcement-learning goal selection.

    import clipsx
    env = clipsx.Environment()
    env.build("(defrule hello (name ?n) => (printout t \"hello \" ?n crlf))")
    env.reset()
    env.assert_string("(name world)")
    env.run()

``clipsx.gym`` holds the gymnasium environments (needs gymnasium), ``clipsx.sb3`` the
stable-baselines3 VecEnv adapter, ``clipsx.interop`` the sb3-contrib policy export.
"""

from ._native import CLIPSError, __version__
from .engine import Environment, Rule, Template
from .values import Fact, InstanceName, Symbol

__all__ = [
    "CLIPSError",
    "Environment",
    "Fact",
    "InstanceName",
    "Rule",
    "Symbol",
    "Template",
    "__version__",
]
