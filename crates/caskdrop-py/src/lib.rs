//! `caskdrop._native`: the native module of the caskdrop Python package (python/caskdrop). It
//! converts Python arguments to the library's types, calls the library with the GIL released,
//! and returns plain data: columns ([`cols`]), dicts and the library's own Serialize results.
//! No physics here, and none in the Python layer either: both only convert.
//!
//! Built with maturin (`pip install ./python`), imported as `caskdrop._native`; the Python layer
//! (`caskdrop/__init__.py`) turns columns into pandas DataFrames or dicts of numpy arrays.

pub mod accelerogram;
pub mod cols;
pub mod deck;
pub mod errors;
pub mod options;
pub mod size;
pub mod study;

use pyo3::prelude::*;

/// The native module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<deck::PyDeck>()?;
    m.add_class::<study::PyStudy>()?;
    m.add_function(wrap_pyfunction!(accelerogram::accel, m)?)?;
    m.add_function(wrap_pyfunction!(accelerogram::validate, m)?)?;
    m.add_function(wrap_pyfunction!(size::size, m)?)?;
    m.add_function(wrap_pyfunction!(size::strength_window, m)?)?;
    Ok(())
}
