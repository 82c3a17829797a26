#version 330 core
// The whole frame blurred (a pause menu's backdrop): a halving (one bilinear tap, a 2x2
// box; STEP 0), then a 9-tap gaussian along one axis from five bilinear taps (STEP 1),
// horizontal and then vertical, at half size: a quarter of the pixels, so a wide blur
// costs about three full-screen taps. u_step stretches the taps to the radius.
uniform sampler2D u_source;
uniform vec2 u_step;  // uv between the gaussian's texels, along the axis

in vec2 v_uv;
out vec4 out_color;

void main() {
#if STEP == 0
    out_color = vec4(texture(u_source, v_uv).rgb, 1.0);
#else
    vec3 sum = texture(u_source, v_uv).rgb * 0.2270270270;
    sum += texture(u_source, v_uv + u_step * 1.3846153846).rgb * 0.3162162162;
    sum += texture(u_source, v_uv - u_step * 1.3846153846).rgb * 0.3162162162;
    sum += texture(u_source, v_uv + u_step * 3.2307692308).rgb * 0.0702702703;
    sum += texture(u_source, v_uv - u_step * 3.2307692308).rgb * 0.0702702703;
    out_color = vec4(sum, 1.0);
#endif
}
