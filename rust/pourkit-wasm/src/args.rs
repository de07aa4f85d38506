//! The one place where JavaScript values become the core's arguments, and the core's errors
//! JavaScript exceptions (the role `pourkit-py/src/args.rs` and `errors.rs` play for Python).
//!
//! Exceptions: a value of the wrong type (a string for a length, a number for a flag, an
//! unknown option) is a `TypeError`; a handle that names nothing in this world a
//! `ReferenceError` (Python's `KeyError`); every other refusal of the core (a value out of its
//! range, NaN, a bad mesh, a mesh past the size limit) a `RangeError`. The message is the
//! core's, which names the argument, as Python's is.

use js_sys::{Array, Object, Reflect};
use pourkit::PourError;
use wasm_bindgen::{JsCast, JsValue};

/// What a binding returns: its value, or the exception to throw.
pub(crate) type Result<T> = std::result::Result<T, JsValue>;

/// A `TypeError` with `message`.
pub(crate) fn type_error(message: &str) -> JsValue {
    js_sys::TypeError::new(message).into()
}

/// A `RangeError` with `message`.
pub(crate) fn range_error(message: &str) -> JsValue {
    js_sys::RangeError::new(message).into()
}

/// The core's refusal as the exception JavaScript sees (see the module's docs).
pub(crate) fn core(error: PourError) -> JsValue {
    let message = error.to_string();
    match error {
        PourError::UnknownTap(_)
        | PourError::UnknownContainer(_)
        | PourError::UnknownSpecies(_) => js_sys::ReferenceError::new(&message).into(),
        _ => range_error(&message),
    }
}

/// `r` with the core's error converted.
pub(crate) fn ok<T>(r: std::result::Result<T, PourError>) -> Result<T> {
    r.map_err(core)
}

/// How JavaScript's `typeof` would describe `value`, for messages.
fn kind(value: &JsValue) -> String {
    value.js_typeof().as_string().unwrap_or_default()
}

/// `value` as a number, or a `TypeError` naming `argument`.
pub(crate) fn number(value: &JsValue, argument: &str) -> Result<f64> {
    value
        .as_f64()
        .ok_or_else(|| type_error(&format!("{argument} must be a number, got {}", kind(value))))
}

/// `value` as `N` numbers (an array or a typed array of length `N`; `what` names them).
pub(crate) fn reals<const N: usize>(
    value: &JsValue,
    argument: &str,
    what: &str,
) -> Result<[f64; N]> {
    let wrong = || {
        type_error(&format!(
            "{argument} must be an array of {N} numbers ({what}), got {}",
            kind(value)
        ))
    };
    if !(Array::is_array(value) || value.is_instance_of::<js_sys::Object>() && has_length(value)) {
        return Err(wrong());
    }
    let items = Array::from(value);
    if items.length() as usize != N {
        return Err(range_error(&format!(
            "{argument} must have {N} components ({what}), got {}",
            items.length()
        )));
    }
    let mut out = [0.0; N];
    for (i, slot) in out.iter_mut().enumerate() {
        *slot = items.get(i as u32).as_f64().ok_or_else(wrong)?;
    }
    Ok(out)
}

/// Whether `value` is array-like (a typed array, or an object with a numeric `length`).
fn has_length(value: &JsValue) -> bool {
    Reflect::get(value, &"length".into()).is_ok_and(|n| n.as_f64().is_some())
}

/// A point `(x, y, z)`, m.
pub(crate) fn point(value: &JsValue, argument: &str) -> Result<glam::DVec3> {
    reals::<3>(value, argument, "x, y, z").map(glam::DVec3::from_array)
}

/// A vector `(x, y, z)`, as f32.
pub(crate) fn vec3(value: &JsValue, argument: &str) -> Result<glam::Vec3> {
    reals::<3>(value, argument, "x, y, z").map(|v| glam::Vec3::from_array(v.map(|c| c as f32)))
}

/// A rotation quaternion `(x, y, z, w)`.
pub(crate) fn quat(value: &JsValue, argument: &str) -> Result<glam::Quat> {
    let q = reals::<4>(value, argument, "x, y, z, w")?;
    Ok(glam::Quat::from_array(q.map(|c| c as f32)))
}

/// A colour, linear RGBA.
pub(crate) fn rgba(value: &JsValue, argument: &str) -> Result<glam::Vec4> {
    let c = reals::<4>(value, argument, "r, g, b, a")?;
    Ok(glam::Vec4::from_array(c.map(|c| c as f32)))
}

/// An options object (`{ join_distance: 0.02, ... }`): `undefined` or `null` for none; any key
/// not in `known` is a `TypeError`, as an unknown keyword is in Python.
pub(crate) struct Options {
    object: Option<Object>,
}

impl Options {
    /// Reads `value` as the options of `what`.
    pub(crate) fn new(value: &JsValue, what: &str, known: &[&str]) -> Result<Self> {
        if value.is_undefined() || value.is_null() {
            return Ok(Self { object: None });
        }
        let Some(object) = value
            .dyn_ref::<Object>()
            .filter(|_| !Array::is_array(value))
        else {
            return Err(type_error(&format!(
                "the options of {what} must be an object, got {}",
                kind(value)
            )));
        };
        for key in Object::keys(object).iter() {
            let key = key.as_string().unwrap_or_default();
            if !known.contains(&key.as_str()) {
                return Err(type_error(&format!(
                    "{what} has no option {key:?} (its options: {})",
                    known.join(", ")
                )));
            }
        }
        Ok(Self {
            object: Some(object.clone()),
        })
    }

    /// The option `key`, unless absent or `undefined`.
    pub(crate) fn get(&self, key: &str) -> Option<JsValue> {
        let value = Reflect::get(self.object.as_ref()?, &key.into()).ok()?;
        (!value.is_undefined()).then_some(value)
    }

    /// A number option.
    pub(crate) fn number(&self, key: &str) -> Result<Option<f64>> {
        self.get(key).map(|v| number(&v, key)).transpose()
    }

    /// A number option as f32 (the core's geometry).
    pub(crate) fn number32(&self, key: &str) -> Result<Option<f32>> {
        Ok(self.number(key)?.map(|x| x as f32))
    }

    /// A whole-number option in `[0, max]` (a count, a seed).
    pub(crate) fn whole(&self, key: &str, max: f64) -> Result<Option<f64>> {
        let Some(x) = self.number(key)? else {
            return Ok(None);
        };
        if x.fract() != 0.0 || !(0.0..=max).contains(&x) {
            return Err(range_error(&format!(
                "{key} must be a whole number in [0, {max}], got {x}"
            )));
        }
        Ok(Some(x))
    }

    /// A count option (u32).
    pub(crate) fn count(&self, key: &str) -> Result<Option<u32>> {
        Ok(self.whole(key, f64::from(u32::MAX))?.map(|x| x as u32))
    }

    /// A flag option (a boolean, not a number).
    pub(crate) fn flag(&self, key: &str) -> Result<Option<bool>> {
        self.get(key)
            .map(|v| {
                v.as_bool().ok_or_else(|| {
                    type_error(&format!("{key} must be a boolean, got {}", kind(&v)))
                })
            })
            .transpose()
    }

    /// A string option.
    pub(crate) fn text(&self, key: &str) -> Result<Option<String>> {
        self.get(key)
            .map(|v| {
                v.as_string()
                    .ok_or_else(|| type_error(&format!("{key} must be a string, got {}", kind(&v))))
            })
            .transpose()
    }

    /// A string option that must be one of `choices`; returns its index.
    pub(crate) fn choice(&self, key: &str, choices: &[&str]) -> Result<Option<usize>> {
        let Some(name) = self.text(key)? else {
            return Ok(None);
        };
        choices
            .iter()
            .position(|c| *c == name)
            .map(Some)
            .ok_or_else(|| {
                range_error(&format!(
                    "{key} must be one of {}, got {name:?}",
                    choices.join(", ")
                ))
            })
    }

    /// An option read by `read` (a vector, a colour), unless absent.
    pub(crate) fn with<T>(
        &self,
        key: &str,
        read: impl Fn(&JsValue, &str) -> Result<T>,
    ) -> Result<Option<T>> {
        self.get(key).map(|v| read(&v, key)).transpose()
    }
}
