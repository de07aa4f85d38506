//! The lab-like scene drawn now against the picture the renderer drew before its frame was made
//! cheaper (issue 17): the same picture within a small tolerance.
//!
//! `tests/data/lab_meshes.bin.gz` (a tap pouring into a tilted cup, splashes, a beaker of red
//! liquid, a cloud of 60 dense-particle spheres, the ground, the shadows, the tap: 11 meshes)
//! and `tests/data/lab_reference.png` (640×360) were written by
//! `cargo run -p pourkit-render --example make_reference` with the renderer of commit 94e2a40,
//! on llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan, Cpu). The meshes are read back rather than
//! rebuilt, so this checks the renderer alone. Set `POURKIT_RENDER_TEST_OUT` to a folder to
//! keep the picture drawn now and a map of where it differs.

mod support;

use std::path::{Path, PathBuf};

use pourkit::MeshBuffers;
use pourkit_render::{Image, Material, Renderer};
use support::reference_scene::{BACKGROUND, camera, decode_gz};

/// Mean absolute difference over all colour channels of all pixels, levels of 255.
const MEAN_TOLERANCE: f64 = 0.5;
/// Levels of 255 a pixel's colour channel may differ by without counting as off.
const OFF_LEVELS: u8 = 8;
/// Fraction of pixels allowed off by more than [`OFF_LEVELS`] in some colour channel.
const OFF_FRACTION: f64 = 0.005;

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

fn read_png(path: &Path) -> Image {
    let file = std::io::BufReader::new(std::fs::File::open(path).expect("the reference exists"));
    let mut reader = png::Decoder::new(file).read_info().expect("a PNG header");
    let mut rgba = vec![0; reader.output_buffer_size().expect("a small image")];
    let info = reader.next_frame(&mut rgba).expect("PNG data");
    assert_eq!(info.color_type, png::ColorType::Rgba);
    rgba.truncate(info.buffer_size());
    Image {
        width: info.width,
        height: info.height,
        rgba,
    }
}

/// Mean absolute difference of the colour channels, levels, and the fraction of pixels with a
/// colour channel off by more than `levels`.
fn compare(a: &Image, b: &Image, levels: u8) -> (f64, f64) {
    let (mut sum, mut off) = (0u64, 0usize);
    let pixels = a.rgba.chunks_exact(4).zip(b.rgba.chunks_exact(4));
    for (p, q) in pixels {
        let d = (0..3).map(|k| p[k].abs_diff(q[k]));
        sum += d.clone().map(u64::from).sum::<u64>();
        off += usize::from(d.max().unwrap_or(0) > levels);
    }
    let n = a.rgba.len() / 4;
    (sum as f64 / (3 * n) as f64, off as f64 / n as f64)
}

/// Where `a` and `b` differ by more than `levels`: those pixels red, the rest `a` faded.
fn difference_map(a: &Image, b: &Image, levels: u8) -> Image {
    let rgba = a
        .rgba
        .chunks_exact(4)
        .zip(b.rgba.chunks_exact(4))
        .flat_map(|(p, q)| {
            if (0..3).any(|k| p[k].abs_diff(q[k]) > levels) {
                [255, 0, 0, 255]
            } else {
                [p[0] / 4 + 191, p[1] / 4 + 191, p[2] / 4 + 191, 255]
            }
        })
        .collect();
    Image { rgba, ..a.clone() }
}

#[test]
fn the_lab_scene_is_drawn_as_before_within_a_small_tolerance() {
    let bytes = std::fs::read(data("lab_meshes.bin.gz")).expect("the meshes exist");
    let meshes = decode_gz(&bytes);
    assert_eq!(meshes.len(), 11, "the scene of make_reference");
    let refs: Vec<(&MeshBuffers, Material)> = meshes.iter().map(|(m, k)| (m, *k)).collect();
    let reference = read_png(&data("lab_reference.png"));
    let mut renderer = Renderer::new().expect("a Vulkan adapter (install mesa-vulkan-drivers)");
    eprintln!("adapter: {}", renderer.adapter_description());
    let camera = camera();
    // Twice: the first frame and one on targets kept from it.
    for frame in 0..2 {
        let image = renderer
            .render(&camera, &refs, BACKGROUND)
            .expect("the frame renders");
        assert_eq!(
            (image.width, image.height),
            (reference.width, reference.height)
        );
        if let Some(folder) = std::env::var_os("POURKIT_RENDER_TEST_OUT") {
            let folder = PathBuf::from(folder);
            image.save_png(&folder.join("lab.png")).expect("written");
            difference_map(&image, &reference, OFF_LEVELS)
                .save_png(&folder.join("lab_difference.png"))
                .expect("written");
        }
        let (mean, off) = compare(&image, &reference, OFF_LEVELS);
        eprintln!(
            "frame {frame}: mean difference {mean:.3} levels, {:.3} % off by > {OFF_LEVELS}",
            100.0 * off
        );
        assert!(
            mean <= MEAN_TOLERANCE && off <= OFF_FRACTION,
            "frame {frame}: mean difference {mean:.3} levels (at most {MEAN_TOLERANCE}), \
             {:.3} % of pixels off by more than {OFF_LEVELS} (at most {:.1} %)",
            100.0 * off,
            100.0 * OFF_FRACTION
        );
    }
    // Not trivially equal: the picture holds the scene, not the background.
    let (mean, _) = compare(
        &reference,
        &Image {
            rgba: vec![255; reference.rgba.len()],
            ..reference.clone()
        },
        OFF_LEVELS,
    );
    assert!(mean > 5.0, "the reference is mostly background: {mean}");
}
