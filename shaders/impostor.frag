#version 330 core
// Impostors, relit: the baked albedo under the sun and ambient along the baked normal,
// fogged like the entities; cut out at half coverage, so they write depth like geometry.
#include "color.glsl"
#include "lighting.glsl"
#ifdef LOD_FADE
#include "dither.glsl"
flat in vec2 v_lod_fade;
#endif

in vec2 v_uv;
in vec3 v_world_pos;
flat in vec2 v_turn;
in float v_visibility;

uniform sampler2D u_albedo;
uniform sampler2D u_normals;
uniform vec3 u_fog_linear;

out vec4 out_color;

void main() {
#ifdef LOD_FADE
    if (lod_dithered_out(v_lod_fade)) {
        discard;
    }
#endif
    vec4 albedo = texture(u_albedo, v_uv);
    if (albedo.a < 0.5) {
        discard;
    }
    vec4 encoded = texture(u_normals, v_uv);
    vec3 m = encoded.rgb / max(encoded.a, 1e-3) * 2.0 - 1.0;
    float c = v_turn.x;
    float s = v_turn.y;
    vec3 normal = vec3(c * m.x + s * m.z, m.y, -s * m.x + c * m.z);
    vec3 diffuse;
    vec3 specular;
    phong(normal, vec3(0.0, 1.0, 0.0), v_world_pos, 1.0, 0.0, diffuse, specular);
    vec3 base = albedo.rgb / albedo.a;  // the sRGB atlas decodes as it is sampled
    out_color = encode_output(mix(u_fog_linear, base * diffuse, v_visibility), 1.0);
}
