//! pourkit-render: pourkit worlds drawn off-screen with wgpu, to RGBA images and PNG files.
//!
//! [`world_meshes`] takes the core's one scene of a [`World`](pourkit::World)
//! ([`pourkit::scene::assemble`]: ground, glass, held liquid, streams, droplets, dense
//! particles), adds the taps and a soft shadow under each container, and gives each mesh a
//! [`Material`]; a [`Renderer`] draws them
//! seen by a [`Camera`] into an [`Image`]; [`Image::save_png`] writes it. The renderer uses a
//! GPU when there is one and Mesa's lavapipe (software Vulkan) otherwise, and says which
//! ([`Renderer::adapter_description`]).
//!
//! Drawing: the ground (a table top fading into the background) and the taps opaque, the
//! shadows over them, then glass, liquid and particles alpha-blended back to front, each
//! closed surface's far faces before its near ones;
//! into an `Rgba8UnormSrgb` texture (4× MSAA resolved into it on a GPU, single-sampled on a
//! software adapter, where multisampling would cost three times the frame:
//! [`Renderer::with_multisampling`] chooses), so linear vertex colours come out as sRGB bytes. Lighting: a directional light plus ambient, Blinn-Phong highlights and a
//! Schlick Fresnel term that makes glass and water brighter and more opaque at grazing angles.
//!
//! ```no_run
//! use std::sync::Arc;
//! use pourkit::glam::Vec3;
//! use pourkit::{Cavity, ContainerParams, World, WorldParams};
//! use pourkit_render::{Camera, Renderer, world_meshes};
//! let mut world = World::new(WorldParams::default())?;
//! let mut cup = ContainerParams::new(Arc::new(Cavity::cup(0.04, 0.1, 64)?));
//! cup.volume = 200e-6;
//! world.add_container(cup)?;
//! let camera = Camera { position: Vec3::new(0.0, 0.25, 0.35), target: Vec3::new(0.0, 0.05, 0.0),
//!                       up: Vec3::Y, fov_y_degrees: 40.0, width: 640, height: 480 };
//! let meshes = world_meshes(&world, &camera, 0.004)?;
//! let refs: Vec<_> = meshes.iter().map(|(mesh, material)| (mesh, *material)).collect();
//! let mut renderer = Renderer::new()?;
//! let image = renderer.render(&camera, &refs, [0.8, 0.85, 0.9, 1.0])?;
//! image.save_png(std::path::Path::new("cup.png"))?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod camera;
mod error;
mod gpu;
mod image;
mod pipeline;
mod renderer;
mod scene;
mod shadow;

pub use camera::{Camera, FAR, NEAR};
pub use error::RenderError;
pub use image::Image;
pub use renderer::{Material, Renderer};
pub use scene::{TABLE_COLOR, TAP_COLOR, material, scene_params, world_meshes, world_meshes_with};
pub use shadow::contact_shadow;
