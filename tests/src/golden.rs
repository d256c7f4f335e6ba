//! Golden frames (DESIGN §11): a rendered frame is compared with a blessed one kept in
//! `tests/golden/`.
//!
//! Each golden frame is two files: `<name>.png`, the blessed image, and `<name>.golden`, three
//! lines naming the device it was blessed on, its size and the FNV-1a 64 hash of its pixels:
//!
//! ```text
//! device llvmpipe (LLVM 15.0.6, 256 bits)
//! size 320x240
//! fnv1a64 9f3c0e5b1a2d4c6e
//! ```
//!
//! On the device the frame was blessed on (the reference machine) the comparison is exact: the
//! hash must match, since lavapipe renders bit-identically on the same host. Elsewhere (another
//! driver, another vector width) a small per-pixel tolerance applies: a pixel differs when one
//! of its channels differs by more than [`Tolerance::channel`], and at most
//! [`Tolerance::pixels`] of the pixels may differ. On failure the actual frame and a diff
//! image (differing pixels in red, the rest dimmed) are written beside each other under
//! `target/golden-failures/`, and the message names them. Setting `WALKEDIT_BLESS=1` writes the
//! actual frame as the new golden one instead; nothing is ever re-blessed on its own.

use std::fmt::Write as _;
use std::io;
use std::path::{Path, PathBuf};

use walkedit_engine::render::{read_png, write_png, Image};

/// The environment variable that re-blesses golden frames.
pub const BLESS_VAR: &str = "WALKEDIT_BLESS";

/// How far a frame on another device may stray from the golden one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerance {
    /// The largest difference of one channel (0–255) that still counts as equal.
    pub channel: u8,
    /// The largest fraction of pixels that may differ.
    pub pixels: f64,
}

impl Default for Tolerance {
    /// 8 levels per channel; 0.5% of the pixels (edges rasterised a little differently).
    fn default() -> Self {
        Self {
            channel: 8,
            pixels: 0.005,
        }
    }
}

/// Where golden frames live and where failures go.
#[derive(Clone, Debug)]
pub struct GoldenDir {
    /// The blessed frames.
    pub golden: PathBuf,
    /// Actual and diff images of failed comparisons.
    pub failures: PathBuf,
    /// Whether to bless instead of comparing.
    pub bless: bool,
    /// The tolerance off the reference device.
    pub tolerance: Tolerance,
}

/// The outcome of a comparison that did not fail.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// Bit-identical to the golden frame (on the reference device).
    Exact,
    /// Within the tolerance (on another device); how many pixels differed.
    Tolerated(usize),
    /// Blessed: the frame was written as the new golden one.
    Blessed,
}

/// The FNV-1a 64 hash of `bytes` (the world's state hasher over raw bytes).
#[must_use]
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut hasher = walkedit_ecs::StateHasher::default();
    hasher.write(bytes);
    hasher.finish()
}

/// The record of a golden frame: device, size and hash.
#[derive(Clone, Debug, PartialEq, Eq)]
struct Record {
    /// The device it was blessed on.
    device: String,
    /// Width and height.
    size: (u32, u32),
    /// The pixels' FNV-1a 64 hash.
    hash: u64,
}

impl Record {
    /// The record of `image` rendered on `device`.
    fn of(image: &Image, device: &str) -> Self {
        Self {
            device: device.to_owned(),
            size: (image.width, image.height),
            hash: fnv1a64(&image.pixels),
        }
    }

    /// The file's text.
    fn to_text(&self) -> String {
        format!(
            "device {}\nsize {}x{}\nfnv1a64 {:016x}\n",
            self.device, self.size.0, self.size.1, self.hash
        )
    }

    /// Parses a record file; errors name the file and line.
    fn parse(path: &Path, text: &str) -> Result<Self, String> {
        let mut lines = text.lines().enumerate();
        let mut field = |key: &str| -> Result<String, String> {
            let (number, line) = lines
                .next()
                .ok_or_else(|| format!("{}: ends before `{key}`", path.display()))?;
            line.strip_prefix(key)
                .and_then(|rest| rest.strip_prefix(' '))
                .map(str::to_owned)
                .ok_or_else(|| format!("{}:{}:1: expected `{key} ...`", path.display(), number + 1))
        };
        let device = field("device")?;
        let size = field("size")?;
        let hash = field("fnv1a64")?;
        let bad = |line: usize, what: &str| format!("{}:{line}:1: {what}", path.display());
        let size = size
            .split_once('x')
            .and_then(|(w, h)| Some((w.parse().ok()?, h.parse().ok()?)))
            .ok_or_else(|| bad(2, "size is not WxH"))?;
        let hash = u64::from_str_radix(&hash, 16).map_err(|_| bad(3, "hash is not hex"))?;
        Ok(Self { device, size, hash })
    }
}

impl GoldenDir {
    /// The workspace's golden frames (`tests/golden/`), failures under the target folder
    /// (`CARGO_TARGET_DIR`, else `target/`), blessing when `WALKEDIT_BLESS=1`.
    #[must_use]
    pub fn workspace() -> Self {
        let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
        let target = std::env::var_os("CARGO_TARGET_DIR").map_or_else(
            || manifest.parent().unwrap_or(manifest).join("target"),
            PathBuf::from,
        );
        Self {
            golden: manifest.join("golden"),
            failures: target.join("golden-failures"),
            bless: std::env::var(BLESS_VAR).is_ok_and(|v| v == "1"),
            tolerance: Tolerance::default(),
        }
    }

    /// Compares `image`, rendered on `device`, with the golden frame `name`; blesses it
    /// instead when asked. The error explains the failure and names the images written.
    pub fn check(&self, name: &str, device: &str, image: &Image) -> Result<Outcome, String> {
        let png = self.golden.join(format!("{name}.png"));
        let record_path = self.golden.join(format!("{name}.golden"));
        if self.bless {
            std::fs::create_dir_all(&self.golden).map_err(|e| io_error(&self.golden, &e))?;
            write_png(&png, image).map_err(|e| io_error(&png, &e))?;
            write_atomically(&record_path, &Record::of(image, device).to_text())
                .map_err(|e| io_error(&record_path, &e))?;
            return Ok(Outcome::Blessed);
        }
        let text = match std::fs::read_to_string(&record_path) {
            Ok(text) => text,
            Err(e) if e.kind() == io::ErrorKind::NotFound => {
                let actual = self.write_failure(name, image, None)?;
                return Err(format!(
                    "no golden frame {}; the frame is at {}; run with {BLESS_VAR}=1 to bless it",
                    record_path.display(),
                    actual
                ));
            }
            Err(e) => return Err(io_error(&record_path, &e)),
        };
        let record = Record::parse(&record_path, &text)?;
        let size = (image.width, image.height);
        if record.size != size {
            let actual = self.write_failure(name, image, None)?;
            return Err(format!(
                "{name}: the frame is {}x{}, the golden frame {}x{}; actual: {actual}",
                size.0, size.1, record.size.0, record.size.1
            ));
        }
        let hash = fnv1a64(&image.pixels);
        if record.device == device && record.hash == hash {
            return Ok(Outcome::Exact);
        }
        let golden = read_png(&png).map_err(|e| io_error(&png, &e))?;
        if (golden.width, golden.height) != size || fnv1a64(&golden.pixels) != record.hash {
            return Err(format!(
                "{} does not match its record {}: re-bless with {BLESS_VAR}=1",
                png.display(),
                record_path.display()
            ));
        }
        let differing = differing_pixels(&golden, image, self.tolerance.channel);
        let allowed = (self.tolerance.pixels * f64::from(size.0) * f64::from(size.1)) as usize;
        let reason = if record.device == device {
            Some(format!(
                "not bit-identical on the reference device {device:?} ({differing} pixels differ by more than {})",
                self.tolerance.channel
            ))
        } else if differing > allowed {
            Some(format!(
                "{differing} pixels differ by more than {} (at most {allowed} may; blessed on {:?}, rendered on {device:?})",
                self.tolerance.channel, record.device
            ))
        } else {
            None
        };
        match reason {
            None => Ok(Outcome::Tolerated(differing)),
            Some(reason) => {
                let written = self.write_failure(name, image, Some(&golden))?;
                Err(format!(
                    "{name}: {reason}; golden: {}; {written}; re-bless with {BLESS_VAR}=1 if the change is intended",
                    png.display()
                ))
            }
        }
    }

    /// Writes the actual frame (and the diff against `golden`); says where.
    fn write_failure(
        &self,
        name: &str,
        image: &Image,
        golden: Option<&Image>,
    ) -> Result<String, String> {
        std::fs::create_dir_all(&self.failures).map_err(|e| io_error(&self.failures, &e))?;
        let actual = self.failures.join(format!("{name}.actual.png"));
        write_png(&actual, image).map_err(|e| io_error(&actual, &e))?;
        let mut said = format!("actual: {}", actual.display());
        if let Some(golden) = golden {
            let diff_path = self.failures.join(format!("{name}.diff.png"));
            let diff = diff_image(golden, image, self.tolerance.channel);
            write_png(&diff_path, &diff).map_err(|e| io_error(&diff_path, &e))?;
            let _ = write!(said, "; diff: {}", diff_path.display());
        }
        Ok(said)
    }
}

/// Compares with the workspace's golden frame `name` and panics with the explanation when it
/// does not match (the form tests use).
///
/// # Panics
///
/// When the frame does not match, or the golden files cannot be read or written.
pub fn assert_golden(name: &str, device: &str, image: &Image) -> Outcome {
    GoldenDir::workspace()
        .check(name, device, image)
        .unwrap_or_else(|message| panic!("golden frame {message}"))
}

/// The number of pixels where some channel differs by more than `channel`.
#[must_use]
pub fn differing_pixels(a: &Image, b: &Image, channel: u8) -> usize {
    a.pixels
        .chunks_exact(4)
        .zip(b.pixels.chunks_exact(4))
        .filter(|(p, q)| p.iter().zip(*q).any(|(x, y)| x.abs_diff(*y) > channel))
        .count()
}

/// Differing pixels in red (brighter for larger differences), the others as a dimmed grey of
/// the actual frame.
#[must_use]
pub fn diff_image(golden: &Image, actual: &Image, channel: u8) -> Image {
    let pixels = golden
        .pixels
        .chunks_exact(4)
        .zip(actual.pixels.chunks_exact(4))
        .flat_map(|(g, a)| {
            let worst = g
                .iter()
                .zip(a)
                .map(|(x, y)| x.abs_diff(*y))
                .max()
                .unwrap_or(0);
            if worst > channel {
                [128 + worst / 2, 0, 0, 255]
            } else {
                let grey = ((u16::from(a[0]) + u16::from(a[1]) + u16::from(a[2])) / 9) as u8;
                [grey, grey, grey, 255]
            }
        })
        .collect();
    Image {
        width: actual.width,
        height: actual.height,
        pixels,
    }
}

/// `path: error` as a message.
fn io_error(path: &Path, error: &io::Error) -> String {
    format!("{}: {error}", path.display())
}

/// Writes `text` to `path` through a temporary file and a rename.
fn write_atomically(path: &Path, text: &str) -> io::Result<()> {
    let temp = path.with_extension(format!("golden.{}.tmp", std::process::id()));
    let written = std::fs::write(&temp, text).and_then(|()| std::fs::rename(&temp, path));
    if written.is_err() {
        let _ = std::fs::remove_file(&temp);
    }
    written
}

#[cfg(test)]
mod tests {
    use super::*;

    fn image(fill: u8) -> Image {
        Image {
            width: 20,
            height: 10,
            pixels: vec![fill; 20 * 10 * 4],
        }
    }

    fn dir(name: &str, bless: bool) -> GoldenDir {
        let root =
            std::env::temp_dir().join(format!("walkedit-golden-{name}-{}", std::process::id()));
        GoldenDir {
            golden: root.join("golden"),
            failures: root.join("failures"),
            bless,
            tolerance: Tolerance::default(),
        }
    }

    #[test]
    fn bless_then_exact_match_on_the_same_device() {
        let d = dir("exact", true);
        assert_eq!(d.check("f", "dev A", &image(100)), Ok(Outcome::Blessed));
        let d = GoldenDir { bless: false, ..d };
        assert_eq!(d.check("f", "dev A", &image(100)), Ok(Outcome::Exact));
        // One channel off by one is a failure on the reference device, with a diff image.
        let mut off = image(100);
        off.pixels[5] = 101;
        let err = d.check("f", "dev A", &off).unwrap_err();
        assert!(err.contains("not bit-identical"), "{err}");
        assert!(d.failures.join("f.diff.png").exists());
        assert!(d.failures.join("f.actual.png").exists());
        // Elsewhere the same frame is tolerated.
        assert_eq!(d.check("f", "dev B", &off), Ok(Outcome::Tolerated(0)));
        std::fs::remove_dir_all(d.golden.parent().unwrap()).unwrap();
    }

    #[test]
    fn tolerance_counts_pixels_off_the_reference_device() {
        let d = dir("tolerance", true);
        d.check("f", "dev A", &image(100)).unwrap();
        let d = GoldenDir { bless: false, ..d };
        // 200 pixels; 0.5% allows one to differ.
        let mut one = image(100);
        one.pixels[0] = 200;
        assert_eq!(d.check("f", "dev B", &one), Ok(Outcome::Tolerated(1)));
        let mut two = one.clone();
        two.pixels[4] = 0;
        let err = d.check("f", "dev B", &two).unwrap_err();
        assert!(err.contains("2 pixels differ"), "{err}");
        std::fs::remove_dir_all(d.golden.parent().unwrap()).unwrap();
    }

    #[test]
    fn a_missing_golden_frame_says_how_to_bless() {
        let d = dir("missing", false);
        let err = d.check("nothing", "dev", &image(1)).unwrap_err();
        assert!(err.contains(BLESS_VAR), "{err}");
        assert!(d.failures.join("nothing.actual.png").exists());
        assert!(!d.golden.join("nothing.png").exists());
        std::fs::remove_dir_all(d.failures.parent().unwrap()).unwrap();
    }

    #[test]
    fn a_size_change_fails_and_a_bad_record_names_its_line() {
        let d = dir("size", true);
        d.check("f", "dev", &image(1)).unwrap();
        let d = GoldenDir { bless: false, ..d };
        let small = Image {
            width: 2,
            height: 2,
            pixels: vec![1; 16],
        };
        assert!(d.check("f", "dev", &small).unwrap_err().contains("2x2"));
        std::fs::write(
            d.golden.join("f.golden"),
            "device dev\nsize big\nfnv1a64 0\n",
        )
        .unwrap();
        let err = d.check("f", "dev", &image(1)).unwrap_err();
        assert!(err.contains("f.golden:2:1"), "{err}");
        std::fs::remove_dir_all(d.golden.parent().unwrap()).unwrap();
    }

    #[test]
    fn fnv_matches_the_reference_values() {
        assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
    }
}
