// Vertex side of the sun's shadows: each cascade's shadow-map coordinates, per vertex.
// The light's projection is orthographic (affine), so interpolating these is exact, and the
// fragment shader is left a pick and a few taps; on a CPU rasteriser that halves the cost.
// SHADOW_VERTEX: the pick and taps happen here too, and only the visibility is passed on:
// for meshes of small triangles (a tree's crown), where a CPU rasteriser shades whole 4x4
// blocks for each triangle and per-pixel taps cost several times their pixels.
#ifndef SHADOW_CASCADES
#define SHADOW_CASCADES 0
#endif

#if SHADOW_CASCADES > 0
uniform mat4 u_shadow_matrix[SHADOW_CASCADES];
uniform float u_shadow_texel[SHADOW_CASCADES];
// Eye distance -> place on the fade ramp: distance * x + y, 0 where the fade starts and 1 at
// the shadow distance. Affine, so interpolating the ramp is interpolating the distance.
uniform vec2 u_shadow_fade_ramp;
#ifdef SHADOW_VERTEX
#include "shadow_sampling.glsl"
out float v_sun_visibility;
#else
out vec3 v_shadow_coord[SHADOW_CASCADES];
out float v_shadow_ramp;
#endif

// Normal offset: step off the surface by about a texel so it does not shadow itself.
void shadow_coords(vec3 world_pos, vec3 normal, float eye_distance) {
    vec3 n = normalize(normal);
    vec3 coords[SHADOW_CASCADES];
    for (int i = 0; i < SHADOW_CASCADES; ++i) {
        vec4 p = vec4(world_pos + n * (u_shadow_texel[i] * 1.5), 1.0);
        coords[i] = (u_shadow_matrix[i] * p).xyz;
    }
    float ramp = eye_distance * u_shadow_fade_ramp.x + u_shadow_fade_ramp.y;
#ifdef SHADOW_VERTEX
    v_sun_visibility = cascade_visibility(coords, ramp);
#else
    v_shadow_coord = coords;
    v_shadow_ramp = ramp;
#endif
}
#else
void shadow_coords(vec3 world_pos, vec3 normal, float eye_distance) {
}
#endif
