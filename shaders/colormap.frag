#version 330 core
// Heat-map pass: one output texel per grid cell. t = (v - lo) / (hi - lo) (of log10 v when
// u_log), the colour is the nearest of the 256 lookup entries (the CPU exports use the same
// rule, render/colormap.cpp). NaN (and non-positive values on a log scale) come out transparent.
uniform sampler2D u_values;  // R32F, nx x ny
uniform sampler2D u_lut;     // RGBA8, 256 x 1
uniform float u_lo;
uniform float u_hi;
uniform int u_log;
out vec4 frag_color;

void main() {
  float v = texelFetch(u_values, ivec2(gl_FragCoord.xy), 0).r;
  if (isnan(v) || (u_log == 1 && v <= 0.0)) {
    frag_color = vec4(0.0);
    return;
  }
  if (u_log == 1) v = log(v) / log(10.0);
  float t = (u_hi > u_lo) ? clamp((v - u_lo) / (u_hi - u_lo), 0.0, 1.0) : 0.5;
  int i = clamp(int(floor(t * 255.0 + 0.5)), 0, 255);
  frag_color = texelFetch(u_lut, ivec2(i, 0), 0);
}
