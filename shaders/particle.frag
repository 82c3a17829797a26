#version 330 core
#include "color.glsl"
// ADDITIVE: the colour adds to what is behind (blend ONE, ONE), fading with the fog;
// otherwise alpha-blended over it, fogged like everything else. ATLAS: the texture holds
// frames, and this one is blended with the next (two taps; one without).
in vec2 v_uv0;
in vec2 v_uv1;
in float v_blend;
in vec4 v_color;
in float v_visibility;

uniform sampler2D u_texture;
uniform vec3 u_fog_linear;

out vec4 out_color;

void main() {
#ifdef ATLAS
    vec4 texel = mix(texture(u_texture, v_uv0), texture(u_texture, v_uv1), v_blend);
#else
    vec4 texel = texture(u_texture, v_uv0);
#endif
    vec4 color = texel * v_color;
    if (color.a < 0.004) {
        discard;
    }
#ifdef ADDITIVE
    out_color = encode_output(color.rgb * color.a * v_visibility, 1.0);
#else
    out_color = encode_output(mix(u_fog_linear, color.rgb, v_visibility), color.a);
#endif
}
