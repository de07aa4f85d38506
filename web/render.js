// A small WebGL2 renderer of the scene's meshes (World.scene_meshes), with the materials of
// the native renderer (rust/pourkit-render/src/shader.wgsl): one directional light plus
// ambient (Lambert), Blinn-Phong highlights and Schlick's Fresnel term on glass and liquid;
// the ground opaque first, then every transparent mesh farthest first, a glass as its far
// half and later its near half (so liquid inside it lands between them). One difference: the
// canvas is not an sRGB target, so the shader encodes sRGB itself and blending happens on the
// encoded values (the native renderer blends in linear light).

const VERTEX = `#version 300 es
uniform mat4 view_projection;
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec4 color;
out vec3 v_world;
out vec3 v_normal;
out vec4 v_color;
void main() {
  gl_Position = view_projection * vec4(position, 1.0);
  v_world = position;
  v_normal = normal;
  v_color = color;
}`;

const FRAGMENT = `#version 300 es
precision highp float;
uniform vec3 eye;
uniform vec3 light;
uniform vec3 centre;
uniform int material;
in vec3 v_world;
in vec3 v_normal;
in vec4 v_color;
out vec4 out_color;
const int GROUND = 0, GLASS_FAR = 1, GLASS_NEAR = 2, LIQUID = 3, PARTICLES = 4;
float schlick(float f0, float c) {
  float m = 1.0 - clamp(c, 0.0, 1.0);
  return f0 + (1.0 - f0) * m * m * m * m * m;
}
vec3 srgb(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(0.0031308, c));
}
vec4 shade() {
  if (material == GLASS_FAR || material == GLASS_NEAR) {
    bool in_front = dot(v_world - centre, eye - centre) > 0.0;
    if (in_front != (material == GLASS_NEAR)) discard;
  }
  if (material == PARTICLES) return v_color;
  vec3 v = normalize(eye - v_world);
  vec3 n = normalize(v_normal);
  if (dot(n, v) < 0.0) n = -n;  // two-sided: the inside of a glass is lit as seen
  vec3 h = normalize(light + v);
  float diffuse = max(dot(n, light), 0.0);
  float n_dot_v = max(dot(n, v), 0.0);
  float ambient = 0.35;
  if (material == GROUND) return vec4(v_color.rgb * (ambient + 0.65 * diffuse), 1.0);
  if (material == LIQUID) {
    float fresnel = schlick(0.02, n_dot_v);
    float specular = pow(max(dot(n, h), 0.0), 80.0) * 0.8;
    vec3 rgb = v_color.rgb * (ambient + 0.65 * diffuse) + vec3(specular + 0.5 * fresnel);
    return vec4(rgb, clamp(mix(v_color.a, 1.0, 0.7 * fresnel) + specular, 0.0, 1.0));
  }
  float fresnel = schlick(0.04, n_dot_v);
  float specular = pow(max(dot(n, h), 0.0), 120.0);
  vec3 rgb = v_color.rgb * (ambient + 0.4 * diffuse) + vec3(specular + 0.8 * fresnel);
  return vec4(rgb, clamp(mix(v_color.a, 1.0, 0.85 * fresnel) + specular, 0.0, 1.0));
}
void main() {
  vec4 c = shade();
  out_color = vec4(srgb(c.rgb), c.a);
}`;

const MATERIAL = { ground: 0, glass: 1, held_liquid: 3, stream: 3, droplets: 3, dense_particles: 4 };
// Toward the light: from above, to the right and in front of a camera on +Z (the native one).
const LIGHT = normalize([0.4, 1.0, 0.6]);

function normalize(v) {
  const l = Math.hypot(v[0], v[1], v[2]);
  return [v[0] / l, v[1] / l, v[2] / l];
}

function sub(a, b) {
  return [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
}

function cross(a, b) {
  return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
}

function dot(a, b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// Column-major 4×4 matrices, right-handed, depth in [-1, 1] (GL's clip space).
function lookAt(eye, target, up) {
  const f = normalize(sub(target, eye));
  const s = normalize(cross(f, up));
  const u = cross(s, f);
  return [s[0], u[0], -f[0], 0, s[1], u[1], -f[1], 0, s[2], u[2], -f[2], 0,
    -dot(s, eye), -dot(u, eye), dot(f, eye), 1];
}

function perspective(fovY, aspect, near, far) {
  const t = 1 / Math.tan(fovY / 2);
  return [t / aspect, 0, 0, 0, 0, t, 0, 0, 0, 0, (far + near) / (near - far), -1,
    0, 0, (2 * far * near) / (near - far), 0];
}

function multiply(a, b) {
  const out = new Array(16).fill(0);
  for (let c = 0; c < 4; c++) {
    for (let r = 0; r < 4; r++) {
      for (let k = 0; k < 4; k++) out[c * 4 + r] += a[k * 4 + r] * b[c * 4 + k];
    }
  }
  return out;
}

function invert(m) {
  // Gauss-Jordan on a copy: the view-projection is well conditioned.
  const a = [];
  for (let r = 0; r < 4; r++) {
    a.push([m[r], m[4 + r], m[8 + r], m[12 + r], r === 0 ? 1 : 0, r === 1 ? 1 : 0, r === 2 ? 1 : 0, r === 3 ? 1 : 0]);
  }
  for (let c = 0; c < 4; c++) {
    let p = c;
    for (let r = c + 1; r < 4; r++) if (Math.abs(a[r][c]) > Math.abs(a[p][c])) p = r;
    [a[c], a[p]] = [a[p], a[c]];
    const d = a[c][c];
    for (let k = 0; k < 8; k++) a[c][k] /= d;
    for (let r = 0; r < 4; r++) {
      if (r === c) continue;
      const f = a[r][c];
      for (let k = 0; k < 8; k++) a[r][k] -= f * a[c][k];
    }
  }
  const out = new Array(16);
  for (let r = 0; r < 4; r++) for (let c = 0; c < 4; c++) out[c * 4 + r] = a[r][4 + c];
  return out;
}

function transform(m, p) {
  const x = m[0] * p[0] + m[4] * p[1] + m[8] * p[2] + m[12];
  const y = m[1] * p[0] + m[5] * p[1] + m[9] * p[2] + m[13];
  const z = m[2] * p[0] + m[6] * p[1] + m[10] * p[2] + m[14];
  const w = m[3] * p[0] + m[7] * p[1] + m[11] * p[2] + m[15];
  return [x / w, y / w, z / w];
}

function compile(gl, type, source) {
  const shader = gl.createShader(type);
  gl.shaderSource(shader, source);
  gl.compileShader(shader);
  if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS)) {
    throw new Error(`shader: ${gl.getShaderInfoLog(shader)}`);
  }
  return shader;
}

// A mesh's vertex centroid and bounding-sphere radius, as the native renderer orders draws.
function bounds(positions) {
  const n = positions.length / 3;
  const c = [0, 0, 0];
  for (let i = 0; i < positions.length; i += 3) {
    c[0] += positions[i];
    c[1] += positions[i + 1];
    c[2] += positions[i + 2];
  }
  c[0] /= n;
  c[1] /= n;
  c[2] /= n;
  let r2 = 0;
  for (let i = 0; i < positions.length; i += 3) {
    const dx = positions[i] - c[0], dy = positions[i + 1] - c[1], dz = positions[i + 2] - c[2];
    r2 = Math.max(r2, dx * dx + dy * dy + dz * dz);
  }
  return { centre: c, radius: Math.sqrt(r2) };
}

export class Renderer {
  constructor(canvas) {
    const gl = canvas.getContext("webgl2", { antialias: !new URLSearchParams(location.search).has("noaa"), alpha: false, preserveDrawingBuffer: false });
    if (!gl) throw new Error("this browser has no WebGL2");
    this.gl = gl;
    this.canvas = canvas;
    const program = gl.createProgram();
    gl.attachShader(program, compile(gl, gl.VERTEX_SHADER, VERTEX));
    gl.attachShader(program, compile(gl, gl.FRAGMENT_SHADER, FRAGMENT));
    gl.linkProgram(program);
    if (!gl.getProgramParameter(program, gl.LINK_STATUS)) {
      throw new Error(`program: ${gl.getProgramInfoLog(program)}`);
    }
    this.program = program;
    this.uniforms = {};
    for (const name of ["view_projection", "eye", "light", "centre", "material"]) {
      this.uniforms[name] = gl.getUniformLocation(program, name);
    }
    this.slots = new Map(); // by mesh name: its vertex array and buffers, reused each frame
    this.camera = { position: [0.18, 0.36, 0.78], target: [0.18, 0.13, 0.0], fovY: 38 };
    this.viewProjection = null;
    this.pixel = new Uint8Array(4);
  }

  // The view-projection of the camera for the canvas's current size.
  update() {
    const { width, height } = this.canvas;
    const c = this.camera;
    // A narrow (portrait) canvas widens the view so that the tap, the cup and the beaker
    // (x from -0.07 to 0.43 m, 0.85 m away) stay in sight.
    const aspect = width / height;
    const fovY = Math.max((c.fovY * Math.PI) / 180, 2 * Math.atan(0.25 / (0.85 * aspect)));
    const projection = perspective(fovY, aspect, 0.01, 20);
    this.viewProjection = multiply(projection, lookAt(c.position, c.target, [0, 1, 0]));
    this.inverse = invert(this.viewProjection);
  }

  // Canvas pixel (CSS pixels from its top left) of world point `p`.
  project(p) {
    const [x, y] = transform(this.viewProjection, p);
    const rect = this.canvas.getBoundingClientRect();
    return [((x + 1) / 2) * rect.width, ((1 - y) / 2) * rect.height];
  }

  // The world ray under canvas pixel (x, y) (CSS pixels) meets the plane z = `z` there.
  unproject(x, y, z) {
    const rect = this.canvas.getBoundingClientRect();
    const nx = (2 * x) / rect.width - 1, ny = 1 - (2 * y) / rect.height;
    const a = transform(this.inverse, [nx, ny, -1]);
    const b = transform(this.inverse, [nx, ny, 1]);
    const t = (z - a[2]) / (b[2] - a[2]);
    return [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), z];
  }

  slot(name) {
    let s = this.slots.get(name);
    if (!s) {
      const gl = this.gl;
      s = { vao: gl.createVertexArray(), buffers: [0, 1, 2, 3].map(() => gl.createBuffer()), used: true };
      gl.bindVertexArray(s.vao);
      [3, 3, 4].forEach((size, i) => {
        gl.bindBuffer(gl.ARRAY_BUFFER, s.buffers[i]);
        gl.enableVertexAttribArray(i);
        gl.vertexAttribPointer(i, size, gl.FLOAT, false, 0, 0);
      });
      gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, s.buffers[3]);
      gl.bindVertexArray(null);
      this.slots.set(name, s);
    }
    return s;
  }

  // Waits until the frame is drawn (reads one pixel back: glFinish does not wait in Chromium,
  // whose GL runs in another process), so the panel's draw time is the drawing's.
  sync() {
    const gl = this.gl;
    gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, this.pixel);
  }

  // Draws `meshes` (plain objects: name, role, positions, normals, colors, indices).
  draw(meshes) {
    const gl = this.gl;
    this.update();
    gl.viewport(0, 0, this.canvas.width, this.canvas.height);
    gl.clearColor(1, 1, 1, 1);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    gl.enable(gl.DEPTH_TEST);
    gl.useProgram(this.program);
    const eye = this.camera.position;
    gl.uniformMatrix4fv(this.uniforms.view_projection, false, this.viewProjection);
    gl.uniform3fv(this.uniforms.eye, eye);
    gl.uniform3fv(this.uniforms.light, LIGHT);
    for (const s of this.slots.values()) s.used = false;
    const opaque = [], transparent = [];
    for (const m of meshes) {
      const s = this.slot(m.name);
      s.used = true;
      gl.bindVertexArray(s.vao);
      [m.positions, m.normals, m.colors].forEach((data, i) => {
        gl.bindBuffer(gl.ARRAY_BUFFER, s.buffers[i]);
        gl.bufferData(gl.ARRAY_BUFFER, data, gl.DYNAMIC_DRAW);
      });
      gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, m.indices, gl.DYNAMIC_DRAW);
      const b = bounds(m.positions);
      const distance = Math.hypot(...sub(b.centre, eye));
      const draw = { slot: s, count: m.indices.length, centre: b.centre, material: MATERIAL[m.role], distance };
      if (m.role === "ground") opaque.push(draw);
      else if (m.role === "glass") {
        transparent.push({ ...draw, material: 1, distance: distance + b.radius });
        transparent.push({ ...draw, material: 2, distance: distance - b.radius });
      } else transparent.push({ ...draw, farFirst: true });
    }
    transparent.sort((a, b) => b.distance - a.distance);
    const issue = (d) => {
      gl.bindVertexArray(d.slot.vao);
      gl.uniform3fv(this.uniforms.centre, d.centre);
      gl.uniform1i(this.uniforms.material, d.material);
      if (d.farFirst) {
        // A stream seen from above or below overlaps itself on screen: its far faces first, then
        // its near ones, so no ring's far side is blended over the next ring's near side.
        gl.enable(gl.CULL_FACE);
        gl.cullFace(gl.FRONT);
        gl.drawElements(gl.TRIANGLES, d.count, gl.UNSIGNED_INT, 0);
        gl.cullFace(gl.BACK);
        gl.drawElements(gl.TRIANGLES, d.count, gl.UNSIGNED_INT, 0);
        gl.disable(gl.CULL_FACE);
      } else {
        gl.drawElements(gl.TRIANGLES, d.count, gl.UNSIGNED_INT, 0);
      }
    };
    gl.disable(gl.BLEND);
    gl.depthMask(true);
    opaque.forEach(issue);
    gl.enable(gl.BLEND);
    gl.blendFunc(gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA);
    gl.depthMask(false);
    transparent.forEach(issue);
    gl.depthMask(true);
    gl.bindVertexArray(null);
    for (const [name, s] of this.slots) {
      if (!s.used) {
        gl.deleteVertexArray(s.vao);
        s.buffers.forEach((b) => gl.deleteBuffer(b));
        this.slots.delete(name);
      }
    }
  }
}
