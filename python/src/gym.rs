//! The natives under `clipsx.gym`: a domain stepped decision by decision
//! (`clipsx_rl::stepper::Stepper`) and N of them stepped together (`Batch`), made from plain
//! data (file paths or rules text, globals), so that every worker process or thread builds
//! its own engines. Observations and masks cross as bytes (float32 and uint8, row-major)
//! that `clipsx/gym.py` views as numpy arrays; every step releases the GIL.

use crate::values::from_python;
use clipsx_rl::driver::Factory;
use clipsx_rl::stepper::{Batch as RustBatch, Setup, Step, Stepper as RustStepper};
use clipsx_rl::Spaces;
use clipsx_runtime::router::SharedCapture;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};
use std::sync::{Arc, Mutex};

/// A factory loading `files` (in order), then `source`, into a new environment.
fn factory(files: Vec<String>, source: Option<String>) -> Arc<Factory> {
    Arc::new(move || {
        let mut env = clipsx_stdlib::environment();
        let printed = SharedCapture::default();
        env.set_output(Box::new(printed.clone()));
        for path in &files {
            match env.load_file(path, false) {
                Ok(true) => {}
                Ok(false) => return Err(format!("{path} did not load:\n{}", printed.take())),
                Err(e) => return Err(format!("cannot read {path}: {e}")),
            }
        }
        if let Some(text) = &source {
            if !env.load_str(text) {
                return Err(format!(
                    "the domain source did not load:\n{}",
                    printed.take()
                ));
            }
        }
        Ok(env)
    })
}

fn setup(globals: Option<&Bound<'_, PyDict>>) -> PyResult<Setup> {
    let mut s = Setup::default();
    if let Some(g) = globals {
        for (k, v) in g.iter() {
            s.globals.push((k.extract::<String>()?, from_python(&v)?));
        }
    }
    Ok(s)
}

fn check_domain(files: &[String], source: &Option<String>) -> PyResult<()> {
    if files.is_empty() && source.is_none() {
        return Err(PyValueError::new_err(
            "give the domain as files, source text, or both",
        ));
    }
    Ok(())
}

fn runtime_error(e: String) -> PyErr {
    PyRuntimeError::new_err(e)
}

fn f32_bytes<'py>(py: Python<'py>, v: &[f32]) -> Bound<'py, PyBytes> {
    let mut b = Vec::with_capacity(v.len() * 4);
    for x in v {
        b.extend_from_slice(&x.to_le_bytes());
    }
    PyBytes::new(py, &b)
}

fn bool_bytes<'py>(py: Python<'py>, v: &[bool]) -> Bound<'py, PyBytes> {
    let b: Vec<u8> = v.iter().map(|&m| m as u8).collect();
    PyBytes::new(py, &b)
}

/// `(obs bytes, mask bytes, reward, terminated, truncated, info)` of a step.
fn step_tuple<'py>(py: Python<'py>, s: &Step) -> PyResult<Bound<'py, pyo3::types::PyTuple>> {
    let info = PyDict::new(py);
    info.set_item("score", s.score)?;
    info.set_item("decisions", s.decisions)?;
    info.set_item("seed", s.seed)?;
    (
        f32_bytes(py, &s.obs),
        bool_bytes(py, &s.mask),
        s.reward,
        s.terminated,
        s.truncated,
        info,
    )
        .into_pyobject(py)
}

fn spaces_dict<'py>(py: Python<'py>, s: &Spaces) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("features", s.features.clone())?;
    d.set_item("actions", s.actions.clone())?;
    d.set_item("schema_hash", s.hash_hex())?;
    d.set_item("description", s.describe())?;
    Ok(d)
}

fn seed32(seed: Option<u64>) -> Option<u32> {
    // Gymnasium seeds are any non-negative int; the engine's (seed) is 32 bits.
    seed.map(|s| s as u32)
}

/// The engine behind a Python object, or an error when another thread holds it.
fn try_lock<T>(inner: &Mutex<T>) -> PyResult<std::sync::MutexGuard<'_, T>> {
    inner.try_lock().map_err(|_| {
        PyRuntimeError::new_err("the environment is busy (used from two threads at once)")
    })
}

/// One engine stepped decision by decision.
#[pyclass(module = "clipsx._native")]
pub struct Stepper {
    inner: Mutex<RustStepper>,
}

impl Stepper {
    fn lock(&self) -> PyResult<std::sync::MutexGuard<'_, RustStepper>> {
        try_lock(&self.inner)
    }
}

#[pymethods]
impl Stepper {
    #[new]
    #[pyo3(signature = (files, source = None, globals = None))]
    fn new(
        py: Python<'_>,
        files: Vec<String>,
        source: Option<String>,
        globals: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Stepper> {
        check_domain(&files, &source)?;
        let setup = setup(globals)?;
        let f = factory(files, source);
        let s = py
            .detach(|| RustStepper::new(f, setup))
            .map_err(runtime_error)?;
        Ok(Stepper {
            inner: Mutex::new(s),
        })
    }

    fn spaces<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        spaces_dict(py, self.lock()?.spaces())
    }

    #[pyo3(signature = (seed = None))]
    fn reset<'py>(
        &self,
        py: Python<'py>,
        seed: Option<u64>,
    ) -> PyResult<Bound<'py, pyo3::types::PyTuple>> {
        let mut s = self.lock()?;
        let s: &mut RustStepper = &mut s;
        let step = py.detach(|| s.reset(seed32(seed))).map_err(runtime_error)?;
        step_tuple(py, &step)
    }

    fn step<'py>(
        &self,
        py: Python<'py>,
        action: usize,
    ) -> PyResult<Bound<'py, pyo3::types::PyTuple>> {
        let mut s = self.lock()?;
        s.check_action(action).map_err(PyValueError::new_err)?;
        let s: &mut RustStepper = &mut s;
        let step = py.detach(|| s.step(action)).map_err(runtime_error)?;
        step_tuple(py, &step)
    }

    fn action_mask<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        let s = self.lock()?;
        let n = s.spaces().n_actions();
        let m = s.mask();
        Ok(if m.len() == n {
            bool_bytes(py, m)
        } else {
            bool_bytes(py, &vec![false; n])
        })
    }
}

/// N engines stepped together, in parallel, with auto-reset.
#[pyclass(module = "clipsx._native")]
pub struct Batch {
    inner: Mutex<RustBatch>,
}

impl Batch {
    fn lock(&self) -> PyResult<std::sync::MutexGuard<'_, RustBatch>> {
        try_lock(&self.inner)
    }
}

#[pymethods]
impl Batch {
    #[new]
    #[pyo3(signature = (n, files, source = None, globals = None))]
    fn new(
        py: Python<'_>,
        n: usize,
        files: Vec<String>,
        source: Option<String>,
        globals: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Batch> {
        check_domain(&files, &source)?;
        if n == 0 {
            return Err(PyValueError::new_err(
                "a batch needs at least one environment",
            ));
        }
        let setup = setup(globals)?;
        let f = factory(files, source);
        let b = py
            .detach(|| RustBatch::new(f, setup, n))
            .map_err(runtime_error)?;
        Ok(Batch {
            inner: Mutex::new(b),
        })
    }

    fn __len__(&self) -> PyResult<usize> {
        Ok(self.lock()?.len())
    }

    fn spaces<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        spaces_dict(py, self.lock()?.steppers[0].spaces())
    }

    /// `(obs bytes, masks bytes, infos)`; engine k plays `seed + k`.
    #[pyo3(signature = (seed = None))]
    fn reset<'py>(
        &self,
        py: Python<'py>,
        seed: Option<u64>,
    ) -> PyResult<Bound<'py, pyo3::types::PyTuple>> {
        let mut b = self.lock()?;
        let b: &mut RustBatch = &mut b;
        let steps = py.detach(|| b.reset(seed32(seed))).map_err(runtime_error)?;
        let obs: Vec<f32> = steps.iter().flat_map(|s| s.obs.iter().copied()).collect();
        let masks: Vec<bool> = steps.iter().flat_map(|s| s.mask.iter().copied()).collect();
        let seeds: Vec<u32> = steps.iter().map(|s| s.seed).collect();
        (f32_bytes(py, &obs), bool_bytes(py, &masks), seeds).into_pyobject(py)
    }

    /// One action per engine: `(obs, masks, rewards, terminated, truncated, ended)` where
    /// obs and masks are the next decisions (the new episode's first after an end) and
    /// `ended` lists `(k, final obs bytes, score, decisions)` of the episodes that ended.
    fn step<'py>(
        &self,
        py: Python<'py>,
        actions: Vec<usize>,
    ) -> PyResult<Bound<'py, pyo3::types::PyTuple>> {
        let mut b = self.lock()?;
        let b: &mut RustBatch = &mut b;
        let out = py.detach(|| b.step(&actions)).map_err(|e| {
            if e.contains("is not legal") || e.contains("out of range") || e.contains("actions for")
            {
                PyValueError::new_err(e)
            } else {
                PyRuntimeError::new_err(e)
            }
        })?;
        let mut obs = Vec::new();
        let mut masks = Vec::new();
        let mut rewards = Vec::with_capacity(out.len());
        let mut terminated = Vec::with_capacity(out.len());
        let mut truncated = Vec::with_capacity(out.len());
        let mut ended = Vec::new();
        for (k, o) in out.iter().enumerate() {
            let now = o.next.as_ref().unwrap_or(&o.step);
            obs.extend_from_slice(&now.obs);
            masks.extend_from_slice(&now.mask);
            rewards.push(o.step.reward);
            terminated.push(o.step.terminated);
            truncated.push(o.step.truncated);
            if o.next.is_some() {
                ended.push((
                    k,
                    f32_bytes(py, &o.step.obs),
                    o.step.score,
                    o.step.decisions,
                ));
            }
        }
        (
            f32_bytes(py, &obs),
            bool_bytes(py, &masks),
            rewards,
            terminated,
            truncated,
            ended,
        )
            .into_pyobject(py)
    }
}

/// The schema hash of feature and action names, as `policy.json` records it.
#[pyfunction]
pub fn schema_hash(features: Vec<String>, actions: Vec<String>) -> String {
    format!(
        "{:016x}",
        clipsx_rl::spaces::schema_hash(&features, &actions)
    )
}

/// Reads a clipsx policy with every check `clipsx run --policy` makes; returns its metadata
/// (a JSON string) or raises ValueError saying what is wrong.
#[pyfunction]
pub fn check_policy(path: std::path::PathBuf) -> PyResult<String> {
    let p = clipsx_rl::Policy::load(&path).map_err(PyValueError::new_err)?;
    Ok(p.metadata().to_string())
}

/// The policy's deterministic action (argmax of the masked logits) for an observation.
#[pyfunction]
pub fn policy_predict(
    path: std::path::PathBuf,
    obs: Vec<f32>,
    mask: Vec<bool>,
) -> PyResult<Option<usize>> {
    let p = clipsx_rl::Policy::load(&path).map_err(PyValueError::new_err)?;
    if obs.len() != p.obs_dim() || mask.len() != p.n_actions() {
        return Err(PyValueError::new_err(format!(
            "the policy takes {} features and {} actions, not {} and {}",
            p.obs_dim(),
            p.n_actions(),
            obs.len(),
            mask.len()
        )));
    }
    Ok(p.predict(&obs, &mask, &mut Default::default())
        .map(|x| x.action))
}
