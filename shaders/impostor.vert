#version 330 core
#include "fog.glsl"
// Impostors: one quad per far instance, turned about +Y to face the eye, textured from the
// baked side view nearest the direction the eye sees the instance from. LOD_FADE: dithered
// in against the mesh's stand-in across a band (see lod_fade.glsl). SWAY: the top corners
// lean with the wind, as the mesh's top does (wind.glsl).
#ifdef SWAY
#include "wind.glsl"
uniform vec2 u_sway;  // the material's sway and flutter (see sway.glsl)
#endif
#ifdef LOD_FADE
#include "lod_fade.glsl"
flat out vec2 v_lod_fade;
#endif
in vec2 in_corner;  // (+-1, +-1)
in vec3 in_origin;  // the instance matrix's origin
in float in_yaw;  // its turn about +Y: the mesh's +X goes to (cos, 0, -sin)
in float in_scale;

uniform mat4 u_view_projection;
uniform mat4 u_view;
uniform vec4 u_clip_plane;
uniform vec3 u_camera_position;
uniform vec3 u_centre;  // the mesh's bounds centre, in mesh space
uniform float u_radius;  // its bounds radius: the baked views' half width
uniform float u_views;  // baked views, evenly spaced about +Y, in a row of the atlas
uniform float u_push;  // of the radius the quad is moved towards the eye

out vec2 v_uv;
out vec3 v_world_pos;
flat out vec2 v_turn;  // (cos, sin) of the yaw, to turn the baked normals into the world
out float v_visibility;

vec3 turn(vec3 v, float c, float s) {
    return vec3(c * v.x + s * v.z, v.y, -s * v.x + c * v.z);
}

void main() {
    float c = cos(in_yaw);
    float s = sin(in_yaw);
    vec3 centre = in_origin + turn(u_centre * in_scale, c, s);
    vec2 flat_eye = (u_camera_position - centre).xz;
    float flat_distance = length(flat_eye);
    vec3 to_eye = flat_distance > 1e-4 ? vec3(flat_eye.x, 0.0, flat_eye.y) / flat_distance
                                       : vec3(0.0, 0.0, 1.0);
    vec3 seen = turn(to_eye, c, -s);  // the eye's direction in mesh space
    float step = 6.28318530718 / u_views;
    float view = mod(floor(atan(seen.x, seen.z) / step + 0.5), u_views);
    vec3 right = vec3(to_eye.z, 0.0, -to_eye.x);
    float radius = u_radius * in_scale;
#ifdef LOD_FADE
    v_lod_fade = lod_fade(centre, radius, u_camera_position);
#endif
    float push = radius * u_push;
    // Moved towards the eye, the quad is shrunk to keep its size on screen.
    float size = radius * max(1.0 - push / max(length(u_camera_position - centre), 1e-3), 0.5);
    vec3 world = centre + to_eye * push + (right * in_corner.x + vec3(0.0, 1.0, 0.0) * in_corner.y) * size;
#ifdef SWAY
    float bend = clamp((world.y - in_origin.y) / (2.0 * radius), 0.0, 1.0);
    world = sway(world, in_origin, bend, u_sway.x * in_scale, 0.0, 0.0);
#endif
    v_world_pos = world;
    gl_ClipDistance[0] = dot(vec4(world, 1.0), u_clip_plane);
    v_uv = vec2((view + in_corner.x * 0.5 + 0.5) / u_views, in_corner.y * 0.5 + 0.5);
    v_turn = vec2(c, s);
    v_visibility = fog_visibility(length((u_view * vec4(world, 1.0)).xyz));
    gl_Position = u_view_projection * vec4(world, 1.0);
}
