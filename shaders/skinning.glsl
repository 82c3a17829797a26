// GPU skinning: each instance's palette is a row of u_palette, three texels (the rows of a
// 3x4 joint matrix, model space) per slot; a vertex blends up to four slots by its weights
// (renormalised on upload, so the blend is affine).
uniform sampler2D u_palette;
in vec4 in_joints;
in vec4 in_weights;

mat4 palette_matrix(float slot) {
    int x = int(slot) * 3;
    vec4 r0 = texelFetch(u_palette, ivec2(x, gl_InstanceID), 0);
    vec4 r1 = texelFetch(u_palette, ivec2(x + 1, gl_InstanceID), 0);
    vec4 r2 = texelFetch(u_palette, ivec2(x + 2, gl_InstanceID), 0);
    return transpose(mat4(r0, r1, r2, vec4(0.0, 0.0, 0.0, 1.0)));
}

mat4 skin_matrix() {
    mat4 skin = in_weights.x * palette_matrix(in_joints.x);
    if (in_weights.y > 0.0) skin += in_weights.y * palette_matrix(in_joints.y);
    if (in_weights.z > 0.0) skin += in_weights.z * palette_matrix(in_joints.z);
    if (in_weights.w > 0.0) skin += in_weights.w * palette_matrix(in_joints.w);
    return skin;
}
