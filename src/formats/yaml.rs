//! The YAML reading shared by the camera and hand-eye formats: one
//! document, OpenCV's non-standard `%YAML:1.0` directive accepted, typed
//! look-ups whose errors name the key.

use std::path::Path;

use yaml_rust2::{Yaml, YamlLoader};

use crate::Error;

/// A parse error at `line` (1-based; 0 when unknown) of `path`.
pub(crate) fn parse_error(path: &Path, line: usize, message: impl Into<String>) -> Error {
    Error::Parse {
        path: path.to_path_buf(),
        line,
        message: message.into(),
    }
}

/// The first document of a YAML text. A leading `%YAML:x.y` line (OpenCV's
/// FileStorage header, which YAML parsers reject: the standard directive is
/// `%YAML x.y`) is read as a comment, keeping line numbers.
pub(crate) fn load_document(text: &str, path: &Path) -> Result<Yaml, Error> {
    let fixed;
    let source = match text.strip_prefix("%YAML:") {
        Some(rest) => {
            fixed = format!("#%YAML:{rest}");
            fixed.as_str()
        }
        None => text,
    };
    let docs = YamlLoader::load_from_str(source)
        .map_err(|e| parse_error(path, e.marker().line(), format!("YAML: {}", e.info())))?;
    docs.into_iter()
        .next()
        .ok_or_else(|| parse_error(path, 1, "empty YAML file"))
}

/// `doc[key]`, which must be present.
pub(crate) fn field<'a>(doc: &'a Yaml, key: &str, path: &Path) -> Result<&'a Yaml, Error> {
    let v = &doc[key];
    if v.is_badvalue() || v.is_null() {
        return Err(parse_error(path, 0, format!("missing field {key}")));
    }
    Ok(v)
}

/// A YAML number (integer or real) as `f64`.
pub(crate) fn number(v: &Yaml) -> Option<f64> {
    match v {
        Yaml::Integer(i) => Some(*i as f64),
        Yaml::Real(_) => v.as_f64(),
        _ => None,
    }
}

/// `doc[key]` as a finite number.
pub(crate) fn float_field(doc: &Yaml, key: &str, path: &Path) -> Result<f64, Error> {
    number(field(doc, key, path)?)
        .filter(|x| x.is_finite())
        .ok_or_else(|| parse_error(path, 0, format!("{key} is not a finite number")))
}

/// `doc[key]` as a non-negative integer.
pub(crate) fn usize_field(doc: &Yaml, key: &str, path: &Path) -> Result<usize, Error> {
    field(doc, key, path)?
        .as_i64()
        .and_then(|i| usize::try_from(i).ok())
        .ok_or_else(|| parse_error(path, 0, format!("{key} is not a non-negative integer")))
}

/// A matrix node `{rows, cols, [dt], data: [...]}` (OpenCV's
/// `!!opencv-matrix` and ROS's layout): its shape and row-major data.
pub(crate) fn matrix_field(doc: &Yaml, key: &str, path: &Path) -> Result<(usize, usize, Vec<f64>), Error> {
    let m = field(doc, key, path)?;
    let rows = usize_field(m, "rows", path)
        .map_err(|_| parse_error(path, 0, format!("{key}.rows missing or not an integer")))?;
    let cols = usize_field(m, "cols", path)
        .map_err(|_| parse_error(path, 0, format!("{key}.cols missing or not an integer")))?;
    if let Some(dt) = m["dt"].as_str()
        && !matches!(dt, "d" | "f")
    {
        return Err(parse_error(
            path,
            0,
            format!("{key}.dt {dt:?}: only d (f64) or f (f32) matrices are read"),
        ));
    }
    let data = m["data"]
        .as_vec()
        .ok_or_else(|| parse_error(path, 0, format!("{key}.data is not a list")))?;
    let values: Vec<f64> = data
        .iter()
        .map(|v| number(v).filter(|x| x.is_finite()))
        .collect::<Option<_>>()
        .ok_or_else(|| parse_error(path, 0, format!("{key}.data holds a value that is not a finite number")))?;
    if values.len() != rows * cols {
        return Err(parse_error(
            path,
            0,
            format!("{key}: {} values for a {rows}x{cols} matrix", values.len()),
        ));
    }
    Ok((rows, cols, values))
}

/// Formats `x` so that parsing gives back exactly `x` (Rust's shortest
/// round-trip form), always with a decimal point or exponent so YAML reads a
/// real, not an integer.
pub(crate) fn real(x: f64) -> String {
    let s = format!("{x:?}");
    if s.contains(['.', 'e', 'E', 'n', 'N']) {
        s
    } else {
        format!("{s}.0")
    }
}
