//! The one image comparator of the renderer's tests (`tests/e2e/image.mjs` is its twin for the
//! browser specs): a pixel differs when its largest RGB channel difference exceeds a tolerance;
//! an image is judged by the share of differing pixels. On a failed comparison the native tests
//! write a difference image (|a − b| per channel, ×4, opaque) next to the actual one.

/// How two RGBA8 images of the same size differ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Diff {
    /// Pixels whose largest RGB channel difference exceeds the tolerance.
    pub differing: usize,
    /// The largest channel difference anywhere.
    pub max_channel: u8,
    /// Pixels compared.
    pub total: usize,
}

impl Diff {
    /// Share of differing pixels, 0–1.
    pub fn fraction(&self) -> f64 {
        self.differing as f64 / self.total.max(1) as f64
    }
}

fn channel_diff(p: &[u8], q: &[u8]) -> u8 {
    (0..3).map(|k| p[k].abs_diff(q[k])).max().unwrap_or(0)
}

/// Compares RGBA8 images `a` and `b` pixel by pixel.
pub fn compare(a: &[u8], b: &[u8], channel_tolerance: u8) -> Diff {
    assert_eq!(a.len(), b.len(), "images of different sizes");
    let mut diff = Diff {
        differing: 0,
        max_channel: 0,
        total: a.len() / 4,
    };
    for (p, q) in a.chunks(4).zip(b.chunks(4)) {
        let d = channel_diff(p, q);
        diff.max_channel = diff.max_channel.max(d);
        if d > channel_tolerance {
            diff.differing += 1;
        }
    }
    diff
}

/// Compares `a` with a plain image of its top-left (background) pixel: what was drawn.
pub fn foreground(a: &[u8], channel_tolerance: u8) -> Diff {
    let bg: Vec<u8> = a[..4].iter().copied().cycle().take(a.len()).collect();
    compare(a, &bg, channel_tolerance)
}

/// |a − b| per channel, brightened ×4, opaque: where two images differ.
pub fn difference_image(a: &[u8], b: &[u8]) -> Vec<u8> {
    a.chunks(4)
        .zip(b.chunks(4))
        .flat_map(|(p, q)| {
            let d = |k: usize| p[k].abs_diff(q[k]).saturating_mul(4);
            [d(0), d(1), d(2), 255]
        })
        .collect()
}

/// An RGBA8 PNG's pixels and size.
pub fn decode_png(bytes: &[u8]) -> Result<(Vec<u8>, u32, u32), String> {
    let mut reader = png::Decoder::new(std::io::Cursor::new(bytes))
        .read_info()
        .map_err(|e| e.to_string())?;
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).map_err(|e| e.to_string())?;
    if (info.color_type, info.bit_depth) != (png::ColorType::Rgba, png::BitDepth::Eight) {
        return Err(format!("expected RGBA8, got {info:?}"));
    }
    buf.truncate(info.buffer_size());
    Ok((buf, info.width, info.height))
}

/// Writes RGBA8 pixels as a PNG file.
#[cfg(not(target_family = "wasm"))]
pub fn write_png(path: &std::path::Path, rgba: &[u8], width: u32, height: u32) {
    let file =
        std::fs::File::create(path).unwrap_or_else(|e| panic!("create {}: {e}", path.display()));
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), width, height);
    enc.set_color(png::ColorType::Rgba);
    enc.set_depth(png::BitDepth::Eight);
    let mut w = enc.write_header().expect("png header");
    w.write_image_data(rgba).expect("png data");
}
