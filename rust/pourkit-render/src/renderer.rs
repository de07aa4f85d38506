//! [`Renderer`]: meshes and a camera -> an RGBA8 image, off-screen.

use bytemuck::Zeroable;
use glam::{Vec3, Vec4};
use pourkit::MeshBuffers;

use crate::camera::Camera;
use crate::error::RenderError;
use crate::gpu::Gpu;
use crate::image::Image;
use crate::pipeline::{
    COLOR_FORMAT, DEPTH_FORMAT, Globals, MSAA_SAMPLES, Pipelines, Vertex, material_id,
};

/// How a mesh is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Material {
    /// Opaque and lit (the floor, a table top): drawn first, writes depth; fades into the
    /// background with distance from the camera's target, so there is no horizon.
    Ground,
    /// Opaque, lit and polished (a tap): drawn with the ground, writes depth.
    Solid,
    /// A soft shadow on the ground: its colour and alpha, unlit, drawn over the ground before
    /// anything see-through.
    Shadow,
    /// A container's wall: mostly clear, bright at grazing angles (Fresnel), with highlights.
    Glass,
    /// Held or falling liquid: its colour and alpha, a Fresnel sheen and highlights.
    Liquid,
    /// Dense-particle billboards: flat colour with their alpha, unlit.
    Particles,
}

/// Direction toward the light: from above, to the right and in front of a camera on +Z.
pub(crate) const LIGHT: Vec3 = Vec3::new(0.4, 1.0, 0.6);

/// Distances from the camera's target, m, over which the ground fades into the background.
const FADE: (f32, f32) = (0.45, 1.6);

/// The textures of one image size, kept while the size stays.
struct Targets {
    width: u32,
    height: u32,
    /// The multisampled colour, resolved into `resolved`; None without multisampling (the
    /// frame is drawn into `resolved` itself).
    multisampled: Option<wgpu::TextureView>,
    depth: wgpu::TextureView,
    resolved: wgpu::Texture,
    resolved_view: wgpu::TextureView,
    readback: wgpu::Buffer,
    padded_row: u32,
}

impl Targets {
    fn new(device: &wgpu::Device, width: u32, height: u32, samples: u32) -> Targets {
        let size = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        let texture = |label: &str, samples: u32, format, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size,
                mip_level_count: 1,
                sample_count: samples,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let attachment = wgpu::TextureUsages::RENDER_ATTACHMENT;
        let multisampled = (samples > 1).then(|| {
            texture("colour (multisampled)", samples, COLOR_FORMAT, attachment)
                .create_view(&wgpu::TextureViewDescriptor::default())
        });
        let depth = texture("depth", samples, DEPTH_FORMAT, attachment)
            .create_view(&wgpu::TextureViewDescriptor::default());
        let resolved = texture(
            "colour (resolved)",
            1,
            COLOR_FORMAT,
            attachment | wgpu::TextureUsages::COPY_SRC,
        );
        let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let padded_row = (4 * width).div_ceil(align) * align;
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("read-back"),
            size: u64::from(padded_row) * u64::from(height),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        let resolved_view = resolved.create_view(&wgpu::TextureViewDescriptor::default());
        Targets {
            width,
            height,
            multisampled,
            depth,
            resolved,
            resolved_view,
            readback,
            padded_row,
        }
    }
}

/// Which pipelines draw a mesh.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Shade {
    Ground,
    Solid,
    /// Shadows and particles: flat colour, both faces in one pass.
    Flat,
    /// Closed surfaces, drawn in two passes: the faces turned away from the eye, then those
    /// turned towards it.
    Liquid,
    Glass,
}

/// A half of a glass (the shader's `GLASS_FAR` and `GLASS_NEAR`).
#[derive(Clone, Copy)]
enum Half {
    Far,
    Near,
}

/// One draw call: a range of the frame's index buffer.
struct Draw {
    indices: std::ops::Range<u32>,
    /// Distance to the eye that orders transparent draws, m (farthest first).
    distance: f32,
    shade: Shade,
}

/// The draws of a frame, in the order they are made.
#[derive(Default)]
struct Draws {
    /// Ground and solids, in order.
    opaque: Vec<Draw>,
    /// Shadows on the ground, in order.
    shadows: Vec<Draw>,
    /// Glass, liquid and particles, farthest first.
    transparent: Vec<Draw>,
}

/// An off-screen renderer: the device, pipelines and targets, reused between frames.
///
/// ```no_run
/// use pourkit::glam::Vec3;
/// use pourkit_render::{Camera, Renderer};
/// let mut renderer = Renderer::new()?;
/// println!("rendering on {}", renderer.adapter_description());
/// let camera = Camera { position: Vec3::new(0.0, 0.5, 1.0), target: Vec3::ZERO, up: Vec3::Y,
///                       fov_y_degrees: 45.0, width: 64, height: 48 };
/// let image = renderer.render(&camera, &[], [0.1, 0.1, 0.1, 1.0])?;
/// image.save_png(std::path::Path::new("empty.png"))?;
/// # Ok::<(), pourkit_render::RenderError>(())
/// ```
pub struct Renderer {
    gpu: Gpu,
    /// Samples a pixel: 1, or [`MSAA_SAMPLES`] with multisampling.
    samples: u32,
    pipelines: Pipelines,
    targets: Option<Targets>,
    /// The vertex and index buffers, kept between frames and made larger when a frame needs
    /// more.
    vertices: Option<wgpu::Buffer>,
    indices: Option<wgpu::Buffer>,
}

impl Renderer {
    /// Opens a device (a GPU if there is one, else Mesa's lavapipe) and builds the pipelines:
    /// with 4× multisampling on a GPU, without on a software adapter, where it would cost
    /// three times the frame (1280×720 on llvmpipe: see the README's benchmarks).
    /// [`Renderer::with_multisampling`] chooses.
    ///
    /// # Errors
    /// [`RenderError::NoAdapter`] when there is no adapter at all (the message says to install
    /// Debian's `mesa-vulkan-drivers` and `libvulkan1`); [`RenderError::Device`] when the
    /// adapter will not open a device.
    pub fn new() -> Result<Renderer, RenderError> {
        let gpu = Gpu::open()?;
        let multisampling = !gpu.is_software();
        Ok(Renderer::build(gpu, multisampling))
    }

    /// [`Renderer::new`] with 4× multisampling (smooth edges) or without, whatever the
    /// adapter.
    ///
    /// # Errors
    /// As [`Renderer::new`].
    pub fn with_multisampling(multisampling: bool) -> Result<Renderer, RenderError> {
        Ok(Renderer::build(Gpu::open()?, multisampling))
    }

    fn build(gpu: Gpu, multisampling: bool) -> Renderer {
        let samples = if multisampling { MSAA_SAMPLES } else { 1 };
        let pipelines = Pipelines::new(&gpu.device, samples);
        Renderer {
            gpu,
            samples,
            pipelines,
            targets: None,
            vertices: None,
            indices: None,
        }
    }

    /// Whether frames are drawn with 4× multisampling.
    #[must_use]
    pub fn multisampling(&self) -> bool {
        self.samples > 1
    }

    /// The adapter in use, e.g. "llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan, Cpu)": print it
    /// beside every figure, so each says where it ran.
    #[must_use]
    pub fn adapter_description(&self) -> String {
        self.gpu.description()
    }

    /// Whether the adapter renders on the CPU (lavapipe or another software rasteriser).
    #[must_use]
    pub fn is_software(&self) -> bool {
        self.gpu.is_software()
    }

    /// Draws meshes (world coordinates) seen by `camera` into an RGBA8 image.
    ///
    /// `background` is the clear colour, linear RGBA; the ground fades into it between 0.45
    /// and 1.6 m from the camera's target (no horizon). Ground and solid meshes are drawn first
    /// (opaque, depth-tested and -written), then shadows over them; then glass, liquid and
    /// particles back to front by the distance of each mesh's vertex centroid to the eye,
    /// blended over what is there, depth tested but not written. Glass and liquid, closed
    /// surfaces, are drawn in two passes, the faces turned away from the eye first, so a
    /// surface's far side never covers its near side (a stream's rings overlap on screen
    /// where it is seen from above or below, in whatever order its triangles come). A glass
    /// is drawn in two halves, the one behind its centroid first and the one in front of it
    /// last (sorted by its far and near bounding-sphere distances), so liquid inside it and a
    /// stream in front of it blend in the right order; each half draws only the triangles that
    /// reach its side. Each material is drawn by pipelines of its own shading alone. Triangles
    /// with an index out of range are skipped; a missing normal is +Y and a missing colour
    /// white.
    ///
    /// # Errors
    /// [`RenderError::Device`] for a width or height of 0 or above the device's limit, or when
    /// the device reports an error while rendering or reading back.
    pub fn render(
        &mut self,
        camera: &Camera,
        meshes: &[(&MeshBuffers, Material)],
        background: [f32; 4],
    ) -> Result<Image, RenderError> {
        let limit = self.gpu.device.limits().max_texture_dimension_2d;
        let (width, height) = (camera.width, camera.height);
        if width == 0 || height == 0 || width > limit || height > limit {
            return Err(RenderError::Device(format!(
                "image size {width}×{height}: width and height must be in 1..={limit}"
            )));
        }
        let device = &self.gpu.device;
        let validation = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let memory = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        if self
            .targets
            .as_ref()
            .is_none_or(|t| t.width != width || t.height != height)
        {
            self.targets = Some(Targets::new(device, width, height, self.samples));
        }
        let targets = self.targets.as_ref().expect("targets were just made");

        let eye = camera.position;
        let globals = Globals {
            view_projection: camera.view_projection().to_cols_array_2d(),
            eye: eye.extend(1.0).to_array(),
            light: LIGHT.normalize().extend(0.0).to_array(),
            background,
            fade: [camera.target.x, camera.target.z, FADE.0, FADE.1],
        };
        self.gpu
            .queue
            .write_buffer(&self.pipelines.globals, 0, bytemuck::bytes_of(&globals));

        let (mut frame, draws) = Frame::build(meshes, eye);

        // A buffer may not be empty: one zero vertex and index pad an empty frame.
        if frame.vertices.is_empty() {
            frame.vertices.push(Vertex::zeroed());
            frame.indices.push(0);
        }
        let queue = &self.gpu.queue;
        use wgpu::BufferUsages as Usage;
        let vertices = bytemuck::cast_slice(&frame.vertices);
        let vertex_buffer = upload(device, queue, &mut self.vertices, vertices, Usage::VERTEX);
        let indices = bytemuck::cast_slice(&frame.indices);
        let index_buffer = upload(device, queue, &mut self.indices, indices, Usage::INDEX);

        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("frame"),
        });
        {
            // Multisampled: drawn there and resolved, the samples discarded; else drawn into
            // the resolved texture itself, and kept.
            let (view, resolve_target, store) = match &targets.multisampled {
                Some(view) => (view, Some(&targets.resolved_view), wgpu::StoreOp::Discard),
                None => (&targets.resolved_view, None, wgpu::StoreOp::Store),
            };
            let [r, g, b, a] = background.map(f64::from);
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("frame"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view,
                    depth_slice: None,
                    resolve_target,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color { r, g, b, a }),
                        store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &targets.depth,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Discard,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_bind_group(0, &self.pipelines.bind_group, &[]);
            pass.set_vertex_buffer(0, vertex_buffer.slice(..));
            pass.set_index_buffer(index_buffer.slice(..), wgpu::IndexFormat::Uint32);
            let draws = draws
                .opaque
                .iter()
                .chain(&draws.shadows)
                .chain(&draws.transparent);
            record(&mut pass, &self.pipelines, draws);
        }
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &targets.resolved,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &targets.readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(targets.padded_row),
                    rows_per_image: Some(height),
                },
            },
            wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
        );
        self.gpu.queue.submit([encoder.finish()]);

        let (sender, receiver) = std::sync::mpsc::channel();
        targets
            .readback
            .map_async(wgpu::MapMode::Read, .., move |result| {
                // The receiver waits below; if it is gone there is no one to tell.
                let _ = sender.send(result);
            });
        let waited = device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|error| format!("waiting for the frame: {error}"));
        let mapped = waited.and_then(|_| match receiver.recv() {
            Ok(Ok(())) => Ok(()),
            Ok(Err(error)) => Err(format!("mapping the read-back: {error}")),
            Err(error) => Err(format!("the read-back never answered: {error}")),
        });
        let memory = pollster::block_on(memory.pop());
        let validation = pollster::block_on(validation.pop());
        let failure = match (memory.or(validation), mapped) {
            (Some(error), _) => Some(error.to_string()),
            (None, Err(message)) => Some(message),
            (None, Ok(())) => None,
        };
        if let Some(message) = failure {
            // The read-back buffer may be left mapped or pending: fresh targets next time.
            self.targets = None;
            return Err(RenderError::Device(message));
        }

        let row = 4 * width as usize;
        let mut rgba = Vec::with_capacity(row * height as usize);
        {
            let view = match targets.readback.get_mapped_range(..) {
                Ok(view) => view,
                Err(error) => {
                    targets.readback.unmap();
                    return Err(RenderError::Device(format!("reading back: {error}")));
                }
            };
            if targets.padded_row as usize == row {
                rgba.extend_from_slice(&view[..row * height as usize]);
            } else {
                for padded in view.chunks_exact(targets.padded_row as usize) {
                    rgba.extend_from_slice(&padded[..row]);
                }
            }
        }
        targets.readback.unmap();
        Ok(Image {
            width,
            height,
            rgba,
        })
    }
}

/// Writes `bytes` (a multiple of 4 long) at the start of the buffer kept in `slot`, made first
/// or made again larger (a power of two bytes, at least 64 kB, for `usage`) when it is too
/// small.
fn upload<'a>(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    slot: &'a mut Option<wgpu::Buffer>,
    bytes: &[u8],
    usage: wgpu::BufferUsages,
) -> &'a wgpu::Buffer {
    let needed = bytes.len() as u64;
    if slot.as_ref().is_none_or(|b| b.size() < needed) {
        let label = if usage == wgpu::BufferUsages::VERTEX {
            "vertices"
        } else {
            "indices"
        };
        *slot = Some(device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size: needed.max(1 << 16).next_power_of_two(),
            usage: usage | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        }));
    }
    let buffer = slot.as_ref().expect("the buffer was just made");
    queue.write_buffer(buffer, 0, bytes);
    buffer
}

/// Records `draws` in order, each with its pipelines (a closed surface's back faces, then its
/// front faces), setting a pipeline only where it changes.
fn record<'a>(
    pass: &mut wgpu::RenderPass<'_>,
    pipelines: &Pipelines,
    draws: impl Iterator<Item = &'a Draw>,
) {
    let mut current = None;
    for d in draws {
        let (first, second) = match d.shade {
            Shade::Ground => (&pipelines.ground, None),
            Shade::Solid => (&pipelines.solid, None),
            Shade::Flat => (&pipelines.flat, None),
            Shade::Liquid => (&pipelines.liquid.back, Some(&pipelines.liquid.front)),
            Shade::Glass => (&pipelines.glass.back, Some(&pipelines.glass.front)),
        };
        for pipeline in std::iter::once(first).chain(second) {
            if current != Some(pipeline) {
                pass.set_pipeline(pipeline);
                current = Some(pipeline);
            }
            pass.draw_indexed(d.indices.clone(), 0, 0..1);
        }
    }
}

/// Centre (vertex centroid) and bounding radius about it of a mesh's vertices.
struct Bounds {
    centre: Vec3,
    radius: f32,
}

impl Bounds {
    /// None for a mesh with no triangles or no vertices.
    fn of(mesh: &MeshBuffers) -> Option<Bounds> {
        if mesh.indices.is_empty() || mesh.positions.is_empty() {
            return None;
        }
        let sum: Vec3 = mesh.positions.iter().copied().sum();
        let centre = sum / mesh.positions.len() as f32;
        let radius = mesh
            .positions
            .iter()
            .map(|p| p.distance(centre))
            .fold(0.0, f32::max);
        Some(Bounds { centre, radius })
    }
}

/// The frame's vertices and indices, all meshes in one pair of buffers.
#[derive(Default)]
struct Frame {
    vertices: Vec<Vertex>,
    indices: Vec<u32>,
}

impl Frame {
    /// Every mesh in one pair of buffers, and the draws: opaque ones and shadows in order,
    /// transparent ones farthest first (a glass as its far half, then later its near half).
    fn build(meshes: &[(&MeshBuffers, Material)], eye: Vec3) -> (Frame, Draws) {
        let mut frame = Frame::default();
        let mut draws = Draws::default();
        for &(mesh, material) in meshes {
            let Some(bounds) = Bounds::of(mesh) else {
                continue;
            };
            let distance = bounds.centre.distance(eye);
            let mut push = |id, distance, shade| {
                let half = match id {
                    material_id::GLASS_FAR => Some(Half::Far),
                    material_id::GLASS_NEAR => Some(Half::Near),
                    _ => None,
                };
                let centre = bounds.centre;
                let keep = |triangle: &[u32; 3]| {
                    // Whether each corner is in front of the glass's centre seen from the eye,
                    // as the shader tells each fragment (`fs_main`).
                    let front = triangle
                        .map(|i| (mesh.positions[i as usize] - centre).dot(eye - centre) > 0.0);
                    match half {
                        None => true,
                        // A triangle wholly in front of the centre is all discarded from the
                        // far half, one wholly behind it from the near half: left out.
                        Some(Half::Far) => !front.iter().all(|&f| f),
                        Some(Half::Near) => front.iter().any(|&f| f),
                    }
                };
                frame.push(mesh, id, centre, distance, shade, keep)
            };
            match material {
                Material::Ground => {
                    draws
                        .opaque
                        .extend(push(material_id::GROUND, distance, Shade::Ground))
                }
                Material::Solid => {
                    draws
                        .opaque
                        .extend(push(material_id::SOLID, distance, Shade::Solid))
                }
                Material::Shadow => {
                    draws
                        .shadows
                        .extend(push(material_id::SHADOW, distance, Shade::Flat))
                }
                Material::Liquid => {
                    draws
                        .transparent
                        .extend(push(material_id::LIQUID, distance, Shade::Liquid));
                }
                Material::Particles => {
                    draws
                        .transparent
                        .extend(push(material_id::PARTICLES, distance, Shade::Flat));
                }
                Material::Glass => {
                    let far = distance + bounds.radius;
                    let near = distance - bounds.radius;
                    draws
                        .transparent
                        .extend(push(material_id::GLASS_FAR, far, Shade::Glass));
                    draws
                        .transparent
                        .extend(push(material_id::GLASS_NEAR, near, Shade::Glass));
                }
            }
        }
        draws
            .transparent
            .sort_by(|a: &Draw, b: &Draw| b.distance.total_cmp(&a.distance));
        (frame, draws)
    }

    /// Appends `mesh` with material id `material`, its triangles that are valid and `keep`s;
    /// None when there are none.
    fn push(
        &mut self,
        mesh: &MeshBuffers,
        material: u32,
        centre: Vec3,
        distance: f32,
        shade: Shade,
        keep: impl Fn(&[u32; 3]) -> bool,
    ) -> Option<Draw> {
        let count = mesh.positions.len();
        let base = u32::try_from(self.vertices.len()).ok()?;
        u32::try_from(self.vertices.len() + count).ok()?;
        let start = u32::try_from(self.indices.len()).ok()?;
        for (i, position) in mesh.positions.iter().enumerate() {
            let normal = mesh.normals.get(i).copied().unwrap_or(Vec3::Y);
            let color = mesh.colors.get(i).copied().unwrap_or(Vec4::ONE);
            self.vertices.push(Vertex {
                position: position.to_array(),
                normal: normal.to_array(),
                color: color.to_array(),
                centre: centre.to_array(),
                material,
            });
        }
        for triangle in &mesh.indices {
            if triangle.iter().all(|&i| (i as usize) < count) && keep(triangle) {
                self.indices.extend(triangle.map(|i| base + i));
            }
        }
        let end = u32::try_from(self.indices.len()).ok()?;
        (end > start).then_some(Draw {
            indices: start..end,
            distance,
            shade,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use pourkit::Cavity;
    use pourkit::meshing::{glass, liquid_body};

    /// The material id of each draw, in order.
    fn materials(frame: &Frame, draws: &[Draw]) -> Vec<u32> {
        draws
            .iter()
            .map(|draw| {
                frame.vertices[frame.indices[draw.indices.start as usize] as usize].material
            })
            .collect()
    }

    fn square(centre: Vec3, size: f32) -> MeshBuffers {
        pourkit::scene::ground_quad(centre, size, pourkit::SceneParams::default().ground_color)
    }

    #[test]
    fn liquid_sits_between_the_halves_of_its_glass_and_a_stream_in_front_comes_last() {
        let cup = Cavity::cup(0.04, 0.1, 32).expect("a valid cup");
        let wall = glass(&cup, 0.002, Vec4::new(0.9, 0.9, 1.0, 0.1));
        let level = cup.solid().level_for_volume(Vec3::Y, 200e-6);
        let held = liquid_body(cup.solid(), Vec3::Y, level.offset, Vec4::ONE, 0.005);
        let stream = square(Vec3::new(0.0, 0.075, 0.105), 0.01);
        let ground = square(Vec3::ZERO, 2.0);
        let eye = Vec3::new(0.0, 0.2, 0.5);
        let meshes = [
            (&stream, Material::Liquid),
            (&wall, Material::Glass),
            (&ground, Material::Ground),
            (&held, Material::Liquid),
        ];
        let (frame, draws) = Frame::build(&meshes, eye);
        let transparent = &draws.transparent;
        assert_eq!(materials(&frame, &draws.opaque), [material_id::GROUND]);
        use material_id::{GLASS_FAR, GLASS_NEAR, LIQUID};
        assert_eq!(
            materials(&frame, transparent),
            [GLASS_FAR, LIQUID, GLASS_NEAR, LIQUID]
        );
        // The last liquid is the stream (its first vertex is the square's).
        let last = &transparent[3];
        let first = frame.indices[last.indices.start as usize] as usize;
        assert!(frame.vertices[first].position[2] > 0.09);
        // Each half of the glass leaves out the triangles wholly on the other side of its
        // centre (all their fragments would be discarded), and keeps every one that reaches it.
        let whole = wall.indices.len() as u32 * 3;
        let (far, near) = (transparent[0].indices.len(), transparent[2].indices.len());
        assert!(
            far < whole as usize && near < whole as usize,
            "{far}, {near} of {whole}"
        );
        assert!(far + near >= whole as usize);
        let centre = Bounds::of(&wall).expect("a glass").centre;
        let in_front = |draw: &Draw| {
            draw.indices.clone().step_by(3).map(|k| {
                (0..3).any(|j| {
                    let v = &frame.vertices[frame.indices[k as usize + j] as usize];
                    (Vec3::from(v.position) - centre).dot(eye - centre) > 0.0
                })
            })
        };
        assert!(
            in_front(&transparent[2]).all(|f| f),
            "the near half reaches the front"
        );
        assert!(in_front(&transparent[0]).any(|f| !f));
    }

    #[test]
    fn bad_triangles_and_empty_meshes_are_skipped() {
        let mut broken = square(Vec3::ZERO, 1.0);
        broken.indices.push([0, 1, 99]);
        broken.colors.clear();
        let empty = MeshBuffers::default();
        let meshes = [(&broken, Material::Particles), (&empty, Material::Glass)];
        let (frame, draws) = Frame::build(&meshes, Vec3::Z);
        assert!(draws.opaque.is_empty() && draws.shadows.is_empty());
        assert_eq!(draws.transparent.len(), 1);
        assert_eq!(draws.transparent[0].indices, 0..6);
        assert_eq!(
            draws.transparent[0].shade,
            Shade::Flat,
            "particles are drawn in one pass"
        );
        assert!(frame.vertices.iter().all(|v| v.color == [1.0; 4]));
    }
}
