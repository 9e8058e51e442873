//! PNG files of RGB images with the `png` crate: [`encode_rgb`] and its data URL
//! ([`data_url_rgb`]), used to embed heatmaps in the SVG figure and to write PNGs natively.
//!
//! Rows are filtered with PNG's "Sub" filter: a heatmap is mostly runs of equal or slowly
//! changing pixels, so the differences are mostly zero and deflate well.

use base64::Engine;

/// Encodes an RGB image (`3 * width * height` bytes, rows from the top) as a PNG file.
/// A buffer too short for the size gives the image with its missing pixels black; an image
/// without pixels (a zero side), which PNG cannot hold, gives no bytes.
pub fn encode_rgb(rgb: &[u8], width: u32, height: u32) -> Vec<u8> {
    let n = 3 * width as usize * height as usize;
    let mut pixels = rgb[..n.min(rgb.len())].to_vec();
    pixels.resize(n, 0);
    let mut out = Vec::with_capacity(n / 4 + 64);
    let mut encoder = png::Encoder::new(&mut out, width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_compression(png::Compression::High);
    encoder.set_filter(png::Filter::Sub);
    let written = encoder
        .write_header()
        .and_then(|mut w| w.write_image_data(&pixels));
    match written {
        Ok(()) => out,
        Err(_) => Vec::new(),
    }
}

/// `data:image/png;base64,...` of [`encode_rgb`].
pub fn data_url_rgb(rgb: &[u8], width: u32, height: u32) -> String {
    let png = encode_rgb(rgb, width, height);
    let mut s = String::from("data:image/png;base64,");
    base64::engine::general_purpose::STANDARD.encode_string(png, &mut s);
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn decode(png: &[u8]) -> (png::OutputInfo, Vec<u8>) {
        let mut reader = png::Decoder::new(std::io::Cursor::new(png))
            .read_info()
            .unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        buf.truncate(info.buffer_size());
        (info, buf)
    }

    #[test]
    fn decodes_back() {
        let rgb: Vec<u8> = (0..2 * 3 * 3).map(|i| (i * 13) as u8).collect();
        let png = encode_rgb(&rgb, 3, 2);
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
        let (info, back) = decode(&png);
        assert_eq!((info.width, info.height), (3, 2));
        assert_eq!(info.color_type, png::ColorType::Rgb);
        assert_eq!(back, rgb);
    }

    #[test]
    fn a_short_buffer_is_padded_black_and_no_pixels_give_no_bytes() {
        let (_, back) = decode(&encode_rgb(&[255, 1, 2], 2, 1));
        assert_eq!(back, [255, 1, 2, 0, 0, 0]);
        assert!(encode_rgb(&[], 0, 5).is_empty());
    }
}
