// The finished pixel, shared by both backends and by distributed compositing
// (src/core/compositing.cpp): a premultiplied colour over the frame's background, in 8 bits,
// and its packed form. Needs P, the frame (shaders/contract.h).

// A premultiplied colour (composited front to back) over the background, un-premultiplied and
// rounded to 8 bits.
uvec4 premultiplied_to_rgba8(vec4 acc) {
  vec4 bg = P.background;
  ISOCAST_PRECISE float rest = (1.0f - acc.a) * bg.a;
  ISOCAST_PRECISE float a = acc.a + rest;
  ISOCAST_PRECISE vec3 premul = vec3(acc.r, acc.g, acc.b) + rest * vec3(bg.r, bg.g, bg.b);
  ISOCAST_PRECISE vec3 v = a > 0.0f ? premul / a : vec3(0);
  ISOCAST_PRECISE vec3 rgb = clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f;
  ISOCAST_PRECISE float a8 = clamp(a, 0.0f, 1.0f) * 255.0f + 0.5f;
  return uvec4(uvec3(rgb), uint(a8));
}

uint pack_rgba8(uvec4 c) {
  return c.r | (c.g << 8) | (c.b << 16) | (c.a << 24);
}
uvec4 unpack_rgba8(uint p) {
  return uvec4(p & 0xFFu, (p >> 8) & 0xFFu, (p >> 16) & 0xFFu, p >> 24);
}
