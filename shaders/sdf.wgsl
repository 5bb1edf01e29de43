// sdf.wgsl: instanced quads drawing segments, circles, rings, boxes, stars and triangles with
// analytic anti-aliasing from signed distances; dashes from the arc length. Pixel space, y down.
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
    let uv = corner(vertex_index);
    let p0 = inst.p0_p1.xy;
    let p1 = inst.p0_p1.zw;
    let p2 = inst.p2_size_stroke.xy;
    let size = inst.p2_size_stroke.z;
    let stroke_half = inst.p2_size_stroke.w;
    var px: vec2<f32>;
    if inst.kind == KIND_SEGMENT || inst.kind == KIND_EDGE {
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

// Five-pointed star, outer radius r, inner radius factor rf (Inigo Quilez), y up.
fn sd_star5(p_in: vec2<f32>, r: f32, rf: f32) -> f32 {
    let k1 = vec2<f32>(0.809016994375, -0.587785252292);
    let k2 = vec2<f32>(-k1.x, k1.y);
    var p = vec2<f32>(abs(p_in.x), p_in.y);
    p = p - 2.0 * max(dot(k1, p), 0.0) * k1;
    p = p - 2.0 * max(dot(k2, p), 0.0) * k2;
    p.x = abs(p.x);
    p.y = p.y - r;
    let ba = rf * vec2<f32>(-k1.y, k1.x) - vec2<f32>(0.0, 1.0);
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
fn inside_clip(frag: vec2<f32>, clip: vec4<f32>) -> bool {
    return frag.x >= clip.x && frag.y >= clip.y && frag.x < clip.z && frag.y < clip.w;
}

@fragment
fn fs_main(in: VsOut) -> @location(0) vec4<f32> {
    if !inside_clip(in.clip.xy, in.clip_px) {
        return vec4<f32>(0.0);
    }
    let p0 = in.p0_p1.xy;
    let p1 = in.p0_p1.zw;
    let size = in.p2_size_stroke.z;
    let stroke_half = in.p2_size_stroke.w;
    let dash_on = in.dash_s0.x;
    let dash_off = in.dash_s0.y;
    let s0 = in.dash_s0.z;
    if in.kind == KIND_SEGMENT || in.kind == KIND_EDGE {
        // Lines thinner than one pixel are drawn one pixel wide and fainter; edges are exact.
        var half = max(size, 0.5);
        var fade = min(size * 2.0, 1.0);
        if in.kind == KIND_EDGE {
            half = size;
            fade = 1.0;
        }
        let delta = p1 - p0;
        let len2 = dot(delta, delta);
        var t = 0.0;
        var dir = vec2<f32>(1.0, 0.0);
        if len2 > 1e-12 {
            t = clamp(dot(in.px - p0, delta) / len2, 0.0, 1.0);
            dir = delta / sqrt(len2);
        }
        let d = length(in.px - (p0 + t * delta)) - half;
        let s = s0 + dot(in.px - p0, dir);
        let cov = coverage(d) * dash_coverage(s, dash_on, dash_off) * fade;
        return premultiply(in.fill, cov);
    }
    if in.kind == KIND_CIRCLE {
        let rel = in.px - p0;
        let d = length(rel) - size;
        let fill = premultiply(in.fill, coverage(d));
        var stroke = vec4<f32>(0.0);
        if stroke_half > 0.0 {
            let half = max(stroke_half, 0.5);
            let fade = min(stroke_half * 2.0, 1.0);
            var angle = atan2(rel.y, rel.x);
            if angle < 0.0 {
                angle = angle + TAU;
            }
            let s = angle * size;
            let cov = coverage(abs(d) - half) * dash_coverage(s, dash_on, dash_off) * fade;
            stroke = premultiply(in.stroke, cov);
        }
        return stroke + fill * (1.0 - stroke.a);
    }
    if in.kind == KIND_BOX {
        return premultiply(in.fill, coverage(sd_box(in.px - p0, size)));
    }
    if in.kind == KIND_STAR {
        let rel = vec2<f32>(in.px.x - p0.x, p0.y - in.px.y);
        return premultiply(in.fill, coverage(sd_star5(rel, size, 0.45)));
    }
    // KIND_TRIANGLE
    let d = sd_triangle(in.px, p0, p1, in.p2_size_stroke.xy);
    return premultiply(in.fill, coverage(d));
}
