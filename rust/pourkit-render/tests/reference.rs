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

/// Tolerances of a picture against the reference: the mean absolute difference over all
/// colour channels of all pixels, levels of 255; the levels a pixel's colour channel may differ
/// by without counting as off; the fraction of pixels allowed off.
#[derive(Clone, Copy)]
struct Tolerance {
    mean: f64,
    levels: u8,
    off: f64,
}

/// With 4× multisampling, as the reference was drawn: the same picture but for rounding.
const MULTISAMPLED: Tolerance = Tolerance {
    mean: 0.05,
    levels: 2,
    off: 0.001,
};

/// Without multisampling (the default on a software adapter): the pixels on the silhouettes
/// of the glass, the tap, the stream and the particles, and only those, differ (aliased edges
/// against smoothed ones): 0.6 % of the pixels here, the mean 0.13 levels (on llvmpipe).
const SINGLE_SAMPLED: Tolerance = Tolerance {
    mean: 0.2,
    levels: 8,
    off: 0.01,
};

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

/// Draws the reference scene twice (the first frame, then one on the targets kept from it)
/// and checks each against the reference.
fn check(renderer: &mut Renderer, tolerance: &Tolerance, name: &str) {
    let bytes = std::fs::read(data("lab_meshes.bin.gz")).expect("the meshes exist");
    let meshes = decode_gz(&bytes);
    assert_eq!(meshes.len(), 11, "the scene of make_reference");
    let refs: Vec<(&MeshBuffers, Material)> = meshes.iter().map(|(m, k)| (m, *k)).collect();
    let reference = read_png(&data("lab_reference.png"));
    eprintln!("adapter: {}", renderer.adapter_description());
    let camera = camera();
    let Tolerance { mean, levels, off } = *tolerance;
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
            image
                .save_png(&folder.join(format!("{name}.png")))
                .expect("written");
            difference_map(&image, &reference, levels)
                .save_png(&folder.join(format!("{name}_difference.png")))
                .expect("written");
        }
        let (got_mean, got_off) = compare(&image, &reference, levels);
        eprintln!(
            "{name}, frame {frame}: mean difference {got_mean:.3} levels, {:.3} % of pixels off by more than {levels}",
            100.0 * got_off
        );
        assert!(
            got_mean <= mean && got_off <= off,
            "{name}, frame {frame}: mean difference {got_mean:.3} levels (at most {mean}), \
             {:.3} % of pixels off by more than {levels} (at most {:.1} %)",
            100.0 * got_off,
            100.0 * off
        );
    }
    // Not trivially close: the picture holds the scene, not only the background.
    let white = Image {
        rgba: vec![255; reference.rgba.len()],
        ..reference.clone()
    };
    let (from_white, _) = compare(&reference, &white, levels);
    assert!(
        from_white > 5.0,
        "the reference is mostly background: {from_white}"
    );
}

#[test]
fn the_lab_scene_multisampled_is_drawn_as_before() {
    let mut renderer =
        Renderer::with_multisampling(true).expect("a Vulkan adapter (install mesa-vulkan-drivers)");
    assert!(renderer.multisampling());
    check(&mut renderer, &MULTISAMPLED, "lab_multisampled");
}

#[test]
fn the_lab_scene_single_sampled_differs_from_before_only_on_edges() {
    let mut renderer = Renderer::with_multisampling(false)
        .expect("a Vulkan adapter (install mesa-vulkan-drivers)");
    assert!(!renderer.multisampling());
    check(&mut renderer, &SINGLE_SAMPLED, "lab_single_sampled");
}

#[test]
fn a_software_adapter_draws_single_sampled_and_a_gpu_multisampled() {
    let renderer = Renderer::new().expect("a Vulkan adapter (install mesa-vulkan-drivers)");
    assert_eq!(renderer.multisampling(), !renderer.is_software());
}
