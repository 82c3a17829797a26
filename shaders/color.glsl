// The one colour pipeline: textures are sampled as sRGB (decoded to linear by the sampler),
// colours the scene sets (base colours, fog) are given in sRGB and decoded here or, when they
// are uniforms, once on the CPU (engine.render.passes.common.srgb_to_linear, the same curve),
// lighting is done in linear light, and every shader writes through encode_output().
vec3 srgb_to_linear(vec3 c) {
    return pow(c, vec3(2.2));
}

vec4 encode_output(vec3 linear_color, float alpha) {
    return vec4(pow(max(linear_color, vec3(0.0)), vec3(1.0 / 2.2)), alpha);
}
