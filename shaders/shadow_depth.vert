#version 330 core
// Depth from the sun for one shadow cascade: instanced casters, like entity.vert.
#ifdef SKINNED
#include "skinning.glsl"
#endif
#ifdef SWAY
#include "sway.glsl"
#endif
in vec3 in_position;
in vec2 in_uv;
in mat4 in_model;
in vec2 in_atlas_offset;

uniform mat4 u_light_view_projection;
uniform int u_atlas_rows;

out vec2 v_uv;

void main() {
    v_uv = (in_uv + in_atlas_offset) / float(max(u_atlas_rows, 1));
#ifdef SKINNED
    mat4 model = in_model * skin_matrix();
#else
    mat4 model = in_model;
#endif
    vec4 world = model * vec4(in_position, 1.0);
#ifdef SWAY
    world.xyz = sway_vertex(world.xyz, in_model, in_position.y);
#endif
    gl_Position = u_light_view_projection * world;
}
