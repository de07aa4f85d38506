//! [`RenderError`]: what can go wrong between a scene and a PNG.

use std::fmt;

/// An error of the renderer.
#[derive(Debug)]
pub enum RenderError {
    /// No graphics adapter at all, not even a software one; the message says what to install.
    NoAdapter(String),
    /// The device could not be opened, or a render or read-back failed (including a bad image
    /// size).
    Device(String),
    /// A file could not be written.
    Io(std::io::Error),
    /// The PNG encoder (or decoder) refused the image.
    Png(String),
}

impl fmt::Display for RenderError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NoAdapter(message) => write!(f, "no graphics adapter: {message}"),
            Self::Device(message) => write!(f, "graphics device error: {message}"),
            Self::Io(error) => write!(f, "i/o error: {error}"),
            Self::Png(message) => write!(f, "png error: {message}"),
        }
    }
}

impl std::error::Error for RenderError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Io(error) => Some(error),
            _ => None,
        }
    }
}

impl From<std::io::Error> for RenderError {
    fn from(error: std::io::Error) -> Self {
        Self::Io(error)
    }
}

impl From<png::EncodingError> for RenderError {
    fn from(error: png::EncodingError) -> Self {
        match error {
            png::EncodingError::IoError(error) => Self::Io(error),
            other => Self::Png(other.to_string()),
        }
    }
}
