#version 330 core
// Terrain chunks. The vertex's place in the chunk comes from a buffer shared by every chunk of
// its size; per chunk each vertex stores only its height and the x, z of its (upward) normal.
// Skirt vertices hang below the rim, hiding gaps where neighbours differ in level of detail.
// Variants by define: PIXEL_LIGHTING (1: the point lights are added per fragment, for chunks
// one reaches; the sun lights the smooth ground per vertex, which is all it needs),
// POINT_LIGHTS (0-4), SHADOW_CASCADES (0-4: chunks within the shadow distance receive the
// sun's shadows).
#ifndef PIXEL_LIGHTING
#define PIXEL_LIGHTING 0
#endif
#ifndef SHADOW_CASCADES
#define SHADOW_CASCADES 0
#endif
#include "fog.glsl"
#include "shadow_coords.glsl"
#if PIXEL_LIGHTING  // the fragments add the point lights; the vertices light the sun alone
#undef POINT_LIGHTS
#define POINT_LIGHTS 0
#endif
#include "lighting.glsl"

in vec3 in_grid;     // column, row inside the chunk; 1 for a skirt vertex
in vec3 in_surface;  // height, normal x, normal z

uniform mat4 u_view_projection;
uniform mat4 u_view;
uniform vec4 u_clip_plane;
uniform vec2 u_chunk_first;  // grid column, row of the chunk's first vertex
uniform vec2 u_origin;       // world x, z of the terrain's first vertex
uniform vec2 u_far_edge;     // world x, z of its last vertex (origin + size)
uniform float u_spacing;     // world distance between vertices
uniform float u_last;        // grid index of the last vertex along a side (n - 1)
uniform vec2 u_chunk_cells;  // cells across and down the chunk
// How far the chunk's skirt hangs below each edge: first column, last column, first row,
// last row (none where the neighbour there has the same level of detail).
uniform vec4 u_skirt_depth;

out vec3 v_world_pos;
out vec2 v_blend_uv;
out float v_visibility;
#if PIXEL_LIGHTING
out vec3 v_normal;
#endif
uniform vec3 u_camera_position;
uniform float u_shine_damper;
uniform float u_reflectivity;
// Lit with the sun unblocked. With shadows, v_diffuse is what that light adds over the
// ambient floor, which is all that shadowed ground keeps: the fragment then scales it by the
// sun's visibility in one multiply-add a channel (each instruction a pixel counts on a CPU
// rasteriser).
out vec3 v_diffuse;
out vec3 v_specular;

void main() {
    // Whole numbers, so two chunks compute a shared edge vertex with the very same operations;
    // the terrain's last vertex is pinned to its far edge, where the next terrain starts.
    vec2 grid = u_chunk_first + in_grid.xy;
    vec2 xz = u_origin + grid * u_spacing;
    xz.x = grid.x >= u_last ? u_far_edge.x : xz.x;
    xz.y = grid.y >= u_last ? u_far_edge.y : xz.y;
    vec4 on_edge = vec4(equal(in_grid.xxyy, vec4(0.0, u_chunk_cells.x, 0.0, u_chunk_cells.y)));
    vec4 hang = on_edge * u_skirt_depth;  // a corner is on two edges and takes the deeper
    float skirt = in_grid.z * max(max(hang.x, hang.y), max(hang.z, hang.w));
    vec4 world = vec4(xz.x, in_surface.x - skirt, xz.y, 1.0);
    v_world_pos = world.xyz;
    gl_ClipDistance[0] = dot(world, u_clip_plane);
    vec2 nxz = in_surface.yz;
    vec3 normal = vec3(nxz.x, sqrt(max(1.0 - dot(nxz, nxz), 0.0)), nxz.y);
#if PIXEL_LIGHTING
    v_normal = normal;
#endif
    vec3 to_eye = normalize(u_camera_position - world.xyz);
    phong(normal, to_eye, world.xyz, u_shine_damper, u_reflectivity, v_diffuse, v_specular);
#if SHADOW_CASCADES > 0
    v_diffuse -= vec3(u_ambient);
#endif
    // The blend map stretches once over the terrain; image row 0 lies at the smallest z (and
    // textures are uploaded bottom row first, so that row is at v = 1).
    v_blend_uv = vec2(grid.x / u_last, 1.0 - grid.y / u_last);
    float eye_distance = length((u_view * world).xyz);
    shadow_coords(world.xyz, normal, eye_distance);
    v_visibility = fog_visibility(eye_distance);
    gl_Position = u_view_projection * world;
}
