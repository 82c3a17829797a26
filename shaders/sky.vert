#version 330 core
// The sky dome: the half of a unit sphere above the horizon, around the camera and drawn at
// infinity (w written into z, so depth 1.0): it only fills pixels nothing else drew. Below
// the horizon the sky is the fog colour the scene was cleared to, so nothing is drawn there.
// u_sky_view_projection has no camera translation and includes the sky's rotation; v_dir is
// in the sky's own frame, where the baked hemisphere map is (see sky_bake.frag).
in vec3 in_position;

uniform mat4 u_sky_view_projection;

out vec3 v_dir;

void main() {
    v_dir = in_position;
    // The sky is infinitely far: a water clip plane never cuts it (its reflection is the sky).
    gl_ClipDistance[0] = 1.0;
    gl_Position = (u_sky_view_projection * vec4(in_position, 1.0)).xyww;
}
