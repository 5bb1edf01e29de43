// sdf.wgsl: quads (six vertices each) drawing segments, circles, rings, boxes, stars and triangles with
// analytic anti-aliasing from signed distances; dashes from the arc length. Pixel space, y down.
// One vertex stage, one fragment entry point per primitive (fs_segment, fs_segment_dashed,
// fs_circle, fs_circle_dashed, fs_box, fs_star, fs_arrow), each its own pipeline: llvmpipe
// evaluates every side of a branch, so one uber-shader cost every primitive the sum of all.
// Output is premultiplied alpha (blend One, OneMinusSrcAlpha). Colours are sRGB bytes / 255,
// blended as they are (the target is Rgba8Unorm, not sRGB).

struct Globals {
    viewport_px: vec2<f32>,
    _pad: vec2<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;

const KIND_SEGMENT: u32 = 0u;
const KIND_CIRCLE: u32 = 1u;
const KIND_BOX: u32 = 2u;
const KIND_STAR: u32 = 3u;
const KIND_TRIANGLE: u32 = 4u;
// A segment of exact half width (may be 0): anti-aliasing fringe of a polygon fill's outline.
const KIND_EDGE: u32 = 5u;
// An arrow's shaft: a solid segment drawn by fs_arrow with the arrow heads (one draw for a run
// of arrows instead of two per arrow).
const KIND_ARROW_SHAFT: u32 = 6u;
const TAU: f32 = 6.283185307179586;

struct Instance {
    @location(0) p0_p1: vec4<f32>,
    @location(1) p2_size_stroke: vec4<f32>,
    @location(2) dash_s0: vec3<f32>,
    @location(3) kind: u32,
    @location(4) fill: vec4<f32>,
    @location(5) stroke: vec4<f32>,
    @location(6) clip_px: vec4<f32>,
};

struct VsOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) px: vec2<f32>,
    @location(1) @interpolate(flat) p0_p1: vec4<f32>,
    @location(2) @interpolate(flat) p2_size_stroke: vec4<f32>,
    @location(3) @interpolate(flat) dash_s0: vec3<f32>,
    @location(4) @interpolate(flat) kind: u32,
    @location(5) @interpolate(flat) fill: vec4<f32>,
    @location(6) @interpolate(flat) stroke: vec4<f32>,
    @location(7) @interpolate(flat) clip_px: vec4<f32>,
};

fn corner(vertex_index: u32) -> vec2<f32> {
    // Two triangles of a unit quad, corners in {0,1}^2.
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(0.0, 0.0), vec2<f32>(1.0, 0.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(0.0, 0.0), vec2<f32>(1.0, 1.0), vec2<f32>(0.0, 1.0),
    );
    return corners[vertex_index];
}

@vertex
fn vs_main(@builtin(vertex_index) vertex_index: u32, inst: Instance) -> VsOut {
    // Six vertices per primitive, each carrying the primitive's data (no instancing: Mesa's
    // llvmpipe/lavapipe run their whole vertex pipeline once per instance, ~10 us each).
    let uv = corner(vertex_index % 6u);
    let p0 = inst.p0_p1.xy;
    let p1 = inst.p0_p1.zw;
    let p2 = inst.p2_size_stroke.xy;
    let size = inst.p2_size_stroke.z;
    let stroke_half = inst.p2_size_stroke.w;
    var px: vec2<f32>;
    if inst.kind == KIND_SEGMENT || inst.kind == KIND_EDGE || inst.kind == KIND_ARROW_SHAFT {
        let delta = p1 - p0;
        let len = length(delta);
        var dir = vec2<f32>(1.0, 0.0);
        if len > 1e-6 {
            dir = delta / len;
        }
        let normal = vec2<f32>(-dir.y, dir.x);
        let extent = max(size, 0.5) + 1.0;
        let along = mix(-extent, len + extent, uv.x);
        let across = mix(-extent, extent, uv.y);
        px = p0 + dir * along + normal * across;
    } else {
        var lo = p0 - vec2<f32>(size + stroke_half + 1.0);
        var hi = p0 + vec2<f32>(size + stroke_half + 1.0);
        if inst.kind == KIND_TRIANGLE {
            lo = min(min(p0, p1), p2) - vec2<f32>(1.0);
            hi = max(max(p0, p1), p2) + vec2<f32>(1.0);
        }
        px = mix(lo, hi, uv);
    }
    var out: VsOut;
    let ndc = vec2<f32>(px.x / globals.viewport_px.x * 2.0 - 1.0, 1.0 - px.y / globals.viewport_px.y * 2.0);
    out.clip = vec4<f32>(ndc, 0.0, 1.0);
    out.px = px;
    out.p0_p1 = inst.p0_p1;
    out.p2_size_stroke = inst.p2_size_stroke;
    out.dash_s0 = inst.dash_s0;
    out.kind = inst.kind;
    out.fill = inst.fill;
    out.stroke = inst.stroke;
    out.clip_px = inst.clip_px;
    return out;
}

// Signed distance along the arc to the nearest dash (negative inside); CPU twin in dash.rs.
fn dash_signed_distance(s: f32, on: f32, off: f32) -> f32 {
    let period = on + off;
    let phase = s - period * floor(s / period);
    if phase < on {
        return -min(phase, on - phase);
    }
    return min(phase - on, period - phase);
}

fn dash_coverage(s: f32, on: f32, off: f32) -> f32 {
    if on <= 0.0 || off <= 0.0 {
        return 1.0;
    }
    return clamp(0.5 - dash_signed_distance(s, on, off), 0.0, 1.0);
}

fn coverage(d: f32) -> f32 {
    return clamp(0.5 - d, 0.0, 1.0);
}

fn sd_box(p: vec2<f32>, half: f32) -> f32 {
    let q = abs(p) - vec2<f32>(half);
    return length(max(q, vec2<f32>(0.0))) + min(max(q.x, q.y), 0.0);
}

// The star's mirror directions (module constants: as function-local constant vectors they trip
// naga's pipeline-constant pass, "ExpressionAlreadyInScope").
const STAR_K1: vec2<f32> = vec2<f32>(0.809016994375, -0.587785252292);
const STAR_K2: vec2<f32> = vec2<f32>(-0.809016994375, -0.587785252292);

// Five-pointed star, outer radius r, inner radius factor rf (Inigo Quilez), y up.
fn sd_star5(p_in: vec2<f32>, r: f32, rf: f32) -> f32 {
    var p = vec2<f32>(abs(p_in.x), p_in.y);
    p = p - 2.0 * max(dot(STAR_K1, p), 0.0) * STAR_K1;
    p = p - 2.0 * max(dot(STAR_K2, p), 0.0) * STAR_K2;
    p.x = abs(p.x);
    p.y = p.y - r;
    let ba = rf * vec2<f32>(-STAR_K1.y, STAR_K1.x) - vec2<f32>(0.0, 1.0);
    let h = clamp(dot(p, ba) / dot(ba, ba), 0.0, r);
    return length(p - ba * h) * sign(p.y * ba.x - p.x * ba.y);
}

// Triangle (Inigo Quilez).
fn sd_triangle(p: vec2<f32>, p0: vec2<f32>, p1: vec2<f32>, p2: vec2<f32>) -> f32 {
    let e0 = p1 - p0;
    let e1 = p2 - p1;
    let e2 = p0 - p2;
    let v0 = p - p0;
    let v1 = p - p1;
    let v2 = p - p2;
    let pq0 = v0 - e0 * clamp(dot(v0, e0) / dot(e0, e0), 0.0, 1.0);
    let pq1 = v1 - e1 * clamp(dot(v1, e1) / dot(e1, e1), 0.0, 1.0);
    let pq2 = v2 - e2 * clamp(dot(v2, e2) / dot(e2, e2), 0.0, 1.0);
    let s = sign(e0.x * e2.y - e0.y * e2.x);
    let d = min(min(vec2<f32>(dot(pq0, pq0), s * (v0.x * e0.y - v0.y * e0.x)),
                    vec2<f32>(dot(pq1, pq1), s * (v1.x * e1.y - v1.y * e1.x))),
                    vec2<f32>(dot(pq2, pq2), s * (v2.x * e2.y - v2.y * e2.x)));
    return -sqrt(d.x) * sign(d.y);
}

fn premultiply(color: vec4<f32>, cov: f32) -> vec4<f32> {
    let a = color.a * cov;
    return vec4<f32>(color.rgb * a, a);
}

// Whether the pixel centre `frag` lies in the clip rectangle [x0, y0, x1, y1). The scissor
// rectangle alone is not enough: Mesa llvmpipe/lavapipe let samples of the pixel column left of a
// scissor edge through under MSAA.
// The renderer turns the test off (clip_test = false) when it draws without MSAA, where the
// scissor rectangle is exact.
override clip_test: bool = true;

fn inside_clip(frag: vec2<f32>, clip: vec4<f32>) -> bool {
    return !clip_test || frag.x >= clip.x && frag.y >= clip.y && frag.x < clip.z && frag.y < clip.w;
}

fn clip_factor(in: VsOut) -> f32 {
    return select(0.0, 1.0, inside_clip(in.clip.xy, in.clip_px));
}

// Segments and polygon-fringe edges; `dashed` is a compile-time constant at each call, so each
// entry point below compiles to straight-line code (llvmpipe runs both sides of a branch).
fn segment_color(in: VsOut, dashed: bool) -> vec4<f32> {
    let p0 = in.p0_p1.xy;
    let p1 = in.p0_p1.zw;
    let size = in.p2_size_stroke.z;
    // Lines thinner than one pixel are drawn one pixel wide and fainter; edges are exact.
    let is_edge = in.kind == KIND_EDGE;
    let half = select(max(size, 0.5), size, is_edge);
    let fade = select(min(size * 2.0, 1.0), 1.0, is_edge);
    let delta = p1 - p0;
    let len2 = max(dot(delta, delta), 1e-12);
    let t = clamp(dot(in.px - p0, delta) / len2, 0.0, 1.0);
    let d = length(in.px - (p0 + t * delta)) - half;
    var cov = coverage(d) * fade * clip_factor(in);
    if dashed {
        let dir = delta * inverseSqrt(len2);
        let s = in.dash_s0.z + dot(in.px - p0, dir);
        cov = cov * dash_coverage(s, in.dash_s0.x, in.dash_s0.y);
    }
    return premultiply(in.fill, cov);
}

@fragment
fn fs_segment(in: VsOut) -> @location(0) vec4<f32> {
    return segment_color(in, false);
}

@fragment
fn fs_segment_dashed(in: VsOut) -> @location(0) vec4<f32> {
    return segment_color(in, true);
}

// A disc with an optional ring stroke of half width p2_size_stroke.w (dashed by arc length).
fn circle_color(in: VsOut, dashed: bool) -> vec4<f32> {
    let size = in.p2_size_stroke.z;
    let stroke_half = in.p2_size_stroke.w;
    let rel = in.px - in.p0_p1.xy;
    let d = length(rel) - size;
    let keep = clip_factor(in);
    let fill = premultiply(in.fill, coverage(d) * keep);
    let half = max(stroke_half, 0.5);
    let fade = min(stroke_half * 2.0, 1.0);
    var cov = coverage(abs(d) - half) * fade * keep;
    if dashed {
        var angle = atan2(rel.y, rel.x);
        angle = select(angle, angle + TAU, angle < 0.0);
        cov = cov * dash_coverage(angle * size, in.dash_s0.x, in.dash_s0.y);
    }
    let stroke = premultiply(in.stroke, cov);
    return stroke + fill * (1.0 - stroke.a);
}

@fragment
fn fs_circle(in: VsOut) -> @location(0) vec4<f32> {
    return circle_color(in, false);
}

@fragment
fn fs_circle_dashed(in: VsOut) -> @location(0) vec4<f32> {
    return circle_color(in, true);
}

@fragment
fn fs_box(in: VsOut) -> @location(0) vec4<f32> {
    return premultiply(in.fill, coverage(sd_box(in.px - in.p0_p1.xy, in.p2_size_stroke.z)) * clip_factor(in));
}

@fragment
fn fs_star(in: VsOut) -> @location(0) vec4<f32> {
    let rel = vec2<f32>(in.px.x - in.p0_p1.x, in.p0_p1.y - in.px.y);
    return premultiply(in.fill, coverage(sd_star5(rel, in.p2_size_stroke.z, 0.45)) * clip_factor(in));
}

fn triangle_color(in: VsOut) -> vec4<f32> {
    let d = sd_triangle(in.px, in.p0_p1.xy, in.p0_p1.zw, in.p2_size_stroke.xy);
    return premultiply(in.fill, coverage(d) * clip_factor(in));
}

// Arrows: heads (triangles) and shafts (solid segments), each computed as by its own program.
@fragment
fn fs_arrow(in: VsOut) -> @location(0) vec4<f32> {
    return select(triangle_color(in), segment_color(in, false), in.kind == KIND_ARROW_SHAFT);
}
