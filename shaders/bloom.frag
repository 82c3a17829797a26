#version 330 core
// Bloom's three steps, chosen by STEP: 0 the bright pass (what is brighter than the
// threshold, in linear light, into a half-size target: one bilinear tap, a 2x2 box, since
// it reads the full frame and the halvings after it blur anyway), 1 a halving (a 4x4 box from four
// bilinear taps), 2 an upsample (a tent from four bilinear taps, added by blending into the
// level above). The chain is short and every level is a quarter of the one before, so the
// whole glow costs about one full-screen tap (engine.render.passes.bloom).
#include "color.glsl"
uniform sampler2D u_source;
uniform vec2 u_texel;        // one source texel in uv
uniform float u_threshold;   // in the displayed colour's 0..1

in vec2 v_uv;
out vec4 out_color;

vec3 four_taps(vec2 spread) {
    vec3 sum = texture(u_source, v_uv + vec2(-spread.x, -spread.y)).rgb;
    sum += texture(u_source, v_uv + vec2(spread.x, -spread.y)).rgb;
    sum += texture(u_source, v_uv + vec2(-spread.x, spread.y)).rgb;
    sum += texture(u_source, v_uv + vec2(spread.x, spread.y)).rgb;
    return sum * 0.25;
}

void main() {
#if STEP == 0
    vec3 c = texture(u_source, v_uv).rgb;
    float bright = max(c.r, max(c.g, c.b));
    // A soft knee: a light just over the threshold glows a little, not a hard cut-out.
    float knee = 0.5 * u_threshold + 1e-4;
    float soft = clamp(bright - u_threshold + knee, 0.0, 2.0 * knee);
    soft = soft * soft / (4.0 * knee);
    float keep = max(soft, bright - u_threshold) / max(bright, 1e-4);
    out_color = vec4(decode_output(c) * keep, 1.0);
#elif STEP == 1
    out_color = vec4(four_taps(u_texel), 1.0);
#else
    out_color = vec4(four_taps(0.5 * u_texel), 1.0);
#endif
}
