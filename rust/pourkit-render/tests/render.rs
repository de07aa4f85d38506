//! Off-screen renders checked against the camera's projection (lavapipe here and on CI).
//!
//! Set `POURKIT_RENDER_TEST_OUT` to a folder to keep each test's image as a PNG.

use std::path::PathBuf;
use std::sync::Arc;

use pourkit::envelope::spheres;
use pourkit::glam::{Quat, Vec3, Vec4};
use pourkit::meshing::glass;
use pourkit::scene::{SceneParams, assemble, ground_quad};
use pourkit::{Cavity, ContainerParams, MeshBuffers, Pose, TapParams, World, WorldParams};
use pourkit_render::{Camera, Image, Material, Renderer, scene_params, world_meshes};

const DARK: [f32; 4] = [0.02, 0.02, 0.02, 1.0];
const GREY: [f32; 4] = [0.6, 0.6, 0.6, 1.0];
const WARM: [f32; 4] = [0.8, 0.75, 0.7, 1.0];
const BLUE: Vec4 = Vec4::new(0.05, 0.3, 0.9, 0.7);

fn renderer() -> Renderer {
    let renderer = Renderer::new().expect("a Vulkan adapter (install mesa-vulkan-drivers)");
    eprintln!("adapter: {}", renderer.adapter_description());
    renderer
}

fn camera(position: Vec3, target: Vec3, width: u32, height: u32) -> Camera {
    Camera {
        position,
        target,
        up: Vec3::Y,
        fov_y_degrees: 40.0,
        width,
        height,
    }
}

/// Keeps the image when `POURKIT_RENDER_TEST_OUT` names a folder.
fn keep(image: &Image, name: &str) {
    if let Some(folder) = std::env::var_os("POURKIT_RENDER_TEST_OUT") {
        let path = PathBuf::from(folder).join(format!("{name}.png"));
        image.save_png(&path).expect("the test image is written");
    }
}

/// `world` stepped `steps` frames of 1/60 s, then drawn by `camera` over `background`.
fn step_and_draw(world: &mut World, steps: usize, camera: &Camera, background: [f32; 4]) -> Image {
    for _ in 0..steps {
        world.step(1.0 / 60.0).expect("the step succeeds");
    }
    let meshes = world_meshes(world, camera, 0.004).expect("a valid particle size");
    let refs: Vec<(&MeshBuffers, Material)> = meshes.iter().map(|(m, k)| (m, *k)).collect();
    renderer()
        .render(camera, &refs, background)
        .expect("the frame renders")
}

/// Whether two pixels differ by more than `tolerance` in a colour channel.
fn differs(a: [u8; 4], b: [u8; 4], tolerance: u8) -> bool {
    (0..3).any(|k| a[k].abs_diff(b[k]) > tolerance)
}

/// Pixel bounding box (min x, min y, max x, max y) of what differs from `background`.
fn drawn_box(image: &Image, background: [u8; 4]) -> Option<(u32, u32, u32, u32)> {
    let mut bounds: Option<(u32, u32, u32, u32)> = None;
    for y in 0..image.height {
        for x in 0..image.width {
            if differs(image.pixel(x, y), background, 2) {
                bounds = Some(match bounds {
                    None => (x, y, x, y),
                    Some((x0, y0, x1, y1)) => (x0.min(x), y0.min(y), x1.max(x), y1.max(y)),
                });
            }
        }
    }
    bounds
}

/// Projected bounding box (min x, min y, max x, max y) of a mesh's vertices.
fn projected_box(camera: &Camera, points: impl IntoIterator<Item = Vec3>) -> (f32, f32, f32, f32) {
    points.into_iter().fold(
        (f32::MAX, f32::MAX, f32::MIN, f32::MIN),
        |(x0, y0, x1, y1), p| {
            let (x, y, _) = camera
                .project(p)
                .expect("the mesh is in front of the camera");
            (x0.min(x), y0.min(y), x1.max(x), y1.max(y))
        },
    )
}

/// A closed, outward box between `min` and `max`, one colour.
fn cuboid(min: Vec3, max: Vec3, color: Vec4) -> MeshBuffers {
    let mut mesh = MeshBuffers::default();
    // Each face: its normal and two in-plane axes with u × v = normal.
    for (normal, u, v) in [
        (Vec3::X, Vec3::Y, Vec3::Z),
        (Vec3::NEG_X, Vec3::Z, Vec3::Y),
        (Vec3::Y, Vec3::Z, Vec3::X),
        (Vec3::NEG_Y, Vec3::X, Vec3::Z),
        (Vec3::Z, Vec3::X, Vec3::Y),
        (Vec3::NEG_Z, Vec3::Y, Vec3::X),
    ] {
        let centre = (min + max) * 0.5;
        let half = (max - min) * 0.5;
        let base = mesh.positions.len() as u32;
        for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            mesh.positions
                .push(centre + (normal + u * a + v * b) * half);
            mesh.normals.push(normal);
            mesh.colors.push(color);
        }
        mesh.indices.push([base, base + 1, base + 2]);
        mesh.indices.push([base, base + 2, base + 3]);
    }
    mesh
}

#[test]
fn liquid_sphere_lands_where_the_camera_projects_it() {
    let mut renderer = renderer();
    let camera = camera(Vec3::new(0.3, 0.4, 1.2), Vec3::new(0.0, 0.1, 0.0), 320, 240);
    let centre = Vec3::new(0.12, 0.05, -0.1);
    let sphere = spheres(&[centre], &[BLUE], 0.08, 3);
    let image = renderer
        .render(&camera, &[(&sphere, Material::Liquid)], DARK)
        .expect("the frame renders");
    keep(&image, "sphere");

    let background = image.pixel(0, 0);
    let (x0, y0, x1, y1) = drawn_box(&image, background).expect("the sphere is drawn");
    let (px0, py0, px1, py1) = projected_box(&camera, sphere.positions.iter().copied());
    for (drawn, projected) in [(x0, px0), (y0, py0), (x1, px1), (y1, py1)] {
        assert!(
            (drawn as f32 - projected.floor()).abs() <= 2.0,
            "drawn box {:?} against projected {:?}",
            (x0, y0, x1, y1),
            (px0, py0, px1, py1)
        );
    }
    let (cx, cy, _) = camera.project(centre).expect("in front");
    let [r, g, b, _] = image.pixel(cx as u32, cy as u32);
    assert!(
        b > g && g > r && b > r + 60,
        "centre pixel {:?} is not blue",
        [r, g, b]
    );
}

#[test]
fn stream_in_front_changes_the_glass_and_the_ground_hides_what_is_below() {
    let mut renderer = renderer();
    let camera = camera(
        Vec3::new(0.0, 0.2, 0.5),
        Vec3::new(0.0, 0.05, 0.0),
        240,
        180,
    );
    let cup = Cavity::cup(0.04, 0.1, 48).expect("a valid cup");
    let wall = glass(&cup, 0.002, SceneParams::default().glass_color);
    let stream = cuboid(
        Vec3::new(-0.004, 0.0, 0.05),
        Vec3::new(0.004, 0.15, 0.058),
        BLUE,
    );
    let alone = renderer
        .render(&camera, &[(&wall, Material::Glass)], GREY)
        .expect("the frame renders");
    let with_stream = renderer
        .render(
            &camera,
            &[(&wall, Material::Glass), (&stream, Material::Liquid)],
            GREY,
        )
        .expect("the frame renders");
    keep(&alone, "glass");
    keep(&with_stream, "glass_and_stream");
    // A column of the stream over the middle of the cup's wall.
    let (x, top, _) = camera
        .project(Vec3::new(0.0, 0.08, 0.054))
        .expect("in front");
    let (_, bottom, _) = camera
        .project(Vec3::new(0.0, 0.02, 0.054))
        .expect("in front");
    let (x, top, bottom) = (x as u32, top as u32, bottom as u32);
    assert!(
        (top..bottom).all(|y| differs(alone.pixel(x, y), with_stream.pixel(x, y), 10)),
        "the stream does not show over the glass"
    );
    // The glass itself is there (not the bare background) under the stream's column.
    assert!((top..bottom).any(|y| differs(alone.pixel(x, y), alone.pixel(0, 0), 2)));

    let ground = ground_quad(Vec3::ZERO, 2.0, SceneParams::default().ground_color);
    let buried = cuboid(
        Vec3::new(-0.05, -0.2, -0.05),
        Vec3::new(0.05, -0.05, 0.05),
        BLUE,
    );
    let bare = renderer
        .render(&camera, &[(&ground, Material::Ground)], GREY)
        .expect("the frame renders");
    let covered = renderer
        .render(
            &camera,
            &[(&ground, Material::Ground), (&buried, Material::Liquid)],
            GREY,
        )
        .expect("the frame renders");
    keep(&covered, "buried");
    assert_eq!(bare, covered, "a mesh below the ground shows through it");
    assert!(
        differs(bare.pixel(120, 170), bare.pixel(120, 2), 2),
        "the ground is drawn"
    );
}

#[test]
fn world_with_a_tap_and_a_cup_renders_liquid_inside_the_rim() {
    let mut world = World::new(WorldParams::default()).expect("default parameters are valid");
    world
        .add_tap(TapParams {
            position: Vec3::new(0.0, 0.3, 0.0),
            color: BLUE,
            ..Default::default()
        })
        .expect("a valid tap");
    let mut cup = ContainerParams::new(Arc::new(Cavity::cup(0.04, 0.1, 64).expect("a valid cup")));
    cup.pose = Pose::try_new(Vec3::ZERO, Quat::IDENTITY).expect("a valid pose");
    cup.volume = 250e-6;
    cup.color = BLUE;
    let id = world.add_container(cup).expect("a valid container");
    for _ in 0..20 {
        world.step(1.0 / 60.0).expect("the step succeeds");
    }
    let camera = camera(
        Vec3::new(0.0, 0.45, 0.3),
        Vec3::new(0.0, 0.06, 0.0),
        320,
        240,
    );
    let meshes = world_meshes(&world, &camera, 0.004).expect("a valid particle size");
    assert!(meshes.iter().any(|(_, m)| *m == Material::Liquid));
    let refs: Vec<(&MeshBuffers, Material)> = meshes.iter().map(|(m, k)| (m, *k)).collect();
    let mut renderer = renderer();
    let image = renderer
        .render(&camera, &refs, WARM)
        .expect("the frame renders");
    keep(&image, "world");

    let first = image.pixel(0, 0);
    assert!(
        image
            .rgba
            .chunks_exact(4)
            .any(|p| differs([p[0], p[1], p[2], p[3]], first, 10))
    );
    let container = world.container(id).expect("the cup is in the world");
    let (x0, y0, x1, y1) = projected_box(&camera, container.rim_in_world());
    let mut blue = 0;
    for y in y0.ceil() as u32..y1.floor() as u32 {
        for x in x0.ceil() as u32..x1.floor() as u32 {
            let [r, _, b, _] = image.pixel(x, y);
            if b > r.saturating_add(40) {
                blue += 1;
            }
        }
    }
    let area = (x1 - x0) * (y1 - y0);
    assert!(
        blue as f32 > 0.1 * area,
        "{blue} liquid-coloured pixels of {area} inside the rim"
    );
}

#[test]
fn world_meshes_draw_splash_droplets_as_liquid() {
    let mut world = World::new(WorldParams::default()).expect("default parameters are valid");
    world.add_tap(TapParams::default()).expect("a valid tap");
    let mut steps = 0;
    while world.droplets().is_empty() {
        world.step(1.0 / 60.0).expect("the step succeeds");
        steps += 1;
        assert!(steps < 120, "a tap 35 cm up splashes on the ground");
    }
    let camera = camera(Vec3::new(0.0, 0.3, 0.6), Vec3::ZERO, 320, 240);
    let drops = pourkit::scene::world_droplets(&world, &pourkit::EnvelopeParams::default());
    let meshes = world_meshes(&world, &camera, 0.004).expect("a valid particle size");
    assert!(
        meshes
            .iter()
            .any(|(m, k)| *k == Material::Liquid && *m == drops)
    );
}

#[test]
fn save_png_round_trips() {
    let mut renderer = renderer();
    let camera = camera(Vec3::new(0.0, 0.0, 0.5), Vec3::ZERO, 33, 17);
    let sphere = spheres(&[Vec3::ZERO], &[BLUE], 0.05, 2);
    let image = renderer
        .render(&camera, &[(&sphere, Material::Liquid)], DARK)
        .expect("the frame renders");
    assert_eq!(image.rgba.len(), 4 * 33 * 17);
    let path = std::env::temp_dir().join(format!("pourkit-render-{}.png", std::process::id()));
    image.save_png(&path).expect("the PNG is written");
    let file = std::io::BufReader::new(std::fs::File::open(&path).expect("the PNG exists"));
    let mut reader = png::Decoder::new(file)
        .read_info()
        .expect("a valid PNG header");
    let mut pixels = vec![0; reader.output_buffer_size().expect("a small image")];
    let info = reader.next_frame(&mut pixels).expect("valid PNG data");
    std::fs::remove_file(&path).expect("the PNG is removed");
    assert_eq!((info.width, info.height), (33, 17));
    assert_eq!(info.color_type, png::ColorType::Rgba);
    let at = |x: usize, y: usize| {
        let i = 4 * (y * 33 + x);
        [pixels[i], pixels[i + 1], pixels[i + 2], pixels[i + 3]]
    };
    assert_eq!(at(16, 8), image.pixel(16, 8));
    assert_eq!(at(0, 0), image.pixel(0, 0));
    assert_eq!(&pixels[..info.buffer_size()], &image.rgba[..]);
}

#[test]
fn zero_size_is_an_error() {
    let mut renderer = renderer();
    let camera = camera(Vec3::Z, Vec3::ZERO, 0, 10);
    assert!(renderer.render(&camera, &[], DARK).is_err());
}

#[test]
fn the_renderer_draws_the_scene_glb_export_writes() {
    let mut world = World::new(WorldParams::default()).expect("default parameters are valid");
    world.add_tap(TapParams::default()).expect("a valid tap");
    let mut cup = pourkit::ContainerParams::new(std::sync::Arc::new(
        Cavity::cup(0.04, 0.1, 32).expect("a valid cup"),
    ));
    cup.volume = 100e-6;
    world.add_container(cup).expect("a valid container");
    for _ in 0..30 {
        world.step(1.0 / 60.0).expect("the step succeeds");
    }
    let camera = camera(Vec3::new(0.0, 0.3, 0.6), Vec3::ZERO, 320, 240);
    let names = |params: &SceneParams| -> Vec<(String, pourkit::Role)> {
        let scene = assemble(&world, params).expect("valid scene parameters");
        scene.into_iter().map(|m| (m.name, m.role)).collect()
    };
    // glTF export writes the scene of the defaults; the renderer only moves the ground.
    let drawn = names(&scene_params(&camera, 0.004));
    assert_eq!(drawn, names(&SceneParams::default()));
    assert!(
        drawn.len() >= 4,
        "ground, glass, liquid and a stream: {drawn:?}"
    );
}

/// Largest difference of a colour channel between two images of one size.
fn largest_difference(a: &Image, b: &Image) -> u8 {
    a.rgba
        .chunks_exact(4)
        .zip(b.rgba.chunks_exact(4))
        .map(|(p, q)| (0..3).map(|k| p[k].abs_diff(q[k])).max().unwrap_or(0))
        .max()
        .unwrap_or(0)
}

#[test]
fn issue_18_a_streams_far_side_never_covers_its_near_side() {
    // A falling stream seen from above: its rings overlap on screen, and blended in the order
    // of their triangles the far side of one ring covered the near side of the next (the dark
    // teeth along one edge). Drawn far faces first, the picture no longer depends on that order.
    let points: Vec<pourkit::StreamPoint> = (0..8)
        .map(|i| pourkit::StreamPoint {
            position: Vec3::new(0.01 * i as f32, 0.3 - 0.03 * i as f32, 0.0),
            velocity: Vec3::new(0.3, -1.0 - 0.2 * i as f32, 0.0),
            volume: 2e-6,
            flux: 0.0,
            emitted: 0.0,
            color: BLUE,
        })
        .collect();
    let stream =
        pourkit::envelope::segment_envelope(&points, None, &pourkit::EnvelopeParams::default());
    let mut reversed = stream.clone();
    reversed.indices.reverse();
    let camera = camera(
        Vec3::new(0.05, 0.55, 0.25),
        Vec3::new(0.04, 0.2, 0.0),
        240,
        240,
    );
    let mut renderer = renderer();
    let forward = renderer
        .render(&camera, &[(&stream, Material::Liquid)], GREY)
        .expect("the frame renders");
    let backward = renderer
        .render(&camera, &[(&reversed, Material::Liquid)], GREY)
        .expect("the frame renders");
    keep(&forward, "stream_from_above");
    assert!(drawn_box(&forward, forward.pixel(0, 0)).is_some());
    let worst = largest_difference(&forward, &backward);
    assert!(
        worst <= 2,
        "the triangles' order changes a pixel by {worst}"
    );
}

#[test]
fn the_ground_fades_into_the_background_with_no_horizon() {
    let ground = ground_quad(Vec3::ZERO, 8.0, pourkit_render::TABLE_COLOR);
    let camera = camera(Vec3::new(0.0, 0.3, 0.8), Vec3::new(0.0, 0.1, 0.0), 160, 240);
    let mut renderer = renderer();
    let image = renderer
        .render(&camera, &[(&ground, Material::Ground)], WARM)
        .expect("the frame renders");
    let empty = renderer
        .render(&camera, &[], WARM)
        .expect("the frame renders");
    keep(&image, "ground_fade");
    let background = empty.pixel(80, 0);
    assert!(
        !differs(image.pixel(80, 0), background, 3),
        "the far ground is not the background"
    );
    // Down the middle column: from the background to the table top, in small steps only.
    let column: Vec<[u8; 4]> = (0..240).map(|y| image.pixel(80, y)).collect();
    assert!(differs(column[239], background, 20), "the table is drawn");
    let jump = column
        .windows(2)
        .map(|w| (0..3).map(|k| w[0][k].abs_diff(w[1][k])).max().unwrap_or(0))
        .max()
        .unwrap_or(0);
    assert!(jump <= 4, "a step of {jump} between rows: a horizon");
}

#[test]
fn a_tap_is_drawn_above_its_stream_and_a_standing_cup_casts_a_shadow() {
    let mut world = World::new(WorldParams {
        splash: pourkit::SplashParams {
            enabled: false,
            ..Default::default()
        },
        ..WorldParams::default()
    })
    .expect("default parameters are valid");
    let tap = world.add_tap(TapParams::default()).expect("a valid tap");
    let mut cup = ContainerParams::new(Arc::new(Cavity::cup(0.04, 0.1, 48).expect("a valid cup")));
    cup.pose = Pose::try_new(Vec3::new(0.15, 0.0, 0.0), Quat::IDENTITY).expect("a valid pose");
    world.add_container(cup).expect("a valid container");
    let camera = camera(
        Vec3::new(0.07, 0.3, 0.8),
        Vec3::new(0.07, 0.18, 0.0),
        320,
        320,
    );
    let image = step_and_draw(&mut world, 10, &camera, WARM);
    keep(&image, "tap_and_shadow");
    // The nozzle: 2 cm above the mouth, a grey metal pixel where the sky would be.
    let mouth = world.tap(tap).expect("the tap").params().position;
    let (x, y, _) = camera.project(mouth + Vec3::Y * 0.02).expect("in front");
    let [r, g, b, _] = image.pixel(x as u32, y as u32);
    assert!(
        differs([r, g, b, 255], image.pixel(0, 0), 20),
        "no nozzle: {:?}",
        [r, g, b]
    );
    assert!(
        r.abs_diff(b) < 30 && r.abs_diff(g) < 30,
        "not grey: {:?}",
        [r, g, b]
    );
    // Just beside the cup's foot, towards the camera, the table is darker than further out.
    let shade = |p: Vec3| {
        let (x, y, _) = camera.project(p).expect("in front");
        let [r, g, b, _] = image.pixel(x as u32, y as u32);
        u32::from(r) + u32::from(g) + u32::from(b)
    };
    let near = shade(Vec3::new(0.15, 0.0, 0.045));
    let far = shade(Vec3::new(0.15, 0.0, 0.2));
    assert!(
        near + 30 < far,
        "no shadow at the foot: {near} against {far}"
    );
}
