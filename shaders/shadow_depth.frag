#version 330 core
// Cutout foliage (ALPHA_TEST) casts the shadow of its leaves, not of its card.
in vec2 v_uv;
#ifdef ALPHA_TEST
uniform sampler2D u_texture;
uniform float u_alpha_cutoff;
#endif

void main() {
#ifdef ALPHA_TEST
    if (texture(u_texture, v_uv).a < u_alpha_cutoff) {
        discard;
    }
#endif
}
