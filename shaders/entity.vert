#version 330 core
#include "fog.glsl"
#include "shadow_coords.glsl"
// Instanced static meshes: one model matrix and atlas cell offset per instance.
// Variants: NORMAL_MAP (tangent frame passed on), SKINNED (the model matrix times the
// vertex's blended joint matrices), LOD_FADE (dithered against the neighbour level of
// detail in a band, see lod_fade.glsl), SWAY (bent by the wind, see sway.glsl),
// FAKE_LIGHTING is a uniform.
#ifdef SKINNED
#include "skinning.glsl"
#endif
#ifdef SWAY
#include "sway.glsl"
#endif
#ifdef LOD_FADE
#include "lod_fade.glsl"
uniform vec4 u_bounds;  // the full mesh's bounds sphere in its space: centre, radius
flat out vec2 v_lod_fade;
#endif
in vec3 in_position;
in vec3 in_normal;
in vec2 in_uv;
in mat4 in_model;
in vec2 in_atlas_offset;
#ifdef NORMAL_MAP
in vec4 in_tangent;
out vec3 v_tangent;
out float v_handedness;
#endif

uniform mat4 u_view_projection;
uniform mat4 u_view;
uniform int u_atlas_rows;
uniform vec4 u_clip_plane;
uniform bool u_fake_lighting;
#ifdef LOD_FADE
uniform vec3 u_camera_position;
#endif

out vec3 v_world_pos;
out vec3 v_normal;
out vec2 v_uv;
out float v_visibility;

void main() {
#ifdef SKINNED
    mat4 model = in_model * skin_matrix();
#else
    mat4 model = in_model;
#endif
    vec4 world = model * vec4(in_position, 1.0);
#ifdef SWAY
    world.xyz = sway_vertex(world.xyz, in_model, in_position.y);
#endif
#ifdef LOD_FADE
    mat3 basis = mat3(in_model);
    float scale = max(length(basis[0]), max(length(basis[1]), length(basis[2])));
    vec3 centre = (in_model * vec4(u_bounds.xyz, 1.0)).xyz;
    v_lod_fade = lod_fade(centre, u_bounds.w * scale, u_camera_position);
#endif
    v_world_pos = world.xyz;
    gl_ClipDistance[0] = dot(world, u_clip_plane);
    mat3 normal_matrix = mat3(model);
    v_normal = u_fake_lighting ? vec3(0.0, 1.0, 0.0) : normal_matrix * in_normal;
#ifdef NORMAL_MAP
    v_tangent = normal_matrix * in_tangent.xyz;
    v_handedness = in_tangent.w;
#endif
    v_uv = (in_uv + in_atlas_offset) / float(max(u_atlas_rows, 1));
    vec3 view_pos = (u_view * world).xyz;
    float eye_distance = length(view_pos);
    v_visibility = fog_visibility(eye_distance);
    shadow_coords(world.xyz, v_normal, eye_distance);
    gl_Position = u_view_projection * world;
}
