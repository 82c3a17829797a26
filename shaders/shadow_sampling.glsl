// The sun's visibility from the cascaded shadow-map atlas, given a point's coordinates in
// every cascade: used per pixel (shadows.glsl) or per vertex (shadow_coords.glsl).
// SHADOW_CASCADES (1-4) and SHADOW_TAPS (1, 4 or 9 hardware-filtered taps) are defined per
// variant.
#ifndef SHADOW_TAPS
#define SHADOW_TAPS 4
#endif
uniform sampler2DShadow u_shadow_map;
uniform float u_cascade_far[SHADOW_CASCADES];
uniform vec2 u_shadow_fade_ramp;  // eye distance -> how far faded out: distance * x + y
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
// Used per pixel, every instruction here runs for every pixel of a receiving draw: a CPU
// rasteriser runs both sides of a branch under a mask, even when a whole block takes one
// side (measured: an early exit for pixels past the distance saved nothing). So the cascade is picked with
// selects, and there is no bounds check: the planner keeps each cascade's box around every
// point its distance range picks, taps included.
float cascade_visibility(vec3 coords[SHADOW_CASCADES], float eye_distance) {
    vec3 s = coords[0];
    for (int i = 1; i < SHADOW_CASCADES; ++i) {  // unrolled: constant indices only
        s = eye_distance > u_cascade_far[i - 1] ? coords[i] : s;
    }
    // The fade: lifted to a ramp that reaches 1 at the distance, so shadows lighten towards
    // it and any tap past it (perhaps outside every box) counts for nothing. Three
    // instructions, where clamping the ramp and mixing towards 1 took five.
    float ramp = eye_distance * u_shadow_fade_ramp.x + u_shadow_fade_ramp.y;
    return min(max(shadow_taps(s), ramp), 1.0);
}
