#version 330 core
// A sun or moon disc: a small square facing the camera round u_center (a unit direction in
// the sky's frame), at infinity like the dome it is drawn over.
in vec2 in_corner;  // -1..1

uniform mat4 u_sky_view_projection;
uniform vec3 u_center;
uniform float u_size;  // tangent of the square's half angle

out vec2 v_uv;
out vec3 v_dir;

void main() {
    vec3 helper = abs(u_center.y) < 0.99 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0);
    vec3 right = normalize(cross(u_center, helper));
    vec3 up = cross(right, u_center);
    v_dir = u_center + (in_corner.x * right + in_corner.y * up) * u_size;
    v_uv = in_corner;
    gl_ClipDistance[0] = 1.0;
    gl_Position = (u_sky_view_projection * vec4(v_dir, 1.0)).xyww;
}
