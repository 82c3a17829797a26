#version 330 core
// Grass blades: a colour from root to tip, the sun (shadowed) over the ambient, fogged.
#include "color.glsl"
#include "shadows.glsl"

in float v_height;
in float v_shade;
in vec3 v_diffuse;
in float v_visibility;

uniform vec3 u_base_linear;
uniform vec3 u_tip_linear;
uniform float u_ambient;
uniform vec3 u_fog_linear;

out vec4 out_color;

void main() {
    vec3 albedo = mix(u_base_linear, u_tip_linear, v_height) * v_shade;
    vec3 light = max(v_diffuse * sun_visibility(), vec3(u_ambient));
    out_color = encode_output(mix(u_fog_linear, albedo * light, v_visibility), 1.0);
}
