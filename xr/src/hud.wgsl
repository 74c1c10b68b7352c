// The head-up status: a few flat rectangles in normalized device coordinates, one instance each.

struct Hud {
    // x0, y0, x1, y1 in NDC (y up).
    rects: array<vec4<f32>, 20>,
    // Linear RGBA.
    colors: array<vec4<f32>, 20>,
}

@group(0) @binding(0) var<uniform> hud: Hud;

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
}

@vertex
fn vs_main(@builtin(vertex_index) corner: u32, @builtin(instance_index) rect: u32) -> VertexOut {
    let r = hud.rects[rect];
    // Triangle strip: (x0, y1), (x0, y0), (x1, y1), (x1, y0).
    let x = select(r.x, r.z, corner >= 2u);
    let y = select(r.w, r.y, (corner & 1u) == 1u);
    var out: VertexOut;
    out.clip = vec4<f32>(x, y, 0.0, 1.0);
    out.color = hud.colors[rect];
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    return in.color;
}
