// Vertex side of the sun's shadows: each cascade's shadow-map coordinates, per vertex.
// The light's projection is orthographic (affine), so interpolating these is exact, and the
// fragment shader is left a pick and a few taps; on a CPU rasteriser that halves the cost.
#ifndef SHADOW_CASCADES
#define SHADOW_CASCADES 0
#endif

#if SHADOW_CASCADES > 0
uniform mat4 u_shadow_matrix[SHADOW_CASCADES];
uniform float u_shadow_texel[SHADOW_CASCADES];
out vec3 v_shadow_coord[SHADOW_CASCADES];

// Normal offset: step off the surface by about a texel so it does not shadow itself.
void shadow_coords(vec3 world_pos, vec3 normal) {
    vec3 n = normalize(normal);
    for (int i = 0; i < SHADOW_CASCADES; ++i) {
        vec4 p = vec4(world_pos + n * (u_shadow_texel[i] * 1.5), 1.0);
        v_shadow_coord[i] = (u_shadow_matrix[i] * p).xyz;
    }
}
#else
void shadow_coords(vec3 world_pos, vec3 normal) {
}
#endif
