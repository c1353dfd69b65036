"""Python functions called from rules, and output routed to Python."""

import threading

import clipsx
import pytest


def test_a_python_function_is_called_with_python_values_and_returns_clips_values(env):
    seen = []

    def describe(*args):
        seen.append(args)
        return [len(args), "n", clipsx.Symbol("s"), 2.5, True, None]

    env.define_function(describe)
    env.build("(defrule r (x ?v) => (assert (result (describe ?v 1.5 \"s\" (create$ a b)))))")
    env.reset()
    env.assert_string("(x 7)")
    env.run()
    assert seen == [(7, 1.5, "s", ["a", "b"])]
    result = [f for f in env.facts() if f.template == "result"][0]
    assert list(result) == [4, "n", "s", 2.5, "TRUE", "nil"]
    assert type(result[1]) is str and type(result[2]) is clipsx.Symbol


def test_a_function_name_can_be_given_and_redefined(env):
    env.define_function(lambda x: x + 1, "inc")
    assert env.eval("(inc 1)") == 2
    env.define_function(lambda x: x + 10, "inc")
    assert env.eval("(inc 1)") == 11
    with pytest.raises(ValueError):
        env.define_function(lambda: 0, "bad name")


def test_an_exception_in_a_python_function_stops_the_run_and_is_raised(env):
    def fail(x):
        raise KeyError(f"no {x}")

    env.define_function(fail)
    env.build("(defrule r (x ?v) => (fail ?v) (assert (after)))")
    env.reset()
    env.assert_string("(x 1)")
    with pytest.raises(KeyError, match="no 1"):
        env.run()
    assert "[CLIPSX40]" in env.take_output()
    assert not any(f.template == "after" for f in env.facts())
    # The environment stays usable.
    assert env.eval("(+ 1 1)") == 2


def test_an_unconvertible_return_value_is_an_error(env):
    env.define_function(lambda: object(), "obj")
    with pytest.raises(TypeError, match="cannot convert"):
        env.eval("(obj)")
    env.define_function(lambda: 2**70, "big")
    with pytest.raises(OverflowError):
        env.eval("(big)")


def test_output_goes_to_a_callback_with_its_logical_name():
    lines = []
    env = clipsx.Environment(output=lambda name, text: lines.append((name, text)))
    env.eval('(printout t "hello" crlf)')
    env.eval('(printout stdout "out")')
    with pytest.raises(clipsx.CLIPSError):
        env.eval("(nope)")
    # `t` is the console's standard output.
    assert lines[0] == ("stdout", "hello") and lines[1] == ("stdout", "\n")
    assert ("stdout", "out") in lines
    assert any(name == "stderr" and "EXPRNPSR3" in text for name, text in lines)


def test_default_output_is_python_stdout(capsys):
    env = clipsx.Environment()
    env.eval('(printout t "to stdout" crlf)')
    assert capsys.readouterr().out == "to stdout\n"


def test_capture_keeps_output_until_taken(env):
    env.eval('(printout t "a" crlf)')
    env.eval('(printout t "b")')
    assert env.take_output() == "a\nb"
    assert env.take_output() == ""


def test_the_gil_is_released_while_rules_run():
    # A Python thread makes progress while the engine runs a long loop in another thread.
    env = clipsx.Environment()
    env.capture_output()
    env.build("(defrule spin (go) => (loop-for-count (?i 1 200000) (bind ?x (* ?i 2))))")
    env.reset()
    env.assert_string("(go)")
    ticks = []
    done = threading.Event()

    def tick():
        while not done.is_set():
            ticks.append(1)
            done.wait(0.001)

    t = threading.Thread(target=tick)
    t.start()
    start = len(ticks)
    env.run()
    during = len(ticks) - start
    done.set()
    t.join()
    assert during > 5, during


def test_a_callback_using_the_running_environment_gets_an_error_not_a_deadlock(env):
    errors = []

    def reenter():
        try:
            env.eval("(+ 1 1)")
        except RuntimeError as e:
            errors.append(str(e))
        return 0

    env.define_function(reenter)
    env.eval("(reenter)")
    assert errors and "busy" in errors[0]
