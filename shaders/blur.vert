#version 330 core
#include "fullscreen.glsl"
