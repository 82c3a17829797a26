// The sun's visibility from the cascaded shadow-map atlas, given a point's coordinates in
// every cascade: used per pixel (shadows.glsl) or per vertex (shadow_coords.glsl).
// SHADOW_CASCADES (1-4) and SHADOW_TAPS (1, 4 or 9 hardware-filtered taps) are defined per
// variant.
#ifndef SHADOW_TAPS
#define SHADOW_TAPS 4
#endif
uniform sampler2DShadow u_shadow_map;
// Where each cascade ends, on the fade ramp (shadow_coords.glsl): the fragment shader picks by
// the ramp, so it reads one uniform a split, not the ramp's two as well. Each uniform float a
// fragment shader reads costs a CPU rasteriser about as much as a varying (measured: 0.3 ms
// a screen each on llvmpipe, where literal constants cost nothing).
uniform float u_cascade_ramp_end[SHADOW_CASCADES];
uniform vec2 u_shadow_atlas_texel;

float shadow_taps(vec3 s) {
#if SHADOW_TAPS == 1
    return texture(u_shadow_map, s);
#elif SHADOW_TAPS == 4
    vec2 d = u_shadow_atlas_texel * 0.75;
    return 0.25 * (texture(u_shadow_map, vec3(s.xy + vec2(-d.x, -d.y), s.z))
                 + texture(u_shadow_map, vec3(s.xy + vec2(d.x, -d.y), s.z))
                 + texture(u_shadow_map, vec3(s.xy + vec2(-d.x, d.y), s.z))
                 + texture(u_shadow_map, vec3(s.xy + vec2(d.x, d.y), s.z)));
#else
    float sum = 0.0;
    for (int x = -1; x <= 1; ++x) {
        for (int y = -1; y <= 1; ++y) {
            sum += texture(u_shadow_map, vec3(s.xy + vec2(x, y) * u_shadow_atlas_texel, s.z));
        }
    }
    return sum / 9.0;
#endif
}

// 1 where the sun reaches this point, 0 in full shadow; fades to 1 towards the distance.
// ``ramp`` is where the point is on the fade ramp: below 0 before the fade, 1 at the
// distance. Used per pixel, every instruction here runs for every pixel of a receiving draw: a
// CPU rasteriser runs both sides of a branch under a mask, even when a whole block takes one
// side (measured: an early exit for pixels past the distance saved nothing). So the cascade is
// picked with selects, and there is no bounds check: the planner keeps each cascade's box
// around every point its distance range picks, taps included.
float cascade_visibility(vec3 coords[SHADOW_CASCADES], float ramp) {
    vec3 s = coords[0];
    for (int i = 1; i < SHADOW_CASCADES; ++i) {  // unrolled: constant indices only
        s = ramp > u_cascade_ramp_end[i - 1] ? coords[i] : s;
    }
    // Lifted to the ramp, so shadows lighten towards the distance and any tap past it
    // (perhaps outside every box) counts for nothing: two instructions, where clamping the
    // ramp and mixing towards 1 took five.
    return min(max(shadow_taps(s), ramp), 1.0);
}
