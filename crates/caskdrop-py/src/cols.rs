//! Tables as columns, built without the GIL and handed to Python as a dict
//! `{name: (dtype, buffer)}`: numbers as a `bytearray` of native-endian values that
//! `caskdrop._tables` wraps in a numpy array without a copy (`"f8"` f64, `"i8"` i64, `"?"` bool),
//! text as a list of `str` or `None` (`"O"`). The bits of every float are the library's own.
//! The same form comes back from Python (Monte Carlo chunks to merge): [`Cols::read`].

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyByteArray, PyBytes, PyDict, PyList, PyTuple};

/// One column.
#[derive(Debug, Clone, PartialEq)]
pub enum Col {
    /// floats
    F64(Vec<f64>),
    /// integers
    I64(Vec<i64>),
    /// booleans
    Bool(Vec<bool>),
    /// text, possibly missing
    Str(Vec<Option<String>>),
}

/// Named columns, in order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Cols(pub Vec<(String, Col)>);

impl Cols {
    /// A float column.
    pub fn f64(&mut self, name: impl Into<String>, v: impl IntoIterator<Item = f64>) {
        self.0
            .push((name.into(), Col::F64(v.into_iter().collect())));
    }

    /// An integer column.
    pub fn i64(&mut self, name: impl Into<String>, v: impl IntoIterator<Item = i64>) {
        self.0
            .push((name.into(), Col::I64(v.into_iter().collect())));
    }

    /// A boolean column.
    pub fn bool(&mut self, name: impl Into<String>, v: impl IntoIterator<Item = bool>) {
        self.0
            .push((name.into(), Col::Bool(v.into_iter().collect())));
    }

    /// A text column (None for a missing value).
    pub fn text(&mut self, name: impl Into<String>, v: impl IntoIterator<Item = Option<String>>) {
        self.0
            .push((name.into(), Col::Str(v.into_iter().collect())));
    }

    /// A text column without missing values.
    pub fn str(&mut self, name: impl Into<String>, v: impl IntoIterator<Item = String>) {
        self.text(name, v.into_iter().map(Some));
    }

    /// The column `name`.
    pub fn get(&self, name: &str) -> Option<&Col> {
        self.0.iter().find(|(n, _)| n == name).map(|(_, c)| c)
    }

    /// The Python form: `{name: (dtype, bytearray | list)}`.
    pub fn to_py<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (name, col) in &self.0 {
            let v: (&str, Bound<'py, PyAny>) = match col {
                Col::F64(v) => ("f8", bytes(py, v.iter().flat_map(|x| x.to_ne_bytes()))),
                Col::I64(v) => ("i8", bytes(py, v.iter().flat_map(|x| x.to_ne_bytes()))),
                Col::Bool(v) => ("?", bytes(py, v.iter().map(|&b| u8::from(b)))),
                Col::Str(v) => ("O", PyList::new(py, v)?.into_any()),
            };
            d.set_item(name, v)?;
        }
        Ok(d)
    }

    /// Read the Python form back (`bytes` or `bytearray` buffers, or lists for text).
    pub fn read(d: &Bound<'_, PyDict>) -> PyResult<Cols> {
        let mut out = Cols::default();
        for (k, v) in d.iter() {
            let name: String = k.extract()?;
            let t = v.cast::<PyTuple>().map_err(|_| {
                PyTypeError::new_err(format!("column {name}: expected (dtype, data)"))
            })?;
            let dtype: String = t.get_item(0)?.extract()?;
            let data = t.get_item(1)?;
            let col = match dtype.as_str() {
                "O" => Col::Str(data.extract()?),
                _ => {
                    let raw = buffer(&name, &data)?;
                    match dtype.as_str() {
                        "f8" => Col::F64(words(&name, &raw)?.map(f64::from_ne_bytes).collect()),
                        "i8" => Col::I64(words(&name, &raw)?.map(i64::from_ne_bytes).collect()),
                        "?" => Col::Bool(raw.iter().map(|&b| b != 0).collect()),
                        other => {
                            return Err(PyTypeError::new_err(format!(
                                "column {name}: unknown dtype '{other}' (f8, i8, ? or O)"
                            )))
                        }
                    }
                }
            };
            out.0.push((name, col));
        }
        Ok(out)
    }
}

fn bytes<'py>(py: Python<'py>, it: impl Iterator<Item = u8>) -> Bound<'py, PyAny> {
    let v: Vec<u8> = it.collect();
    PyByteArray::new(py, &v).into_any()
}

fn buffer(name: &str, data: &Bound<'_, PyAny>) -> PyResult<Vec<u8>> {
    if let Ok(b) = data.cast::<PyBytes>() {
        return Ok(b.as_bytes().to_vec());
    }
    if let Ok(b) = data.cast::<PyByteArray>() {
        return Ok(b.to_vec());
    }
    Err(PyTypeError::new_err(format!(
        "column {name}: expected bytes or a bytearray"
    )))
}

fn words<'a>(name: &str, raw: &'a [u8]) -> PyResult<impl Iterator<Item = [u8; 8]> + 'a> {
    if raw.len() % 8 != 0 {
        return Err(PyTypeError::new_err(format!(
            "column {name}: {} bytes is not a whole number of 8-byte values",
            raw.len()
        )));
    }
    Ok(raw
        .chunks_exact(8)
        .map(|c| [c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]))
}
