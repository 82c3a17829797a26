#version 330 core
#include "color.glsl"
// ADDITIVE: the colour adds to what is behind (premultiplied: blend ONE,
// ONE_MINUS_SRC_ALPHA), which it also covers by ADDITIVE_COVER of its alpha, so flames
// stay orange against a bright sky instead of washing out; it fades with the fog;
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
const float ADDITIVE_COVER = 0.35;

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
    float shown = color.a * v_visibility;
    out_color = vec4(encode_output(color.rgb * shown, 1.0).rgb, shown * ADDITIVE_COVER);
#else
    out_color = encode_output(mix(u_fog_linear, color.rgb, v_visibility), color.a);
#endif
}
