// Fragment side of the sun's shadows. SHADOW_CASCADES (0-4) is defined per variant; 0 means
// no shadows. SHADOW_VERTEX: the vertex shader already looked the sun's visibility up
// (shadow_coords.glsl), for meshes whose triangles are a few pixels across.
#ifndef SHADOW_CASCADES
#define SHADOW_CASCADES 0
#endif

#if SHADOW_CASCADES > 0 && defined(SHADOW_VERTEX)
in float v_sun_visibility;

float sun_visibility() {
    return v_sun_visibility;
}
#elif SHADOW_CASCADES > 0
#include "shadow_sampling.glsl"
in vec3 v_shadow_coord[SHADOW_CASCADES];  // from shadow_coords() in the vertex shader
in float v_shadow_ramp;

float sun_visibility() {
    return cascade_visibility(v_shadow_coord, v_shadow_ramp);
}
#else
float sun_visibility() {
    return 1.0;
}
#endif
