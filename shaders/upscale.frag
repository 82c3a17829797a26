#version 330 core
// The 3D frame, rendered at the render scale, brought to the output size: bilinear from the
// four source texels around the pixel, fetched whole (a texelFetch costs a CPU rasteriser a
// quarter of a filtered tap), then, with SHARPEN, contrast-adaptive sharpening from the same
// four: the bilinear value is pushed away from their mean (which is what bilinear blurs
// towards), by less where the four span more of the range, and kept within their min and
// max, so edges gain contrast without halos. The source is gamma-encoded, as displayed.
// COPY: a source of the output's size (post effects drew at scale 1), texel for pixel.
uniform sampler2D u_scene;
uniform vec2 u_source_size;  // texels
uniform float u_sharpness;   // 0..1

in vec2 v_uv;
out vec4 out_color;

void main() {
#ifdef COPY
    out_color = vec4(texelFetch(u_scene, ivec2(gl_FragCoord.xy), 0).rgb, 1.0);
#else
    vec2 p = v_uv * u_source_size - 0.5;
    vec2 f = fract(p);
    ivec2 top = ivec2(u_source_size) - 1;
    ivec2 base = ivec2(floor(p));
    ivec2 i0 = clamp(base, ivec2(0), top);
    ivec2 i1 = clamp(base + 1, ivec2(0), top);
    vec3 a = texelFetch(u_scene, i0, 0).rgb;
    vec3 b = texelFetch(u_scene, ivec2(i1.x, i0.y), 0).rgb;
    vec3 c = texelFetch(u_scene, ivec2(i0.x, i1.y), 0).rgb;
    vec3 d = texelFetch(u_scene, i1, 0).rgb;
    vec3 color = mix(mix(a, b, f.x), mix(c, d, f.x), f.y);
#ifdef SHARPEN
    vec3 low = min(min(a, b), min(c, d));
    vec3 high = max(max(a, b), max(c, d));
    vec3 mean = (a + b + c + d) * 0.25;
    // CAS's amount: high where the neighbourhood's contrast leaves room on both sides.
    vec3 room = clamp(min(low, 1.0 - high) / max(high, 1e-4), 0.0, 1.0);
    vec3 amount = sqrt(room) * u_sharpness;
    color = clamp(color + (color - mean) * amount, low, high);
#endif
    out_color = vec4(color, 1.0);
#endif
}
