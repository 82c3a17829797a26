#version 330 core
#include "color.glsl"
#include "lighting.glsl"

in vec3 v_world_pos;
in vec3 v_normal;
in vec2 v_uv;
in float v_visibility;

uniform sampler2D u_texture;
uniform vec4 u_base_color;
uniform float u_shine_damper;
uniform float u_reflectivity;
uniform vec3 u_camera_position;

out vec4 out_color;

void main() {
    vec4 albedo = texture(u_texture, v_uv) * vec4(srgb_to_linear(u_base_color.rgb), u_base_color.a);
    vec3 normal = gl_FrontFacing ? v_normal : -v_normal;
    vec3 to_eye = normalize(u_camera_position - v_world_pos);
    vec3 diffuse;
    vec3 specular;
    phong(normal, to_eye, v_world_pos, u_shine_damper, u_reflectivity, diffuse, specular);
    vec3 lit = albedo.rgb * diffuse + specular;
    vec3 color = mix(srgb_to_linear(u_fog_color), lit, v_visibility);
    out_color = encode_output(color, albedo.a);
}
