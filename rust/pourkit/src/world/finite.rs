//! Finds the first number of a state that is not finite, walking it as serde sees it: one rule
//! over every field of a loaded world, a field added later included (no state a world reaches
//! through its calls holds a NaN or an infinity).

use serde::ser::{self, Serialize};

/// Where the walk is (the field names down to here) and whether it found a number not finite.
#[derive(Default)]
struct Walk {
    path: Vec<&'static str>,
    found: Option<String>,
}

/// The field path (e.g. `containers.slosh.velocity`) of the first NaN or infinity in `value`.
pub(super) fn first_not_finite<T: Serialize>(value: &T) -> Option<String> {
    let mut walk = Walk::default();
    // The walk itself never fails: it only looks.
    value.serialize(&mut walk).ok()?;
    walk.found
}

/// The walk never fails; serde needs an error type all the same.
#[derive(Debug)]
struct Never;

impl core::fmt::Display for Never {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str("never")
    }
}

impl std::error::Error for Never {}

impl ser::Error for Never {
    fn custom<T: core::fmt::Display>(_: T) -> Self {
        Self
    }
}

impl Walk {
    fn number(&mut self, finite: bool, value: f64) {
        if !finite && self.found.is_none() {
            let path = if self.path.is_empty() {
                String::from("the world")
            } else {
                self.path.join(".")
            };
            self.found = Some(format!("{path} is {value}"));
        }
    }

    fn field<T: Serialize + ?Sized>(&mut self, key: &'static str, value: &T) -> Result<(), Never> {
        self.path.push(key);
        value.serialize(&mut *self)?;
        self.path.pop();
        Ok(())
    }
}

type Done = Result<(), Never>;

impl ser::Serializer for &mut Walk {
    type Ok = ();
    type Error = Never;
    type SerializeSeq = Self;
    type SerializeTuple = Self;
    type SerializeTupleStruct = Self;
    type SerializeTupleVariant = Self;
    type SerializeMap = Self;
    type SerializeStruct = Self;
    type SerializeStructVariant = Self;

    fn serialize_f32(self, v: f32) -> Done {
        self.number(v.is_finite(), f64::from(v));
        Ok(())
    }
    fn serialize_f64(self, v: f64) -> Done {
        self.number(v.is_finite(), v);
        Ok(())
    }
    fn serialize_bool(self, _: bool) -> Done {
        Ok(())
    }
    fn serialize_i8(self, _: i8) -> Done {
        Ok(())
    }
    fn serialize_i16(self, _: i16) -> Done {
        Ok(())
    }
    fn serialize_i32(self, _: i32) -> Done {
        Ok(())
    }
    fn serialize_i64(self, _: i64) -> Done {
        Ok(())
    }
    fn serialize_u8(self, _: u8) -> Done {
        Ok(())
    }
    fn serialize_u16(self, _: u16) -> Done {
        Ok(())
    }
    fn serialize_u32(self, _: u32) -> Done {
        Ok(())
    }
    fn serialize_u64(self, _: u64) -> Done {
        Ok(())
    }
    fn serialize_u128(self, _: u128) -> Done {
        Ok(())
    }
    fn serialize_char(self, _: char) -> Done {
        Ok(())
    }
    fn serialize_str(self, _: &str) -> Done {
        Ok(())
    }
    fn serialize_bytes(self, _: &[u8]) -> Done {
        Ok(())
    }
    fn serialize_none(self) -> Done {
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Done {
        value.serialize(self)
    }
    fn serialize_unit(self) -> Done {
        Ok(())
    }
    fn serialize_unit_struct(self, _: &'static str) -> Done {
        Ok(())
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> Done {
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(self, _: &'static str, v: &T) -> Done {
        v.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        value: &T,
    ) -> Done {
        self.field(variant, value)
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Self, Never> {
        Ok(self)
    }
    fn serialize_tuple(self, _: usize) -> Result<Self, Never> {
        Ok(self)
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Self, Never> {
        Ok(self)
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        _: usize,
    ) -> Result<Self, Never> {
        self.path.push(variant);
        Ok(self)
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Self, Never> {
        Ok(self)
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Self, Never> {
        Ok(self)
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        _: usize,
    ) -> Result<Self, Never> {
        self.path.push(variant);
        Ok(self)
    }
}

/// Sequences, tuples and tuple structs: each element walked in turn, nothing to name.
macro_rules! walk_elements {
    ($($kind:ident::$element:ident),*) => {$(
        impl ser::$kind for &mut Walk {
            type Ok = ();
            type Error = Never;
            fn $element<T: Serialize + ?Sized>(&mut self, value: &T) -> Done {
                value.serialize(&mut **self)
            }
            fn end(self) -> Done {
                Ok(())
            }
        }
    )*};
}

walk_elements!(
    SerializeSeq::serialize_element,
    SerializeTuple::serialize_element,
    SerializeTupleStruct::serialize_field
);

impl ser::SerializeTupleVariant for &mut Walk {
    type Ok = ();
    type Error = Never;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, value: &T) -> Done {
        value.serialize(&mut **self)
    }
    fn end(self) -> Done {
        self.path.pop();
        Ok(())
    }
}

impl ser::SerializeMap for &mut Walk {
    type Ok = ();
    type Error = Never;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Done {
        key.serialize(&mut **self)
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, value: &T) -> Done {
        value.serialize(&mut **self)
    }
    fn end(self) -> Done {
        Ok(())
    }
}

impl ser::SerializeStruct for &mut Walk {
    type Ok = ();
    type Error = Never;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, key: &'static str, value: &T) -> Done {
        self.field(key, value)
    }
    fn end(self) -> Done {
        Ok(())
    }
}

impl ser::SerializeStructVariant for &mut Walk {
    type Ok = ();
    type Error = Never;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, key: &'static str, value: &T) -> Done {
        self.field(key, value)
    }
    fn end(self) -> Done {
        self.path.pop();
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::first_not_finite;

    #[derive(serde::Serialize)]
    struct Inner {
        ok: f32,
        bad: Option<(f64, f32)>,
    }

    #[derive(serde::Serialize)]
    struct Outer {
        items: Vec<Inner>,
    }

    #[test]
    fn names_the_first_number_not_finite() {
        let fine = Outer {
            items: vec![Inner {
                ok: 1.0,
                bad: Some((2.0, 3.0)),
            }],
        };
        assert_eq!(first_not_finite(&fine), None);
        let nan = Outer {
            items: vec![Inner {
                ok: 1.0,
                bad: Some((2.0, f32::NAN)),
            }],
        };
        assert_eq!(first_not_finite(&nan).as_deref(), Some("items.bad is NaN"));
    }
}
