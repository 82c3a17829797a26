#version 330 core
// Variants by define: POINT_LIGHTS (0-4), NORMAL_MAP, SPECULAR_MAP, ALPHA_TEST, LOD_FADE,
// UNLIT (the albedo as it is), EMISSIVE (u_emissive added on top, unshadowed).
// Each costs texture taps or a discard per pixel, so a material pays only for what it uses.
#include "color.glsl"
#include "lighting.glsl"
#include "shadows.glsl"

in vec3 v_world_pos;
in vec3 v_normal;
in vec2 v_uv;
in float v_visibility;
#ifdef NORMAL_MAP
in vec3 v_tangent;
in float v_handedness;
uniform sampler2D u_normal_map;
#endif
#ifdef LOD_FADE
#include "dither.glsl"
flat in vec2 v_lod_fade;
#endif
#ifdef SPECULAR_MAP
uniform sampler2D u_specular_map;
uniform vec4 u_specular_mask;
#endif

uniform sampler2D u_texture;
uniform vec4 u_base_color;  // linear light: decoded once on the CPU, not per pixel
uniform float u_shine_damper;
uniform float u_reflectivity;
uniform float u_alpha_cutoff;
uniform bool u_fake_lighting;
uniform vec3 u_camera_position;
uniform vec3 u_fog_linear;  // the fog colour in linear light
#ifdef EMISSIVE
uniform vec3 u_emissive;  // linear light the surface gives off
#endif

out vec4 out_color;

vec3 surface_normal() {
    // Fake-lit foliage keeps its upward normal on both faces.
    vec3 n = normalize(gl_FrontFacing || u_fake_lighting ? v_normal : -v_normal);
#ifdef NORMAL_MAP
    vec3 t = normalize(v_tangent - n * dot(n, v_tangent));
    vec3 b = cross(n, t) * v_handedness;
    vec3 mapped = texture(u_normal_map, v_uv).xyz * 2.0 - 1.0;
    n = normalize(mat3(t, b, n) * mapped);
#endif
    return n;
}

void main() {
#ifdef LOD_FADE
    if (lod_dithered_out(v_lod_fade)) {
        discard;
    }
#endif
    vec4 albedo = texture(u_texture, v_uv) * u_base_color;
#ifdef ALPHA_TEST
    if (albedo.a < u_alpha_cutoff) {
        discard;
    }
#endif
#ifdef UNLIT
    vec3 lit = albedo.rgb;
#else
    float reflectivity = u_reflectivity;
#ifdef SPECULAR_MAP
    reflectivity *= dot(texture(u_specular_map, v_uv), u_specular_mask);
#endif
    vec3 to_eye = normalize(u_camera_position - v_world_pos);
    vec3 diffuse;
    vec3 specular;
    vec3 normal = surface_normal();
    float sun = sun_visibility();
    phong_shadowed(normal, to_eye, v_world_pos, u_shine_damper, reflectivity, sun, diffuse, specular);
    vec3 lit = albedo.rgb * diffuse + specular;
#endif
#ifdef EMISSIVE
    lit += u_emissive;
#endif
    vec3 color = mix(u_fog_linear, lit, v_visibility);
    out_color = encode_output(color, 1.0);
}
