//! CLIPS values to Python and back: INTEGER is `int`, FLOAT `float`, STRING `str`, SYMBOL
//! `clipsx.Symbol` and INSTANCE-NAME `clipsx.InstanceName` (both `str` subclasses), a
//! multifield a `list`, a fact address its fact (`clipsx.Fact`). From Python, `True`,
//! `False` and `None` become the symbols TRUE, FALSE and nil.

use clipsx_runtime::{Environment, Multifield, Value};
use pyo3::exceptions::{PyOverflowError, PyTypeError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyBool, PyFloat, PyInt, PyList, PyString, PyTuple};

static SYMBOL: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
static INSTANCE_NAME: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
static FACT: PyOnceLock<Py<PyAny>> = PyOnceLock::new();

fn class<'py>(
    py: Python<'py>,
    cell: &'static PyOnceLock<Py<PyAny>>,
    name: &str,
) -> PyResult<&'py Bound<'py, PyAny>> {
    cell.get_or_try_init(py, || {
        Ok(py.import("clipsx.values")?.getattr(name)?.unbind())
    })
    .map(|c| c.bind(py))
}

/// A Python value for `v`; fact addresses are read from `env`.
pub fn to_python<'py>(
    py: Python<'py>,
    env: &Environment,
    v: &Value,
) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::Void => py.None().into_bound(py),
        Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        Value::Float(f) => PyFloat::new(py, *f).into_any(),
        Value::String(s) => PyString::new(py, s.as_str()).into_any(),
        Value::Symbol(s) => class(py, &SYMBOL, "Symbol")?.call1((s.as_str(),))?,
        Value::InstanceName(s) => {
            class(py, &INSTANCE_NAME, "InstanceName")?.call1((s.as_str(),))?
        }
        Value::Multifield(m) => {
            let items: PyResult<Vec<Bound<'py, PyAny>>> =
                m.as_slice().iter().map(|x| to_python(py, env, x)).collect();
            PyList::new(py, items?)?.into_any()
        }
        Value::Fact(id) => fact(py, env, *id)?,
        Value::DummyFact | Value::DummyInstance | Value::NullPointer => py.None().into_bound(py),
    })
}

/// A `clipsx.Fact` for the fact `id`: its index, relation, whether it is ordered, its slots
/// and whether it still exists (a retracted fact keeps its index only).
pub fn fact<'py>(
    py: Python<'py>,
    env: &Environment,
    id: clipsx_runtime::facts::FactId,
) -> PyResult<Bound<'py, PyAny>> {
    let cls = class(py, &FACT, "Fact")?;
    let Some(f) = env.facts().get(id) else {
        return cls.call1((id.0, py.None(), false, PyList::empty(py), false, ""));
    };
    let t = env.templates().get(f.template);
    let mut slots = Vec::with_capacity(t.slots.len());
    if t.implied {
        let v = f
            .fields
            .first()
            .cloned()
            .unwrap_or(Value::Multifield(Multifield::new(vec![])));
        slots.push(PyTuple::new(
            py,
            [PyString::new(py, "").into_any(), to_python(py, env, &v)?],
        )?);
    } else {
        for (s, v) in t.slots.iter().zip(&f.fields) {
            slots.push(PyTuple::new(
                py,
                [
                    PyString::new(py, &s.name).into_any(),
                    to_python(py, env, v)?,
                ],
            )?);
        }
    }
    let text = f.print(t, None);
    cls.call1((
        id.0,
        t.name.as_str(),
        t.implied,
        PyList::new(py, slots)?,
        true,
        text,
    ))
}

/// The CLIPS value of a Python value (what a Python function called from a rule returns).
pub fn from_python(v: &Bound<'_, PyAny>) -> PyResult<Value> {
    let py = v.py();
    if v.is_none() {
        return Ok(Value::symbol("nil"));
    }
    if let Ok(b) = v.cast::<PyBool>() {
        return Ok(Value::boolean(b.is_true()));
    }
    if v.is_instance_of::<PyInt>() {
        return v.extract::<i64>().map(Value::Integer).map_err(|_| {
            PyOverflowError::new_err(format!("{} does not fit a CLIPS INTEGER (64 bits)", v))
        });
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(Value::Float(v.extract::<f64>()?));
    }
    if v.is_instance_of::<PyString>() {
        let s: String = v.extract()?;
        if v.is_instance(class(py, &SYMBOL, "Symbol")?)? {
            return Ok(Value::symbol(&s));
        }
        if v.is_instance(class(py, &INSTANCE_NAME, "InstanceName")?)? {
            return Ok(Value::InstanceName(s.as_str().into()));
        }
        return Ok(Value::string(&s));
    }
    if v.is_instance(class(py, &FACT, "Fact")?)? {
        let index: u64 = v.getattr("index")?.extract()?;
        return Ok(Value::Fact(clipsx_runtime::facts::FactId(index)));
    }
    if let Ok(items) = v.try_iter() {
        if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
            let values: PyResult<Vec<Value>> = items
                .map(|x| {
                    let x = x?;
                    match from_python(&x)? {
                        Value::Multifield(_) => Err(PyTypeError::new_err(
                            "a CLIPS multifield cannot hold a multifield (nested list)",
                        )),
                        v => Ok(v),
                    }
                })
                .collect();
            return Ok(Value::Multifield(Multifield::new(values?)));
        }
    }
    Err(PyTypeError::new_err(format!(
        "cannot convert a {} to a CLIPS value (int, float, str, Symbol, bool, None, list)",
        v.get_type().name()?
    )))
}
