#version 330 core
// Blend-map texturing: the map's red, green and blue choose three layers, what they leave
// (black) the background layer; each layer tiles in world units. At most five texture taps a
// pixel (the map and four layers), and only the background one without a blend map.
// Variants by define: BLEND_MAP (0/1), POINT_LIGHTS (0-4).
#include "color.glsl"
#include "lighting.glsl"

#ifndef BLEND_MAP
#define BLEND_MAP 1
#endif

in vec3 v_world_pos;
in vec3 v_normal;
in vec2 v_blend_uv;
in float v_visibility;

uniform sampler2D u_blend_map;
uniform sampler2D u_background;
uniform sampler2D u_red;
uniform sampler2D u_green;
uniform sampler2D u_blue;
uniform vec4 u_tile_inverse;  // repeats per world unit: background, red, green, blue
uniform float u_shine_damper;
uniform float u_reflectivity;
uniform vec3 u_camera_position;

out vec4 out_color;

void main() {
    vec2 xz = v_world_pos.xz;
#if BLEND_MAP
    vec3 weights = texture(u_blend_map, v_blend_uv).rgb;
    float background = clamp(1.0 - weights.r - weights.g - weights.b, 0.0, 1.0);
    vec3 albedo = texture(u_background, xz * u_tile_inverse.x).rgb * background
                + texture(u_red, xz * u_tile_inverse.y).rgb * weights.r
                + texture(u_green, xz * u_tile_inverse.z).rgb * weights.g
                + texture(u_blue, xz * u_tile_inverse.w).rgb * weights.b;
#else
    vec3 albedo = texture(u_background, xz * u_tile_inverse.x).rgb;
#endif
    vec3 to_eye = normalize(u_camera_position - v_world_pos);
    vec3 diffuse;
    vec3 specular;
    phong(v_normal, to_eye, v_world_pos, u_shine_damper, u_reflectivity, diffuse, specular);
    vec3 lit = albedo * diffuse + specular;
    vec3 color = mix(srgb_to_linear(u_fog_color), lit, v_visibility);
    out_color = encode_output(color, 1.0);
}
