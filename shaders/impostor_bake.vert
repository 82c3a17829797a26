#version 330 core
// Impostor baking: a mesh in its own space seen by one orthographic side view.
in vec3 in_position;
in vec3 in_normal;
in vec2 in_uv;

uniform mat4 u_view_projection;

out vec3 v_normal;
out vec2 v_uv;

void main() {
    v_normal = in_normal;
    v_uv = in_uv;
    gl_ClipDistance[0] = 1.0;  // baked inside a scene pass, whose clip plane is on
    gl_Position = u_view_projection * vec4(in_position, 1.0);
}
