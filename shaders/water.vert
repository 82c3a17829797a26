#version 330 core
#include "fog.glsl"
// A water tile: a flat grid at u_height, placed and sized by u_tile. What varies slowly over
// the surface is computed here, per vertex, and interpolated (a fragment costs dearly on a
// CPU rasteriser): fog, the Fresnel factor of the flat surface, the sun's half vector. The
// grid is fine enough for all three to stay smooth across a big lake.
in vec2 in_grid;  // -0.5..0.5 across the tile

uniform mat4 u_view_projection;
uniform mat4 u_view;
uniform vec3 u_tile;        // centre x, centre z, size (metres)
uniform float u_height;
uniform float u_tiling;     // wave map repeats per metre
uniform vec3 u_camera_position;
uniform vec3 u_sun_direction;

const float F0 = 0.02;      // Fresnel reflectance of water straight down
// How much of the waves' slope (see water.frag's normal) the Fresnel factor feels: the full
// slope makes grazing views flicker between sky and lake bed, which reads as ice.
const float FRESNEL_WAVES = 0.125;

out vec2 v_uv;
out vec2 v_world_xz;         // for the rain's ripples (water.frag)
out vec3 v_half;            // between the directions to the sun and to the eye
out float v_fresnel;
out vec2 v_fresnel_slope;   // d(fresnel) / d(wave slope): the waves' ripple in it
out float v_visibility;
out float v_view_depth;

void main() {
    vec4 world = vec4(u_tile.x + in_grid.x * u_tile.z, u_height, u_tile.y + in_grid.y * u_tile.z, 1.0);
    v_uv = world.xz * u_tiling;
    v_world_xz = world.xz;
    vec3 to_eye = normalize(u_camera_position - world.xyz);
    v_half = normalize(to_eye + normalize(-u_sun_direction));
    // Schlick's approximation, as engine.systems.water.fresnel computes it.
    float m = 1.0 - clamp(abs(to_eye.y), 0.0, 1.0);
    float m2 = m * m;
    v_fresnel = F0 + (1.0 - F0) * m2 * m2 * m;
    // A wave tilting towards the eye raises cos(theta) by about slope . to_eye.xz, so to
    // first order the factor changes by its derivative times that: one dot a fragment.
    v_fresnel_slope = -5.0 * (1.0 - F0) * m2 * m2 * FRESNEL_WAVES * to_eye.xz;
    vec3 view_pos = (u_view * world).xyz;
    v_visibility = fog_visibility(length(view_pos));
    v_view_depth = -view_pos.z;
    gl_Position = u_view_projection * world;
}
