//! Every plot the command line draws — `oscillator --plot` (Fig. 2), `network --plot` (joint
//! targets), `walk --plot` (Fig. 7 and the torso's path) — is a valid PNG or SVG of the size
//! asked for with --plot-size, with something drawn on it.

mod common;

use std::path::Path;

use common::ok;

/// Decodes a PNG fully (every chunk's CRC and the zlib stream checked by the `png` crate) after
/// checking its signature and IHDR by hand; returns its size and the share of non-white pixels.
fn check_png(path: &Path) -> (u32, u32, f64) {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(
        &bytes[..8],
        b"\x89PNG\r\n\x1a\n",
        "{}: PNG signature",
        path.display()
    );
    assert_eq!(&bytes[12..16], b"IHDR", "{}: IHDR first", path.display());
    let be = |at: usize| u32::from_be_bytes(bytes[at..at + 4].try_into().unwrap());
    let (width, height) = (be(16), be(20));

    let decoder = png::Decoder::new(std::io::Cursor::new(&bytes));
    let mut reader = decoder.read_info().expect("a valid PNG header");
    let mut pixels = vec![0; reader.output_buffer_size()];
    let frame = reader
        .next_frame(&mut pixels)
        .expect("valid PNG image data");
    assert_eq!((frame.width, frame.height), (width, height));
    let channels = frame.color_type.samples();
    assert!(channels >= 3, "{:?}", frame.color_type);
    let pixels = &pixels[..frame.buffer_size()];
    let inked = pixels
        .chunks(channels)
        .filter(|p| p[..3].iter().any(|&c| c < 200))
        .count();
    let share = inked as f64 / f64::from(width * height);
    (width, height, share)
}

/// Checks that `path` is an SVG document whose root has the given width and height; returns it.
fn check_svg(path: &Path, width: u32, height: u32) -> String {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let body = text.trim_start();
    let body = match body.strip_prefix("<?xml") {
        Some(rest) => rest[rest.find("?>").expect("an XML declaration ends") + 2..].trim_start(),
        None => body,
    };
    assert!(body.starts_with("<svg"), "{}: no <svg root", path.display());
    let root = &body[..body.find('>').expect("the root tag closes")];
    let attr = |name: &str| -> String {
        let key = format!(" {name}=\"");
        let at = root
            .find(&key)
            .unwrap_or_else(|| panic!("{}: no {name} in {root}", path.display()))
            + key.len();
        root[at..at + root[at..].find('"').unwrap()].to_owned()
    };
    assert_eq!(attr("width"), width.to_string(), "{root}");
    assert_eq!(attr("height"), height.to_string(), "{root}");
    assert!(
        text.trim_end().ends_with("</svg>"),
        "{}: not closed",
        path.display()
    );
    // Balanced: as many elements opened as closed or self-closed.
    let opened =
        text.matches('<').count() - text.matches("</").count() - text.matches("<?").count();
    let closed = text.matches("</").count() + text.matches("/>").count();
    assert_eq!(opened, closed, "{}: unbalanced elements", path.display());
    assert!(text.contains("<text"), "{}: no text", path.display());
    assert!(
        text.contains("<polyline") || text.contains("<path"),
        "{}: no lines",
        path.display()
    );
    text
}

fn check_png_size(path: &Path, width: u32, height: u32) {
    let (w, h, inked) = check_png(path);
    assert_eq!((w, h), (width, height), "{}", path.display());
    assert!(
        (0.01..0.6).contains(&inked),
        "{}: {:.1}% of the pixels drawn on",
        path.display(),
        100.0 * inked
    );
}

#[test]
fn oscillator_plots_fig_2_without_a_csv() {
    let dir = tempfile::tempdir().unwrap();
    for (file, size) in [("fig2.png", (800, 400)), ("fig2.SVG", (1000, 500))] {
        let size_arg = format!("{}x{}", size.0, size.1);
        let stdout = ok(
            dir.path(),
            &[
                "oscillator",
                "--kf",
                "0.2",
                "--seconds",
                "3",
                "--plot",
                file,
                "--plot-size",
                &size_arg,
            ],
        );
        assert!(stdout.is_empty(), "no CSV asked for: {stdout}");
        let path = dir.path().join(file);
        if file.ends_with("png") {
            check_png_size(&path, size.0, size.1);
        } else {
            let svg = check_svg(&path, size.0, size.1);
            for label in ["u1", "v2"] {
                assert!(svg.contains(label), "no {label} in the legend");
            }
        }
    }
}

#[test]
fn network_plots_the_joint_targets_and_keeps_its_csv() {
    let dir = tempfile::tempdir().unwrap();
    let alone = ok(
        dir.path(),
        &["network", "--seconds", "2", "--dt", "0.002", "--csv", "-"],
    );
    let with_plot = ok(
        dir.path(),
        &[
            "network",
            "--seconds",
            "2",
            "--dt",
            "0.002",
            "--csv",
            "-",
            "--plot",
            "targets.svg",
            "--plot-size",
            "700x900",
        ],
    );
    assert_eq!(alone, with_plot, "--plot leaves the CSV as it was");
    let svg = check_svg(&dir.path().join("targets.svg"), 700, 900);
    for name in ["LHipPitch", "RHipRoll", "LShoulderPitch", "Arms"] {
        assert!(svg.contains(name), "no {name} in the joint-target plot");
    }
    ok(
        dir.path(),
        &["network", "--seconds", "2", "--plot", "targets.png"],
    );
    check_png_size(&dir.path().join("targets.png"), 900, 600);
}

#[test]
fn a_long_series_is_plotted_from_a_thinned_sample() {
    // 100 001 samples; the plot is drawn from at most 4 000 of them, so the SVG stays small.
    let dir = tempfile::tempdir().unwrap();
    ok(
        dir.path(),
        &["oscillator", "--seconds", "100", "--plot", "long.svg"],
    );
    let len = std::fs::metadata(dir.path().join("long.svg"))
        .unwrap()
        .len();
    assert!(len < 2_000_000, "{len} bytes");
    check_svg(&dir.path().join("long.svg"), 900, 600);
}

#[test]
fn walk_plots_the_phase_resets_and_the_torso_path() {
    let dir = tempfile::tempdir().unwrap();
    let v: serde_json::Value = serde_json::from_str(&ok(
        dir.path(),
        &[
            "walk",
            "--seconds",
            "4",
            "--obstacles",
            "3",
            "--seed",
            "7",
            "--plot",
            "plots/walk",
            "--plot-size",
            "640x480",
            "--json",
        ],
    ))
    .unwrap();
    let plots = dir.path().join("plots/walk");
    let listed: Vec<&str> = v["plots"]
        .as_array()
        .expect("the plots listed in the JSON")
        .iter()
        .map(|p| p.as_str().unwrap())
        .collect();
    assert_eq!(listed.len(), 4, "{listed:?}");
    for name in ["phase_reset", "torso_path"] {
        let png = plots.join(format!("{name}.png"));
        let svg = plots.join(format!("{name}.svg"));
        assert!(
            listed
                .iter()
                .any(|p| Path::new(p).ends_with(format!("{name}.png")))
        );
        check_png_size(&png, 640, 480);
        let text = check_svg(&svg, 640, 480);
        if name == "phase_reset" && v["phase_resets"].as_u64().unwrap() > 0 {
            assert!(text.contains("reset instant"), "the resets are marked");
        }
        if name == "torso_path" {
            assert!(
                ["round", "triangular", "rectangular"]
                    .iter()
                    .any(|shape| text.contains(shape)),
                "no obstacle labelled in the torso path"
            );
        }
    }
}

#[test]
fn bad_plot_arguments_are_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("file"), "").unwrap();
    let cases: [(&[&str], &str); 7] = [
        (&["oscillator", "--plot", "fig2.jpg"], ".png or .svg"),
        (
            &["oscillator", "--plot", "x.png", "--plot-size", "0x10"],
            "--plot-size",
        ),
        (
            &["oscillator", "--plot", "x.png", "--plot-size", "big"],
            "WIDTHxHEIGHT",
        ),
        (&["network", "--plot", "no/such/dir/x.png"], "no/such/dir"),
        (&["oscillator"], "--csv"),
        (
            &["walk", "--seconds", "0.2", "--plot", "file"],
            "plot folder",
        ),
        (
            &[
                "walk",
                "--seconds",
                "0.2",
                "--plot",
                "d",
                "--plot-size",
                "9000x10",
            ],
            "--plot-size",
        ),
    ];
    for (args, needle) in cases {
        assert_eq!(common::fails(dir.path(), args, needle), Some(2), "{args:?}");
    }
    for leftover in ["fig2.jpg", "x.png", "d"] {
        assert!(!dir.path().join(leftover).exists(), "{leftover} written");
    }
}
