//! Checks shared by the rendering tests: PNG decoding and a minimal XML well-formedness check.

#![allow(dead_code)]

use std::collections::HashSet;
use std::path::Path;

use nao_cpg_plots::Size;

/// What a decoded PNG shows.
pub struct PngSummary {
    pub width: u32,
    pub height: u32,
    /// Distinct RGB colours.
    pub colours: usize,
    /// Pixels that are not white.
    pub inked: usize,
    /// Dark pixels (all channels below 100) in the leftmost 40 px columns, where only the
    /// y axis description is drawn: text, rasterised.
    pub dark_left_strip: usize,
}

/// The width and height in a PNG's IHDR chunk, read from the bytes.
pub fn ihdr_size(bytes: &[u8]) -> (u32, u32) {
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    assert_eq!(&bytes[12..16], b"IHDR", "first chunk is IHDR");
    let be = |at: usize| u32::from_be_bytes(bytes[at..at + 4].try_into().unwrap());
    (be(16), be(20))
}

pub fn read_png(path: &Path) -> PngSummary {
    let bytes = std::fs::read(path).expect("PNG written");
    let (width, height) = ihdr_size(&bytes);
    let mut decoder = png::Decoder::new(bytes.as_slice());
    decoder.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut reader = decoder.read_info().expect("PNG header decodes");
    let mut buf = vec![0; reader.output_buffer_size()];
    let frame = reader.next_frame(&mut buf).expect("PNG data decodes");
    assert_eq!((frame.width, frame.height), (width, height));
    let channels = frame.color_type.samples();
    assert!(channels >= 3, "colour image");
    let mut colours = HashSet::new();
    let (mut inked, mut dark_left_strip) = (0, 0);
    for (i, px) in buf[..frame.buffer_size()]
        .chunks_exact(channels)
        .enumerate()
    {
        let rgb = (px[0], px[1], px[2]);
        colours.insert(rgb);
        if rgb != (255, 255, 255) {
            inked += 1;
        }
        if (i as u32 % width) < 40 && px[..3].iter().all(|&c| c < 100) {
            dark_left_strip += 1;
        }
    }
    PngSummary {
        width,
        height,
        colours: colours.len(),
        inked,
        dark_left_strip,
    }
}

/// Asserts the PNG at `path` has `size`, is far from blank, and shows rasterised text.
pub fn assert_png(path: &Path, size: Size) {
    let png = read_png(path);
    assert_eq!((png.width, png.height), (size.width, size.height));
    assert!(png.colours > 20, "only {} distinct colours", png.colours);
    let total = (size.width * size.height) as usize;
    assert!(
        png.inked > total / 100,
        "only {} of {total} pixels inked",
        png.inked
    );
    assert!(
        png.dark_left_strip > 30,
        "no y axis text: {} dark pixels",
        png.dark_left_strip
    );
}

/// Asserts the SVG at `path` is well-formed, has `size`, and holds each of `texts` as text.
pub fn assert_svg(path: &Path, size: Size, texts: &[&str]) {
    let svg = std::fs::read_to_string(path).expect("SVG written");
    assert_well_formed(&svg);
    let root = svg[svg.find("<svg").expect("an <svg> element")..]
        .split('>')
        .next()
        .unwrap();
    assert!(
        root.contains(&format!("width=\"{}\"", size.width)),
        "{root}"
    );
    assert!(
        root.contains(&format!("height=\"{}\"", size.height)),
        "{root}"
    );
    let shown = svg_texts(&svg);
    for text in texts {
        assert!(
            shown.iter().any(|s| s == text),
            "SVG lacks text {text:?}; has {shown:?}"
        );
    }
}

/// The trimmed contents of every `<text>` element.
pub fn svg_texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let body = &t[t.find('>')? + 1..];
            Some(body[..body.find("</text>")?].trim().to_owned())
        })
        .collect()
}

/// Every tag closes in order; declarations, comments and self-closing tags are skipped.
fn assert_well_formed(xml: &str) {
    let mut open: Vec<&str> = Vec::new();
    let mut rest = xml;
    while let Some(start) = rest.find('<') {
        let end = start + rest[start..].find('>').expect("unterminated tag");
        let tag = &rest[start + 1..end];
        rest = &rest[end + 1..];
        if tag.starts_with('?') || tag.starts_with('!') || tag.ends_with('/') {
            continue;
        }
        let name = |t: &'_ str| {
            t.split(|c: char| c.is_whitespace())
                .next()
                .unwrap()
                .to_owned()
        };
        if let Some(closing) = tag.strip_prefix('/') {
            assert_eq!(
                open.pop().map(name),
                Some(name(closing)),
                "mismatched </{closing}>"
            );
        } else {
            open.push(tag);
        }
    }
    assert!(open.is_empty(), "unclosed elements: {open:?}");
    assert!(!xml.contains("<svg") || xml.trim_end().ends_with("</svg>"));
}

/// `n` instants 10 ms apart.
pub fn time(n: usize) -> Vec<f64> {
    (0..n).map(|k| k as f64 * 0.01).collect()
}

/// A sine of period 1 s over `time`.
pub fn sine(time: &[f64], amplitude: f64, phase: f64) -> Vec<f64> {
    time.iter()
        .map(|t| amplitude * (std::f64::consts::TAU * t + phase).sin())
        .collect()
}
