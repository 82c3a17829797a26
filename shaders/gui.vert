#version 330 core
// GUI quads in window pixels (top-left origin, y down), one instance a rectangle or glyph.
in vec2 in_corner;  // (0, 0) top left .. (1, 1) bottom right
in vec4 in_rect;    // left, top, right, bottom (pixels)
in vec4 in_uv;      // u0, v0, u1, v1 (v down the image)
in vec4 in_color;   // sRGB, alpha

uniform vec2 u_viewport;  // width, height in pixels

out vec2 v_uv;
out vec4 v_color;

void main() {
    vec2 pixel = mix(in_rect.xy, in_rect.zw, in_corner);
    vec2 uv = mix(in_uv.xy, in_uv.zw, in_corner);
    v_uv = vec2(uv.x, 1.0 - uv.y);  // images are uploaded bottom row first
    v_color = in_color;
    gl_Position = vec4(pixel.x / u_viewport.x * 2.0 - 1.0, 1.0 - pixel.y / u_viewport.y * 2.0,
                       0.0, 1.0);
}
