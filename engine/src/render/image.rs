//! [`Image`]: a frame read back from the GPU, and writing it to a PNG file.

use std::io::{self, BufWriter, Write as _};
use std::path::Path;

/// An RGBA8 image: sRGB-encoded, tightly packed, rows top to bottom.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width * height * 4` bytes.
    pub pixels: Vec<u8>,
}

impl Image {
    /// The RGBA of pixel (`x`, `y`), `y` counted from the top.
    ///
    /// # Panics
    ///
    /// If the pixel lies outside the image.
    #[must_use]
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        assert!(
            x < self.width && y < self.height,
            "pixel ({x}, {y}) outside the image"
        );
        let at = (y as usize * self.width as usize + x as usize) * 4;
        [
            self.pixels[at],
            self.pixels[at + 1],
            self.pixels[at + 2],
            self.pixels[at + 3],
        ]
    }
}

/// Writes `image` to `path` as an 8-bit RGBA PNG, atomically: into a temporary file beside
/// it, then renamed over `path`, so a reader never sees half a file.
pub fn write_png(path: &Path, image: &Image) -> io::Result<()> {
    let expected = image.width as usize * image.height as usize * 4;
    if image.pixels.len() != expected {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!(
                "{}x{} image has {} bytes, not {expected}",
                image.width,
                image.height,
                image.pixels.len()
            ),
        ));
    }
    let file_name = path.file_name().ok_or_else(|| {
        io::Error::new(
            io::ErrorKind::InvalidInput,
            format!("{} names no file", path.display()),
        )
    })?;
    let mut temp_name = std::ffi::OsString::from(".");
    temp_name.push(file_name);
    temp_name.push(format!(".{}.tmp", std::process::id()));
    let temp = path.with_file_name(temp_name);
    let written = write_png_file(&temp, image).and_then(|()| std::fs::rename(&temp, path));
    if written.is_err() {
        let _ = std::fs::remove_file(&temp);
    }
    written
}

/// Writes the PNG to `path` directly and syncs it.
fn write_png_file(path: &Path, image: &Image) -> io::Result<()> {
    let file = std::fs::File::create(path)?;
    let mut out = BufWriter::new(file);
    {
        let mut encoder = png::Encoder::new(&mut out, image.width, image.height);
        encoder.set_color(png::ColorType::Rgba);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
        let mut writer = encoder.write_header().map_err(io::Error::other)?;
        writer
            .write_image_data(&image.pixels)
            .map_err(io::Error::other)?;
        writer.finish().map_err(io::Error::other)?;
    }
    out.flush()?;
    out.into_inner().map_err(|e| e.into_error())?.sync_all()
}

/// Reads an 8-bit RGBA PNG (what [`write_png`] writes); other colour types and depths are an
/// `InvalidData` error naming the file.
pub fn read_png(path: &Path) -> io::Result<Image> {
    let named = |what: String| {
        io::Error::new(
            io::ErrorKind::InvalidData,
            format!("{}: {what}", path.display()),
        )
    };
    let decoder = png::Decoder::new(io::BufReader::new(std::fs::File::open(path)?));
    let mut reader = decoder.read_info().map_err(|e| named(e.to_string()))?;
    let mut pixels = vec![0; reader.output_buffer_size()];
    let info = reader
        .next_frame(&mut pixels)
        .map_err(|e| named(e.to_string()))?;
    if info.color_type != png::ColorType::Rgba || info.bit_depth != png::BitDepth::Eight {
        return Err(named(format!(
            "{:?} {:?} PNG, not 8-bit RGBA",
            info.bit_depth, info.color_type
        )));
    }
    pixels.truncate(info.buffer_size());
    Ok(Image {
        width: info.width,
        height: info.height,
        pixels,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn png_round_trips_and_leaves_no_temporary_file() {
        let dir = std::env::temp_dir().join(format!("walkedit-png-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("frame.png");
        let image = Image {
            width: 3,
            height: 2,
            pixels: (0..24).map(|i| i * 10).collect(),
        };
        write_png(&path, &image).unwrap();
        assert_eq!(read_png(&path).unwrap(), image);
        assert_eq!(image.pixel(2, 1), [200, 210, 220, 230]);
        let names: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("frame.png")]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn wrong_pixel_count_is_an_error() {
        let image = Image {
            width: 2,
            height: 2,
            pixels: vec![0; 15],
        };
        let err = write_png(Path::new("/tmp/never-written.png"), &image).unwrap_err();
        assert_eq!(err.kind(), io::ErrorKind::InvalidInput);
        assert!(!Path::new("/tmp/never-written.png").exists());
    }
}
