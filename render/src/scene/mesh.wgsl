// Lit meshes: per-instance transform and colour, Lambert shading plus ambient.

struct View {
    clip_from_world: mat4x4<f32>,
    // xyz: unit direction towards the light, world frame; w: ambient fraction.
    light: vec4<f32>,
}

@group(0) @binding(0) var<uniform> view: View;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) world_from_mesh_0: vec4<f32>,
    @location(3) world_from_mesh_1: vec4<f32>,
    @location(4) world_from_mesh_2: vec4<f32>,
    @location(5) world_from_mesh_3: vec4<f32>,
    // Columns of the inverse transpose of world_from_mesh's 3x3 part.
    @location(6) normal_0: vec3<f32>,
    @location(7) normal_1: vec3<f32>,
    @location(8) normal_2: vec3<f32>,
    @location(9) color: vec4<f32>,
}

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) normal_world: vec3<f32>,
    @location(1) color: vec4<f32>,
}

@vertex
fn vs_main(in: VertexIn) -> VertexOut {
    let world_from_mesh = mat4x4<f32>(
        in.world_from_mesh_0, in.world_from_mesh_1, in.world_from_mesh_2, in.world_from_mesh_3,
    );
    let normal_from_mesh = mat3x3<f32>(in.normal_0, in.normal_1, in.normal_2);
    var out: VertexOut;
    out.clip = view.clip_from_world * world_from_mesh * vec4<f32>(in.position, 1.0);
    out.normal_world = normal_from_mesh * in.normal;
    out.color = in.color;
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let n = normalize(in.normal_world);
    let ambient = view.light.w;
    let diffuse = max(dot(n, view.light.xyz), 0.0);
    return vec4<f32>(in.color.rgb * (ambient + (1.0 - ambient) * diffuse), in.color.a);
}
