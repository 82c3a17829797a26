#version 330 core
// Impostor baking: unlit albedo (sRGB-encoded, alpha = coverage) and the mesh-space normal
// (encoded 0-1, alpha = coverage), for the impostor pass to relight. Both are written over
// a transparent black clear, so they are premultiplied by coverage once filtered.
in vec3 v_normal;
in vec2 v_uv;

uniform sampler2D u_texture;
uniform vec4 u_base_color;  // linear
uniform float u_alpha_cutoff;
uniform bool u_fake_lighting;

layout(location = 0) out vec4 out_albedo;
layout(location = 1) out vec4 out_normal;

void main() {
    vec4 albedo = texture(u_texture, v_uv) * u_base_color;
    if (u_alpha_cutoff > 0.0 && albedo.a < u_alpha_cutoff) {
        discard;
    }
    vec3 n = normalize(gl_FrontFacing ? v_normal : -v_normal);
    if (u_fake_lighting) {
        n = vec3(0.0, 1.0, 0.0);
    }
    out_albedo = vec4(pow(max(albedo.rgb, vec3(0.0)), vec3(1.0 / 2.2)), 1.0);
    out_normal = vec4(n * 0.5 + 0.5, 1.0);
}
