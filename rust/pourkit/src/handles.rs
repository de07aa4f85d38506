//! Copy handles to what the world owns. A handle is an index plus a generation, so an id kept
//! after its tap was removed is refused instead of silently naming a newer tap.

use core::fmt;

slotmap::new_key_type! {
    /// A tap (a source of liquid) in a [`World`](crate::World).
    pub struct TapId;
    /// A container (a rigid body with a cavity that holds liquid) in a [`World`](crate::World).
    pub struct ContainerId;
}

macro_rules! handle_bits {
    ($name:ident) => {
        impl $name {
            /// The handle as one integer (index and generation), stable while it lives.
            #[must_use]
            pub fn to_bits(self) -> u64 {
                slotmap::Key::data(&self).as_ffi()
            }

            /// The handle back from `to_bits`. Any integer is accepted; one that names
            /// nothing in the world is refused by the world's methods.
            #[must_use]
            pub fn from_bits(bits: u64) -> Self {
                slotmap::KeyData::from_ffi(bits).into()
            }
        }

        impl fmt::Display for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write!(f, "{}({})", stringify!($name), self.to_bits())
            }
        }
    };
}

handle_bits!(TapId);
handle_bits!(ContainerId);

/// One unbroken piece of falling liquid. Ids grow with creation and are never reused, so a
/// segment that splits keeps its id on the piece still fed by its outlet.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize, serde::Deserialize,
)]
pub struct SegmentId(pub u64);

impl fmt::Display for SegmentId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "SegmentId({})", self.0)
    }
}
