#version 330 core
#include "color.glsl"
#include "sky.glsl"
// The disc and a tight glow round it, added with a screen blend (src + dst - src * dst) over
// the sky, and sinking into the fog band at the horizon like the sky behind it.
in vec2 v_uv;
in vec3 v_dir;

uniform float u_disc_radius;  // in the square's units (1 = its edge)
uniform vec3 u_disc_color;    // linear
uniform vec3 u_core_color;    // linear

out vec4 out_color;

void main() {
    float r2 = dot(v_uv, v_uv);
    float r = sqrt(r2);
    float disc = 1.0 - smoothstep(u_disc_radius * 0.8, u_disc_radius, r);
    float core = max(1.0 - r2, 0.0);
    core *= core * core;
    float visible = 1.0 - sky_fog(normalize(v_dir).y);
    out_color = encode_output((u_disc_color * disc + u_core_color * core) * visible, 1.0);
}
