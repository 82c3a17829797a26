#version 330 core
// Grass blades, instanced: one triangle (in_local: x across -0.5..0.5, y root to tip 0..1)
// per blade root. Thinned with distance by rank (a blade past its share shrinks to
// nothing), pushed aside round up to four characters, and bent by the wind (SWAY, see
// wind.glsl). SHADOW_CASCADES with SHADOW_VERTEX: the sun's visibility looked up per vertex.
#include "fog.glsl"
#include "shadow_coords.glsl"
#ifdef SWAY
#include "wind.glsl"
#endif
in vec2 in_local;
in vec3 in_root;
in vec4 in_blade;  // yaw, height (m), rank [0, 1), shade

uniform mat4 u_view_projection;
uniform mat4 u_view;
uniform vec3 u_camera_position;
uniform vec3 u_sun_direction;
uniform vec3 u_sun_color;
uniform float u_width;  // a blade's width at its root (m)
uniform float u_sway;  // metres its tip leans per m/s of wind
uniform vec2 u_fade;  // grass distance, and where thinning starts (m)
uniform vec4 u_pushers[4];  // characters: x, y, z, reach (0: none)

out float v_height;
out float v_shade;
out vec3 v_diffuse;
out float v_visibility;

void main() {
    float yaw = in_blade.x;
    float rank = in_blade.z;
    float distance_xz = length(in_root.xz - u_camera_position.xz);
    float share = clamp((u_fade.x - distance_xz) / max(u_fade.x - u_fade.y, 1e-3), 0.0, 1.0);
    float grow = clamp((share - rank) * 10.0, 0.0, 1.0);
    float height = in_blade.y * grow;
    vec3 across = vec3(cos(yaw), 0.0, sin(yaw));
    vec3 facing = vec3(-across.z, 0.0, across.x);
    float y = in_local.y;
    vec3 world = in_root + across * (in_local.x * u_width * grow)
        + vec3(0.0, y * height, 0.0) + facing * (y * y * 0.25 * height);
    for (int i = 0; i < 4; ++i) {
        vec4 pusher = u_pushers[i];
        vec2 away = in_root.xz - pusher.xz;
        float gap = length(away);
        float push = (1.0 - smoothstep(0.0, pusher.w, gap)) * step(abs(in_root.y - pusher.y), 1.5);
        push *= step(1e-4, pusher.w);
        vec2 out_dir = away / max(gap, 1e-3);
        world.xz += out_dir * (push * y * height * 0.9);
        world.y -= push * y * height * 0.55;
    }
#ifdef SWAY
    world = sway(world, in_root, y, u_sway, 0.2 * u_sway, rank * 6.2831853);
#endif
    v_height = y;
    v_shade = in_blade.w * mix(0.55, 1.0, y);
    vec3 to_sun = normalize(-u_sun_direction);
    v_diffuse = u_sun_color * (0.35 + 0.65 * max(to_sun.y, 0.0));
    float eye_distance = length((u_view * vec4(world, 1.0)).xyz);
    v_visibility = fog_visibility(eye_distance);
    shadow_coords(world, vec3(0.0, 1.0, 0.0), eye_distance);
    gl_Position = u_view_projection * vec4(world, 1.0);
}
