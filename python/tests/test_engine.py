"""The engine API: constructs, facts and their values, running, listings, globals."""

import clipsx
import pytest
from clipsx import Symbol


def test_rules_fire_on_asserted_facts_and_their_slots_are_python_values(env):
    env.build("(deftemplate reading (slot sensor) (slot value) (multislot tags))")
    env.build(
        "(defrule high (reading (sensor ?s) (value ?v&:(> ?v 10))) =>"
        ' (assert (alarm ?s (* ?v 1.5) "high")))'
    )
    env.reset()
    f = env.assert_string("(reading (sensor s1) (value 21) (tags a b))")
    env.assert_string("(reading (sensor s2) (value 3))")
    assert f["value"] == 21 and f["sensor"] == "s1"
    assert isinstance(f["sensor"], Symbol)
    assert f["tags"] == ["a", "b"]
    assert dict(f) == {"sensor": "s1", "value": 21, "tags": ["a", "b"]}
    assert env.run() == 1
    alarms = [x for x in env.facts() if x.template == "alarm"]
    assert len(alarms) == 1
    a = alarms[0]
    assert a.implied and list(a) == ["s1", 31.5, "high"]
    assert type(a[0]) is Symbol and type(a[1]) is float and type(a[2]) is str
    assert str(a) == '(alarm s1 31.5 "high")'


def test_run_limit_and_reset(env):
    env.build("(defrule count ?f <- (n ?x&:(< ?x 10)) => (retract ?f) (assert (n (+ ?x 1))))")
    env.reset()
    env.assert_string("(n 0)")
    assert env.run(3) == 3
    assert [list(f) for f in env.facts()] == [[3]]
    assert env.run() == 7
    assert [list(f) for f in env.facts()] == [[10]]
    env.reset()
    assert list(env.facts()) == []
    with pytest.raises(ValueError):
        env.run(-1)


def test_eval_returns_python_values(env):
    assert env.eval("(+ 1 2)") == 3
    assert env.eval("(/ 1 4)") == 0.25
    assert env.eval('(str-cat "a" b)') == "a"+"b" and type(env.eval('(str-cat "a")')) is str
    assert env.eval("(create$ x 2 \"y\")") == ["x", 2, "y"]
    assert type(env.eval("(sym-cat a b)")) is Symbol
    assert env.eval("(eq a a)") == "TRUE"


def test_load_file_and_listings(env, tmp_path):
    p = tmp_path / "d.clp"
    p.write_text("(deftemplate point (slot x) (slot y))\n(defrule origin (point (x 0) (y 0)) =>)\n")
    env.load(p)
    t = env.find_template("point")
    assert t.slots == ["x", "y"] and "deftemplate MAIN::point" in t.pp
    assert [r.name for r in env.rules()] == ["origin"]
    assert "defrule MAIN::origin" in env.find_rule("origin").pp
    with pytest.raises(LookupError):
        env.find_rule("nope")
    with pytest.raises(OSError):
        env.load(tmp_path / "missing.clp")
    env.clear()
    assert env.rules() == []


def test_globals_read_and_set(env):
    env.build("(defglobal ?*limit* = 5)")
    assert env.get_global("limit") == 5
    env.set_global("limit", [1, "two", Symbol("three")])
    assert env.eval("?*limit*") == [1, "two", "three"]
    assert type(env.eval("(nth$ 3 ?*limit*)")) is Symbol
    with pytest.raises(ValueError):
        env.get_global("nope")


def test_fact_addresses_come_back_as_facts(env):
    kept = []
    env.define_function(lambda f: kept.append(f), "keep")
    env.build("(defrule grab ?f <- (point $?) => (keep ?f))")
    env.reset()
    env.assert_string("(point 1 2)")
    env.run()
    (f,) = kept
    assert isinstance(f, clipsx.Fact) and f.exists and list(f) == [1, 2]
    assert f.template == "point" and f.index == 1


def test_environments_are_independent():
    a, b = clipsx.Environment(), clipsx.Environment()
    a.build("(deftemplate only-in-a (slot x))")
    assert [t.name for t in a.templates()] == ["only-in-a"]
    assert b.templates() == []
