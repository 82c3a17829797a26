#version 330 core
// The sky dome's pixels: the baked sky (sky_bake.frag), already display-encoded, one tap.
in vec2 v_uv;

uniform sampler2D u_sky_now;

out vec4 out_color;

void main() {
    out_color = texture(u_sky_now, v_uv);
}
