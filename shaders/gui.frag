#version 330 core
#include "color.glsl"
// Variants: plain quads (texture times colour), ENCODED (a texture already gamma-encoded,
// as a preview window's image is), TEXT (a bitmap font: its alpha is the glyph's coverage)
// and SDF (a distance-field font: the edge, an outline, a drop shadow
// and a glow, all from the one distance texture, anti-aliased by the field's own slope).
in vec2 v_uv;
in vec4 v_color;

uniform sampler2D u_texture;
#ifdef SDF
uniform float u_width;
uniform float u_edge;
uniform float u_outline_width;
uniform vec4 u_outline_color;
uniform vec2 u_shadow_offset;  // in texture coordinates
uniform vec4 u_shadow_color;
uniform float u_glow_width;
uniform vec4 u_glow_color;
#endif

out vec4 out_color;

#ifdef SDF
float coverage(float distance, float width, float aa) {
    return smoothstep(width - aa, width + aa, distance);
}

vec4 over(vec4 top, vec4 bottom) {  // straight-alpha "over", in sRGB as the GUI blends
    float alpha = top.a + bottom.a * (1.0 - top.a);
    vec3 rgb = (top.rgb * top.a + bottom.rgb * bottom.a * (1.0 - top.a)) / max(alpha, 1e-5);
    return vec4(rgb, alpha);
}
#endif

void main() {
#ifdef SDF
    float d = texture(u_texture, v_uv).a;
    float aa = max(fwidth(d) * 0.7, 1e-4) + u_edge;
    vec4 glyph = vec4(v_color.rgb, v_color.a * coverage(d, u_width, aa));
    vec4 color = glyph;
    if (u_outline_width > 0.0) {
        float ring = coverage(d, u_width - u_outline_width, aa);
        color = over(glyph, vec4(u_outline_color.rgb, u_outline_color.a * ring));
    }
    if (u_glow_width > 0.0) {
        float halo = smoothstep(u_width - u_outline_width - u_glow_width, u_width, d);
        color = over(color, vec4(u_glow_color.rgb, u_glow_color.a * halo));
    }
    if (u_shadow_color.a > 0.0 && (u_shadow_offset.x != 0.0 || u_shadow_offset.y != 0.0)) {
        float ds = texture(u_texture, v_uv - u_shadow_offset).a;
        float shade = coverage(ds, u_width - u_outline_width, aa * 2.0);
        color = over(color, vec4(u_shadow_color.rgb, u_shadow_color.a * shade));
    }
    if (color.a < 0.004) {
        discard;
    }
    out_color = color;
#elif defined(ENCODED)
    vec4 texel = texture(u_texture, v_uv);
    out_color = vec4(texel.rgb * v_color.rgb, texel.a * v_color.a);
#elif defined(TEXT)
    out_color = vec4(v_color.rgb, v_color.a * texture(u_texture, v_uv).a);
#else
    vec4 texel = texture(u_texture, v_uv);
    vec3 linear = texel.rgb * srgb_to_linear(v_color.rgb);
    out_color = encode_output(linear, texel.a * v_color.a);
#endif
}
