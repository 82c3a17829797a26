#version 330 core
#include "fog.glsl"
// Terrain chunks. The vertex's place in the chunk comes from a buffer shared by every chunk of
// its size; per chunk each vertex stores only its height and the x, z of its (upward) normal.
in vec2 in_grid;     // column, row inside the chunk
in vec3 in_surface;  // height, normal x, normal z

uniform mat4 u_view_projection;
uniform mat4 u_view;
uniform vec4 u_clip_plane;
uniform vec2 u_chunk_first;  // grid column, row of the chunk's first vertex
uniform vec2 u_origin;       // world x, z of the terrain's first vertex
uniform vec2 u_far_edge;     // world x, z of its last vertex (origin + size)
uniform float u_spacing;     // world distance between vertices
uniform float u_last;        // grid index of the last vertex along a side (n - 1)

out vec3 v_world_pos;
out vec3 v_normal;
out vec2 v_blend_uv;
out float v_visibility;

void main() {
    // Whole numbers, so two chunks compute a shared edge vertex with the very same operations;
    // the terrain's last vertex is pinned to its far edge, where the next terrain starts.
    vec2 grid = u_chunk_first + in_grid;
    vec2 xz = u_origin + grid * u_spacing;
    xz.x = grid.x >= u_last ? u_far_edge.x : xz.x;
    xz.y = grid.y >= u_last ? u_far_edge.y : xz.y;
    vec4 world = vec4(xz.x, in_surface.x, xz.y, 1.0);
    v_world_pos = world.xyz;
    gl_ClipDistance[0] = dot(world, u_clip_plane);
    vec2 nxz = in_surface.yz;
    v_normal = vec3(nxz.x, sqrt(max(1.0 - dot(nxz, nxz), 0.0)), nxz.y);
    // The blend map stretches once over the terrain; image row 0 lies at the smallest z (and
    // textures are uploaded bottom row first, so that row is at v = 1).
    v_blend_uv = vec2(grid.x / u_last, 1.0 - grid.y / u_last);
    v_visibility = fog_visibility(length((u_view * world).xyz));
    gl_Position = u_view_projection * world;
}
