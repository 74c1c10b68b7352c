// The camera plane: a quad in an eye's view showing the camera image, undistorted per pixel.
//
// Each fragment knows the ideal (pinhole) normalized camera coordinates it shows; the plumb_bob
// model says where the lens put that point in the received image, and that is where we sample.

struct Plane {
    clip_from_view: mat4x4<f32>,
    // Corner positions in the eye's optical frame, triangle-strip order.
    corners: array<vec4<f32>, 4>,
    // xy: undistorted normalized camera coordinates at each corner.
    normalized: array<vec4<f32>, 4>,
    // fx, fy, cx, cy of one eye's image, pixels.
    focal_principal: vec4<f32>,
    // Image width and height in pixels, then the texture's u offset and u scale (side-by-side).
    size_and_u: vec4<f32>,
    // k1, k2, p1, p2.
    k1_k2_p1_p2: vec4<f32>,
    // k3, unused.
    k3: vec4<f32>,
    // Texture u limits of this eye's image, half a texel inside its edges.
    u_range: vec4<f32>,
}

@group(0) @binding(0) var<uniform> plane: Plane;
@group(1) @binding(0) var frame: texture_2d<f32>;
@group(1) @binding(1) var frame_sampler: sampler;

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) normalized: vec2<f32>,
}

@vertex
fn vs_main(@builtin(vertex_index) index: u32) -> VertexOut {
    var out: VertexOut;
    out.clip = plane.clip_from_view * plane.corners[index];
    out.normalized = plane.normalized[index].xy;
    return out;
}

fn distort(p: vec2<f32>) -> vec2<f32> {
    let k1 = plane.k1_k2_p1_p2.x;
    let k2 = plane.k1_k2_p1_p2.y;
    let p1 = plane.k1_k2_p1_p2.z;
    let p2 = plane.k1_k2_p1_p2.w;
    let k3 = plane.k3.x;
    let r2 = dot(p, p);
    let radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
    return vec2<f32>(
        p.x * radial + 2.0 * p1 * p.x * p.y + p2 * (r2 + 2.0 * p.x * p.x),
        p.y * radial + p1 * (r2 + 2.0 * p.y * p.y) + 2.0 * p2 * p.x * p.y,
    );
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let d = distort(in.normalized);
    let pixel = plane.focal_principal.xy * d + plane.focal_principal.zw;
    // Pixel centres sit at integer coordinates; the image spans [-0.5, size - 0.5].
    let uv = (pixel + 0.5) / plane.size_and_u.xy;
    // Keep linear filtering inside this eye's part of the texture (one half when side by side).
    let u = clamp(plane.size_and_u.z + uv.x * plane.size_and_u.w, plane.u_range.x, plane.u_range.y);
    // Sample unconditionally, then blank what the lens did not see: no branch around the
    // sample, which software rasterizers run much faster.
    let color = textureSampleLevel(frame, frame_sampler, vec2<f32>(u, uv.y), 0.0);
    let outside = any(uv < vec2<f32>(0.0)) || any(uv > vec2<f32>(1.0));
    return select(color, vec4<f32>(0.0, 0.0, 0.0, 1.0), outside);
}
