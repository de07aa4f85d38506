//! [`Image`]: the rendered RGBA8 pixels, and PNG writing.

use std::io::BufWriter;
use std::path::Path;

use crate::error::RenderError;

/// An 8-bit RGBA image: sRGB-encoded colour, straight (not premultiplied) alpha.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Image {
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// Pixels as R, G, B, A bytes, rows tightly packed (`4 × width` bytes), top row first.
    pub rgba: Vec<u8>,
}

impl Image {
    /// The pixel at column `x`, row `y` (from the top).
    ///
    /// # Panics
    /// If `x >= width` or `y >= height`, like slice indexing.
    #[must_use]
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        assert!(
            x < self.width && y < self.height,
            "pixel ({x}, {y}) outside a {}×{} image",
            self.width,
            self.height
        );
        let i = 4 * (y as usize * self.width as usize + x as usize);
        [
            self.rgba[i],
            self.rgba[i + 1],
            self.rgba[i + 2],
            self.rgba[i + 3],
        ]
    }

    /// Writes the image as an 8-bit RGBA PNG (sRGB).
    ///
    /// # Errors
    /// [`RenderError::Io`] if the file cannot be created or written; [`RenderError::Png`] if
    /// `rgba` does not hold `4 × width × height` bytes or the encoder refuses the image.
    pub fn save_png(&self, path: &Path) -> Result<(), RenderError> {
        let expected = 4 * self.width as usize * self.height as usize;
        if self.rgba.len() != expected {
            return Err(RenderError::Png(format!(
                "{} bytes of pixels for a {}×{} RGBA image, which needs {expected}",
                self.rgba.len(),
                self.width,
                self.height
            )));
        }
        let file = std::fs::File::create(path)?;
        let mut encoder = png::Encoder::new(BufWriter::new(file), self.width, self.height);
        encoder.set_color(png::ColorType::Rgba);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
        let mut writer = encoder.write_header()?;
        writer.write_image_data(&self.rgba)?;
        writer.finish()?;
        Ok(())
    }
}
