// fill.wgsl: triangles (tessellated polygons, half-planes, bands, panel backgrounds) in pixel
// space, y down, premultiplied colours, clipped to a pixel rectangle. Half-plane and band edges
// are anti-aliased analytically from up to two edge planes; polygon outlines by an SDF fringe
// drawn with sdf.wgsl. Hatched polygons carry their stripe spacing and width in the planes' w and
// are drawn by fs_hatch (a pipeline of its own: llvmpipe runs both sides of every branch).

struct Globals {
    viewport_px: vec2<f32>,
    _pad: vec2<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;

struct VsIn {
    @location(0) px: vec2<f32>,
    @location(1) color: vec4<f32>,
    @location(2) clip_px: vec4<f32>,
    @location(3) plane0: vec4<f32>,
    @location(4) plane1: vec4<f32>,
};

struct VsOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
    @location(1) @interpolate(flat) clip_px: vec4<f32>,
    @location(2) @interpolate(flat) plane0: vec4<f32>,
    @location(3) @interpolate(flat) plane1: vec4<f32>,
};

@vertex
fn vs_main(in: VsIn) -> VsOut {
    var out: VsOut;
    let ndc = vec2<f32>(in.px.x / globals.viewport_px.x * 2.0 - 1.0, 1.0 - in.px.y / globals.viewport_px.y * 2.0);
    out.clip = vec4<f32>(ndc, 0.0, 1.0);
    out.color = in.color;
    out.clip_px = in.clip_px;
    out.plane0 = in.plane0;
    out.plane1 = in.plane1;
    return out;
}

// Whether to test pixel centres against clip_px: only needed under MSAA (see sdf.wgsl); the
// renderer sets it per pipeline.
override clip_test: bool = true;

// Coverage of the clip rectangle and up to two anti-aliased straight edges (half-plane and band
// boundaries): plane = (unit normal, offset, _) in pixels, signed distance = dot(n, p) - offset.
fn edge_coverage(in: VsOut) -> f32 {
    let frag = in.clip.xy;
    let c = in.clip_px;
    let inside = !clip_test || (frag.x >= c.x && frag.y >= c.y && frag.x < c.z && frag.y < c.w);
    let d0 = dot(in.plane0.xy, frag) - in.plane0.z;
    let d1 = dot(in.plane1.xy, frag) - in.plane1.z;
    return select(0.0, 1.0, inside) * clamp(0.5 - d0, 0.0, 1.0) * clamp(0.5 - d1, 0.0, 1.0);
}

// Polygons, half-planes, bands, backgrounds.
@fragment
fn fs_main(in: VsOut) -> @location(0) vec4<f32> {
    return in.color * edge_coverage(in);
}

// Hatching: plane0.w = stripe spacing, plane1.w = stripe half width (pixels); stripes run along
// the pixel diagonal x - y = const, anti-aliased by their distance.
@fragment
fn fs_hatch(in: VsOut) -> @location(0) vec4<f32> {
    let frag = in.clip.xy;
    let spacing = in.plane0.w;
    let s = (frag.x - frag.y) * 0.70710678;
    let m = s - spacing * floor(s / spacing);
    let d = min(m, spacing - m) - in.plane1.w;
    return in.color * (edge_coverage(in) * clamp(0.5 - d, 0.0, 1.0));
}
