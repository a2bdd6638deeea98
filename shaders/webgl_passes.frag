// The WebGL2 kernels' entry points, as fragment shaders over a full-screen triangle, one per
// build (#defined in front by the page): the baseline (ISOCAST_METHOD_BASELINE), two-pass pass 1
// into T (_PASS1) and pass 2 from it (_PASS2). What they decide is the shared kernel files', as
// in shaders/raycast.comp; here are only the fragment's ray and its outputs. A fragment's
// integer coordinates are its pixel (or texel of T), row 0 first, as the compute kernels index
// their images. Growth is not here: its rounds need atomics (the page draws it in WebAssembly).

// Variants fix at compile time what native GL decides per frame (ISOCAST_EXACT_ONLY or
// _SAMPLED_ONLY, ISOCAST_NO_SKIP, ISOCAST_CERTIFIED), so that each program holds only the code
// its frames run: SwiftShader's compiler runs out of stack on the kernel with every path.
// The ray through the centre of pixel (px, py), built in float from the frame, as on native GL.
void make_ray(float px, float py) {
  camera_ray(px, py, r_o, r_d, r_dir_world);
  r_h = P.box_hi.w;
  clip_ray();
}

uint clamp16(uint v) {
  return min(v, 0xFFFFu);
}

#if defined(ISOCAST_METHOD_BASELINE) || defined(ISOCAST_METHOD_PASS2)
// The pixel: packed RGBA8, depth's bits, layer + 1 | class << 8 | cell steps << 16, and the
// samples and voxel reads it took.
layout(location = 0) out uvec4 o_pixel;
void store_pixel(uvec4 rgba8, float depth, int layer, int cls) {
  o_pixel = uvec4(pack_rgba8(rgba8), floatBitsToUint(depth),
                  uint(layer + 1) | (uint(cls) << 8) | (clamp16(g_cells) << 16),
                  g_samples + g_reads);
}
#endif

#if defined(ISOCAST_METHOD_BASELINE)
void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  reset_result();
  make_ray(float(p.x), float(p.y));
  trace_all();
  store_pixel(finalize_rgba8(), g_depth, g_layer, ISOCAST_CLASS_TRACED);
}
#endif

#if defined(ISOCAST_METHOD_PASS1)
layout(location = 0) out uvec4 o_t0;
layout(location = 1) out uvec4 o_t1;
layout(location = 2) out uvec4 o_t2;
layout(location = 3) out uvec4 o_t3;
// The rays of pixels (n*i, n*j), traced as the baseline traces them, kept whole in T.
void main() {
  ivec2 t = ivec2(gl_FragCoord.xy);
  int n = P.config.z;
  reset_result();
  make_ray(float(n * t.x), float(n * t.y));
  trace_all();
  AuxTexel texel = make_texel();
  uint beam_steps = 0u;
  uint beam_cells = 0u;
#ifdef ISOCAST_CERTIFIED
  // The beam of the cell this texel starts, when it has pixels.
  if (n * t.x < P.image.x && n * t.y < P.image.y) {
    uint walked = g_cells;
    texel.beam = beam_depth(t.x, t.y);
    beam_steps = g_cells - walked;
    beam_cells = g_box;
  }
#endif
  o_t0 = uvec4(floatBitsToUint(texel.depth), texel.color, texel.header,
               floatBitsToUint(texel.t_in));
  o_t1 = uvec4(texel.crossings[0], texel.crossings[1], texel.crossings[2], texel.crossings[3]);
  o_t2 = uvec4(texel.crossings[4], texel.crossings[5], texel.crossings[6], texel.crossings[7]);
  o_t3 = uvec4(floatBitsToUint(texel.beam), g_samples + g_reads,
               clamp16(g_cells) | (clamp16(beam_steps) << 16), beam_cells);
}
#endif

#if defined(ISOCAST_METHOD_PASS2)
void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  int n = P.config.z;
  int i = p.x / n;
  int j = p.y / n;
  if (p.x % n == 0 && p.y % n == 0) {  // this pixel's ray is a texel of T: reuse it
    uint t = texel_index(i, j);
    store_pixel(unpack_rgba8(aux_color(t)), aux_depth(t), texel_layer(t), ISOCAST_CLASS_TRACED);
    o_pixel.w = 0u;  // its work is pass 1's
    o_pixel.z &= 0xFFFFu;
    return;
  }
  classify_cell(i, j);
  reset_result();
  int cls = ISOCAST_CLASS_CULLED;
#ifdef ISOCAST_CERTIFIED
  make_ray(float(p.x), float(p.y));
  cls = search_certified(i, j, p.x, p.y);
#else
  cls = pixel_class(p.x, p.y, i, j);
  if (cls != ISOCAST_CLASS_CULLED) {
    make_ray(float(p.x), float(p.y));
    search_pixel(cls);
  }
#endif
  store_pixel(finalize_rgba8(), g_depth, g_layer, cls);
}
#endif
