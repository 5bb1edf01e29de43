// text.wgsl: glyph quads, six plain vertices each (no instancing: Mesa's llvmpipe/lavapipe run
// their vertex pipeline once per instance), sampling the R8 glyph-mask atlas texel by texel.
// Pixel space, y down. Colours are straight sRGB bytes / 255 blended as they are (alpha
// blending, the target is Rgba8Unorm): the same arithmetic as glyphon's web colour mode.

struct Globals {
    viewport_px: vec2<f32>,
    _pad: vec2<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;
@group(1) @binding(0) var atlas: texture_2d<f32>;

struct VsIn {
    @location(0) px: vec2<f32>,
    @location(1) texel: vec2<f32>,
    @location(2) color: vec4<f32>,
};

struct VsOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) texel: vec2<f32>,
    @location(1) @interpolate(flat) color: vec4<f32>,
};

@vertex
fn vs_main(in: VsIn) -> VsOut {
    var out: VsOut;
    let ndc = vec2<f32>(in.px.x / globals.viewport_px.x * 2.0 - 1.0, 1.0 - in.px.y / globals.viewport_px.y * 2.0);
    out.clip = vec4<f32>(ndc, 0.0, 1.0);
    out.texel = in.texel;
    out.color = in.color;
    return out;
}

// Quads lie on whole pixels and map one pixel to one texel: at a pixel centre the texel
// coordinate is the texel's centre, so flooring it picks that texel (nearest sampling).
@fragment
fn fs_main(in: VsOut) -> @location(0) vec4<f32> {
    let mask = textureLoad(atlas, vec2<i32>(floor(in.texel)), 0).r;
    return vec4<f32>(in.color.rgb, in.color.a * mask);
}
