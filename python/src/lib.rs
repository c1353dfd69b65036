//! `clipsx._native`, the extension module of the `clipsx` Python package: thin pyo3
//! wrappers over the engine (`engine.rs`), its output (`output.rs`), values (`values.rs`),
//! errors (`errors.rs`) and the RL stepper (`gym.rs`). The Python side is `python/clipsx`.

mod engine;
mod errors;
mod gym;
mod output;
mod values;

use pyo3::prelude::*;

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<engine::Environment>()?;
    m.add_class::<gym::Stepper>()?;
    m.add_class::<gym::Batch>()?;
    m.add_function(wrap_pyfunction!(gym::schema_hash, m)?)?;
    m.add_function(wrap_pyfunction!(gym::check_policy, m)?)?;
    m.add_function(wrap_pyfunction!(gym::policy_predict, m)?)?;
    m.add("CLIPSError", m.py().get_type::<errors::CLIPSError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
