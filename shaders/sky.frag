#version 330 core
// The sky dome's pixels: the baked sky (sky_bake.frag), already display-encoded, one tap.
in vec3 v_dir;  // a point on the dome's flat triangle: its direction is exact, not its length

uniform sampler2D u_sky_now;

out vec4 out_color;

void main() {
    // The stereographic projection of the direction: xz / (1 + y) for a unit vector.
    vec2 disk = v_dir.xz / (length(v_dir) + v_dir.y);
    out_color = texture(u_sky_now, disk * 0.5 + 0.5);
}
