//! Filled dots painted into an RGBA raster, for particle pictures too dense to
//! draw as one SVG circle each (57 600 particles × 3 panels is 16 MB of SVG):
//! each dot covers the pixels whose centres lie within its radius, later dots
//! over earlier ones as SVG paints them, the rest stays transparent. The raster
//! is written as a PNG data URI that an SVG `<image>` element shows; the same
//! input gives the same bytes.

use base64::Engine;

/// An RGBA image, row-major from the top-left pixel, 4 bytes per pixel.
#[derive(Debug, Clone, PartialEq)]
pub struct Raster {
    pub width: u32,
    pub height: u32,
    pub rgba: Vec<u8>,
}

impl Raster {
    /// A fully transparent raster of `width` × `height` pixels (each at least 1).
    pub fn new(width: u32, height: u32) -> Self {
        let (width, height) = (width.max(1), height.max(1));
        Self { width, height, rgba: vec![0; width as usize * height as usize * 4] }
    }

    /// Paints an opaque disc of radius `r` [px] centred at (`cx`, `cy`) [px from the top-left corner].
    pub fn disc(&mut self, cx: f64, cy: f64, r: f64, rgb: (u8, u8, u8)) {
        if !(cx.is_finite() && cy.is_finite() && r > 0.0) {
            return;
        }
        // pixel (i, j) has its centre at (i + 0.5, j + 0.5)
        let span = |c: f64, n: u32| {
            let lo = (c - r - 0.5).ceil().max(0.0);
            let hi = (c + r - 0.5).floor().min(n as f64 - 1.0);
            (lo as i64, hi as i64)
        };
        let (i0, i1) = span(cx, self.width);
        let (j0, j1) = span(cy, self.height);
        for j in j0..=j1 {
            let dy = j as f64 + 0.5 - cy;
            for i in i0..=i1 {
                let dx = i as f64 + 0.5 - cx;
                if dx * dx + dy * dy <= r * r {
                    let k = (j as usize * self.width as usize + i as usize) * 4;
                    self.rgba[k..k + 4].copy_from_slice(&[rgb.0, rgb.1, rgb.2, u8::MAX]);
                }
            }
        }
    }

    /// The raster as PNG bytes.
    pub fn png(&self) -> Result<Vec<u8>, String> {
        let mut bytes = Vec::new();
        {
            let mut enc = png::Encoder::new(&mut bytes, self.width, self.height);
            enc.set_color(png::ColorType::Rgba);
            enc.set_depth(png::BitDepth::Eight);
            let mut w = enc.write_header().map_err(|e| format!("PNG header: {e}"))?;
            w.write_image_data(&self.rgba).map_err(|e| format!("PNG data: {e}"))?;
            w.finish().map_err(|e| format!("PNG end: {e}"))?;
        }
        Ok(bytes)
    }

    /// The raster as a `data:image/png;base64,…` URI.
    pub fn data_uri(&self) -> Result<String, String> {
        Ok(format!("data:image/png;base64,{}", base64::engine::general_purpose::STANDARD.encode(self.png()?)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn decode(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
        let mut r = png::Decoder::new(std::io::Cursor::new(bytes)).read_info().unwrap();
        let mut buf = vec![0; r.output_buffer_size().unwrap()];
        let info = r.next_frame(&mut buf).unwrap();
        buf.truncate(info.buffer_size());
        (info.width, info.height, buf)
    }

    #[test]
    fn discs_cover_their_pixels_and_later_ones_win() {
        let mut a = Raster::new(10, 6);
        a.disc(2.0, 2.0, 1.0, (255, 0, 0));
        // centres within 1 px of (2, 2): the four pixels (1..=2, 1..=2)
        let lit: Vec<(usize, usize)> =
            (0..6).flat_map(|j| (0..10).map(move |i| (i, j))).filter(|&(i, j)| a.rgba[(j * 10 + i) * 4 + 3] == 255).collect();
        assert_eq!(lit, vec![(1, 1), (2, 1), (1, 2), (2, 2)]);
        a.disc(2.5, 2.5, 0.5, (0, 0, 255));
        assert_eq!(&a.rgba[(2 * 10 + 2) * 4..(2 * 10 + 2) * 4 + 4], &[0, 0, 255, 255]);
        assert_eq!(&a.rgba[(10 + 1) * 4..(10 + 1) * 4 + 4], &[255, 0, 0, 255]);
        // off the raster and non-finite: nothing painted, no panic
        let before = a.clone();
        a.disc(-5.0, 50.0, 2.0, (1, 2, 3));
        a.disc(f64::NAN, 1.0, 2.0, (1, 2, 3));
        assert_eq!(a, before);
    }

    #[test]
    fn png_round_trips_and_is_deterministic() {
        let mut a = Raster::new(7, 5);
        a.disc(3.0, 2.0, 1.6, (31, 119, 180));
        let bytes = a.png().unwrap();
        assert_eq!(decode(&bytes), (7, 5, a.rgba.clone()));
        assert_eq!(bytes, a.png().unwrap());
        let uri = a.data_uri().unwrap();
        assert!(uri.starts_with("data:image/png;base64,iVBORw0KGgo"), "{}", &uri[..40]);
    }

    #[test]
    fn an_empty_size_is_one_pixel() {
        for (w, h) in [(0, 0), (0, 3), (4, 0)] {
            let r = Raster::new(w, h);
            let (dw, dh, _) = decode(&r.png().unwrap());
            assert_eq!((dw, dh), (w.max(1), h.max(1)));
        }
    }
}
