// Shared by the sky dome and the sun and moon discs.
// Above the horizon the sky fades into the fog colour up to FOG_TOP (the sine of about 7
// degrees of elevation), so distant terrain, already fogged, melts into the sky.
const float FOG_TOP = 0.12;

// 1 at and below the horizon (pure fog colour), 0 from FOG_TOP up.
float sky_fog(float elevation_sin) {
    return 1.0 - smoothstep(0.0, FOG_TOP, elevation_sin);
}
