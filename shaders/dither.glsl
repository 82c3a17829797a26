// Level-of-detail cross-fade, fragment side: an ordered (4x4 Bayer) threshold per screen
// pixel, so two levels fading against each other cover complementary pixels.
const float BAYER[16] = float[16](0.0, 8.0, 2.0, 10.0, 12.0, 4.0, 14.0, 6.0,
                                  3.0, 11.0, 1.0, 9.0, 15.0, 7.0, 13.0, 5.0);

// Whether this level leaves the pixel to its neighbour level; ``fade`` from lod_fade().
bool lod_dithered_out(vec2 fade) {
    ivec2 cell = ivec2(gl_FragCoord.xy) & 3;
    float threshold = (BAYER[cell.y * 4 + cell.x] + 0.5) / 16.0;
    return threshold >= fade.x || threshold < fade.y;
}
