// pourkit-render: one shader for every material.
//
// Vertex colours and the output are linear; the target is Rgba8UnormSrgb, so the hardware
// blends in linear light and stores sRGB bytes. Lighting: one directional light plus ambient
// (Lambert), Blinn-Phong specular, and Schlick's Fresnel term, which raises opacity and
// brightness at grazing angles (glass mostly clear with bright edges, water with a sheen).

struct Globals {
    view_projection: mat4x4<f32>,
    // Camera position, m (w unused).
    eye: vec4<f32>,
    // Unit direction toward the light (w unused).
    light: vec4<f32>,
    // The background colour, linear RGBA.
    background: vec4<f32>,
    // (x, z) of the camera's target, m; the distances from it where the ground starts and
    // ends fading into the background, m.
    fade: vec4<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;

// Material ids, as `pipeline::material_id` writes them.
const GROUND: u32 = 0u;
const GLASS_FAR: u32 = 1u;
const GLASS_NEAR: u32 = 2u;
const LIQUID: u32 = 3u;
const PARTICLES: u32 = 4u;
const SHADOW: u32 = 5u;
const SOLID: u32 = 6u;

// The shading this pipeline does (`pipeline::Shading`), fixed when the pipeline is made so the
// driver compiles only that branch (a software rasteriser runs every branch of a shader whose
// branches depend on a vertex attribute): GROUND, SOLID, LIQUID, GLASS_FAR (both halves of
// a glass, told apart by the vertex's material), or PARTICLES (flat: particles and shadows).
override SHADING: u32 = GLASS_FAR;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
    // The glass's centre, m: GLASS_FAR keeps the fragments behind it (seen from the eye),
    // GLASS_NEAR those in front, so liquid drawn between the two lands inside the glass.
    @location(3) centre: vec3<f32>,
    @location(4) material: u32,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
    @location(3) centre: vec3<f32>,
    @location(4) @interpolate(flat) material: u32,
};

@vertex
fn vs_main(in: VertexIn) -> VertexOut {
    var out: VertexOut;
    out.clip = globals.view_projection * vec4<f32>(in.position, 1.0);
    out.world = in.position;
    out.normal = in.normal;
    out.color = in.color;
    out.centre = in.centre;
    out.material = in.material;
    return out;
}

fn schlick(f0: f32, cos_theta: f32) -> f32 {
    let m = 1.0 - clamp(cos_theta, 0.0, 1.0);
    return f0 + (1.0 - f0) * m * m * m * m * m;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let eye = globals.eye.xyz;
    if SHADING == GLASS_FAR {
        let in_front = dot(in.world - in.centre, eye - in.centre) > 0.0;
        if in_front != (in.material == GLASS_NEAR) {
            discard;
        }
    }
    if SHADING == PARTICLES {
        return in.color;
    }
    let v = normalize(eye - in.world);
    var n = normalize(in.normal);
    // Two-sided: the inside of a glass or of a stream is lit as seen.
    if dot(n, v) < 0.0 {
        n = -n;
    }
    let l = globals.light.xyz;
    let h = normalize(l + v);
    let diffuse = max(dot(n, l), 0.0);
    let n_dot_v = max(dot(n, v), 0.0);
    let ambient = 0.35;
    if SHADING == GROUND {
        // A table top that fades into the background with distance: no horizon.
        let lit = in.color.rgb * (ambient + 0.65 * diffuse);
        let far = smoothstep(globals.fade.z, globals.fade.w, distance(in.world.xz, globals.fade.xy));
        return vec4<f32>(mix(lit, globals.background.rgb, far), 1.0);
    }
    if SHADING == SOLID {
        // Brushed steel: the colour lit, a highlight, and the room reflected (bright above,
        // dimmer below).
        let r = reflect(-v, n);
        let room = mix(0.4, 1.0, smoothstep(-0.4, 0.6, r.y));
        let specular = pow(max(dot(n, h), 0.0), 40.0) * 0.6;
        let rgb = in.color.rgb * (0.2 * ambient + 0.3 * diffuse + 0.6 * room) + vec3<f32>(specular);
        return vec4<f32>(rgb, 1.0);
    }
    if SHADING == LIQUID {
        let fresnel = schlick(0.02, n_dot_v);
        let specular = pow(max(dot(n, h), 0.0), 80.0) * 0.8;
        let rgb = in.color.rgb * (ambient + 0.65 * diffuse) + vec3<f32>(specular + 0.5 * fresnel);
        let alpha = clamp(mix(in.color.a, 1.0, 0.7 * fresnel) + specular, 0.0, 1.0);
        return vec4<f32>(rgb, alpha);
    }
    // Glass.
    let fresnel = schlick(0.04, n_dot_v);
    let specular = pow(max(dot(n, h), 0.0), 120.0);
    let rgb = in.color.rgb * (ambient + 0.4 * diffuse) + vec3<f32>(specular + 0.8 * fresnel);
    let alpha = clamp(mix(in.color.a, 1.0, 0.85 * fresnel) + specular, 0.0, 1.0);
    return vec4<f32>(rgb, alpha);
}
