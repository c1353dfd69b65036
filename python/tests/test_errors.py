"""Errors raise clipsx.CLIPSError with CLIPS's id, the file, line and column."""

import clipsx
import pytest


def test_a_syntax_error_in_a_loaded_file_names_id_file_line_column(env, tmp_path):
    p = tmp_path / "bad.clp"
    p.write_text("(deftemplate a (slot x))\n\n(deftemplate b (slot))\n")
    with pytest.raises(clipsx.CLIPSError) as e:
        env.load(p)
    err = e.value
    assert err.id == "PRNTUTIL2"
    assert err.file == str(p)
    assert (err.line, err.column) == (3, 21)
    assert "Syntax Error" in str(err)
    # The construct before the error was defined, as CLIPS does.
    assert [t.name for t in env.templates()] == ["a"]


def test_a_semantic_load_error_has_its_own_id(env, tmp_path):
    p = tmp_path / "rhs.clp"
    p.write_text("(defrule r\n  (a)\n  =>\n  (printout t ?y))\n")
    with pytest.raises(clipsx.CLIPSError) as e:
        env.load(p)
    assert e.value.id == "PRCCODE3"
    assert e.value.file == str(p) and e.value.line == 4
    assert "Undefined variable ?y" in str(e.value)


def test_build_and_eval_errors_give_the_place_in_the_text(env):
    with pytest.raises(clipsx.CLIPSError) as e:
        env.build("(deftemplate b\n   (slot))")
    assert e.value.id == "PRNTUTIL2"
    assert e.value.file is None and (e.value.line, e.value.column) == (2, 9)
    with pytest.raises(clipsx.CLIPSError) as e:
        env.eval("(no-such-function 1)")
    assert e.value.id == "EXPRNPSR3" and e.value.column == 2
    assert "no-such-function" in str(e.value)
    with pytest.raises(ValueError):
        env.build("(+ 1 2)")


def test_a_run_time_error_in_a_rule_raises_from_run(env):
    env.build("(defrule bad (go ?v) => (bind ?x (+ 1 ?v)))")
    env.reset()
    env.assert_string("(go a)")
    with pytest.raises(clipsx.CLIPSError) as e:
        env.run()
    assert e.value.id == "ARGACCES2"
    assert e.value.file is None and e.value.line is None
    assert len(e.value.diagnostics) >= 1


def test_the_error_text_is_also_routed(env):
    with pytest.raises(clipsx.CLIPSError):
        env.eval("(no-such-function)")
    assert "[EXPRNPSR3]" in env.take_output()


def test_a_bad_assert_raises(env):
    env.build("(deftemplate p (slot x (type INTEGER)))")
    with pytest.raises(clipsx.CLIPSError) as e:
        env.assert_string('(p (x "text"))')
    assert e.value.id == "CSTRNCHK1"
