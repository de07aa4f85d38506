//! The adapter and device: a GPU if there is one, else Mesa's lavapipe (software Vulkan).

use crate::error::RenderError;

/// An open device and the adapter it came from.
pub(crate) struct Gpu {
    pub(crate) device: wgpu::Device,
    pub(crate) queue: wgpu::Queue,
    pub(crate) info: wgpu::AdapterInfo,
}

/// What to install when there is no adapter at all.
const INSTALL_HINT: &str = "no GPU adapter and no software Vulkan driver was found; on Debian or \
     Ubuntu install Mesa's lavapipe with `apt-get install mesa-vulkan-drivers libvulkan1`";

impl Gpu {
    /// Opens a device: the best hardware adapter of the primary backends (Vulkan, Metal,
    /// DX12), else the fallback (software) adapter of the Vulkan backend.
    pub(crate) fn open() -> Result<Gpu, RenderError> {
        let adapter = pollster::block_on(request(wgpu::Backends::PRIMARY, false))
            .or_else(|_| pollster::block_on(request(wgpu::Backends::VULKAN, true)))
            .map_err(|error| RenderError::NoAdapter(format!("{INSTALL_HINT} ({error})")))?;
        let info = adapter.get_info();
        let descriptor = wgpu::DeviceDescriptor {
            label: Some("pourkit-render"),
            required_features: wgpu::Features::empty(),
            required_limits: wgpu::Limits::downlevel_defaults().using_resolution(adapter.limits()),
            experimental_features: wgpu::ExperimentalFeatures::disabled(),
            memory_hints: wgpu::MemoryHints::MemoryUsage,
            trace: wgpu::Trace::Off,
        };
        let (device, queue) =
            pollster::block_on(adapter.request_device(&descriptor)).map_err(|error| {
                RenderError::Device(format!("{} ({:?}): {error}", info.name, info.backend))
            })?;
        Ok(Gpu {
            device,
            queue,
            info,
        })
    }

    /// e.g. "llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan, Cpu)".
    pub(crate) fn description(&self) -> String {
        format!(
            "{} ({:?}, {:?})",
            self.info.name, self.info.backend, self.info.device_type
        )
    }

    /// Whether the adapter renders on the CPU (lavapipe, SwiftShader, WARP).
    pub(crate) fn is_software(&self) -> bool {
        self.info.device_type == wgpu::DeviceType::Cpu
    }
}

async fn request(
    backends: wgpu::Backends,
    force_fallback_adapter: bool,
) -> Result<wgpu::Adapter, wgpu::RequestAdapterError> {
    let mut descriptor = wgpu::InstanceDescriptor::new_without_display_handle();
    descriptor.backends = backends;
    let instance = wgpu::Instance::new(descriptor);
    instance
        .request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter,
            compatible_surface: None,
            apply_limit_buckets: false,
        })
        .await
}
