#version 330 core
// The post stage's colour pass: bloom added in linear light (BLOOM), exposure and a filmic
// curve (TONE_MAP: the ACES fit, scaled to keep mid grey), a tint in linear light and a
// saturation and contrast in the displayed colour (GRADE: the hour's look), and a plain
// contrast (CONTRAST). One full-screen pass for all four: each is a few ALU operations a
// pixel, and a pass of its own would cost a CPU rasteriser a full-screen tap more.
#include "color.glsl"
uniform sampler2D u_scene;
uniform sampler2D u_bloom;
uniform float u_bloom_strength;
uniform float u_exposure;
uniform vec3 u_tint;
uniform float u_saturation;
uniform float u_grade_contrast;
uniform float u_contrast;

in vec2 v_uv;
out vec4 out_color;

const float MID_GREY_SCALE = 0.7232;  // aces(0.18 * this) == 0.18

vec3 aces(vec3 x) {
    return clamp(x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
}

void main() {
    vec3 c = texelFetch(u_scene, ivec2(gl_FragCoord.xy), 0).rgb;
#if defined(BLOOM) || defined(TONE_MAP) || defined(GRADE)
    vec3 linear_color = decode_output(c);
#ifdef BLOOM
    linear_color += texture(u_bloom, v_uv).rgb * u_bloom_strength;
#endif
#ifdef TONE_MAP
    linear_color = aces(linear_color * (u_exposure * MID_GREY_SCALE));
#endif
#ifdef GRADE
    linear_color *= u_tint;
#endif
    c = encode_output(linear_color, 1.0).rgb;
#endif
#ifdef GRADE
    float luma = dot(c, vec3(0.2126, 0.7152, 0.0722));
    c = mix(vec3(luma), c, u_saturation);
    c = (c - 0.5) * u_grade_contrast + 0.5;
#endif
#ifdef CONTRAST
    c = (c - 0.5) * u_contrast + 0.5;
#endif
    out_color = vec4(clamp(c, 0.0, 1.0), 1.0);
}
