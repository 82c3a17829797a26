#version 330 core
// The sky bake draws the dome itself, flattened onto the hemisphere map: each vertex at its
// stereographic place, xz / (1 + y), which puts the zenith in the middle and the horizon on
// the unit circle. A texel then holds the sky in the direction of the point of the dome's
// flat triangle that the dome pass (sky.vert), interpolating the same places, samples it
// for: exact on every triangle, and the dome's pixels need no arithmetic of their own.
in vec3 in_position;

out vec3 v_dir;

void main() {
    v_dir = in_position;
    gl_ClipDistance[0] = 1.0;  // baked inside scene passes, which clip at water planes
    gl_Position = vec4(in_position.xz / (1.0 + in_position.y), 0.0, 1.0);
}
