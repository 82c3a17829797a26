// The one colour pipeline: textures are sampled as sRGB (decoded to linear by the sampler),
// colours the scene sets (base colours, fog) are given in sRGB and decoded here or, when they
// are uniforms, once on the CPU (engine.render.passes.common.srgb_to_linear, the same curve),
// lighting is done in linear light, and every shader writes through encode_output().
vec3 srgb_to_linear(vec3 c) {
    return pow(c, vec3(2.2));
}

// pow(c, 1 / 2.2) as a cubic in sqrt(c), within 1.5 of 255 of it: every pixel of every
// pass goes through here, and on a CPU rasteriser the three pow() cost a third of a textured
// full-screen pass (measured on llvmpipe: 7.5 ms a 1280x720 screen, against 2.5 for this).
vec4 encode_output(vec3 linear_color, float alpha) {
    vec3 s = sqrt(clamp(linear_color, 0.0, 1.0));
    return vec4(s * (1.21834625 + s * (-0.37887597 + s * 0.16052972)), alpha);
}

// The inverse for a frame already written (the post stage reads it back to linear light):
// pow(c, 2.2) as c^2 (a + (1 - a) c), within 1 of 255 of it and 2 after encode_output
// again, for the same reason: pow() per channel is what a CPU rasteriser pays most for.
vec3 decode_output(vec3 c) {
    return c * c * (0.7568238 + 0.2431762 * c);
}
