// Structs and constants shared by the host (C++) and the GL kernels (GLSL 4.50). The host checks
// the layouts with static_assert in src/gl/shared_layout.cpp; the GLSL side gets this file
// pasted in front of the kernel by src/gl/shader_program.cpp (no #include in core GLSL).
//
// Only vec4 / ivec4 and 32-bit scalars, so std140 (the uniform block) and std430 (the storage
// buffers) lay them out as plain C++ does with 16-byte aligned vectors.
#ifndef ISOCAST_SHADERS_SHARED_H
#define ISOCAST_SHADERS_SHARED_H

#ifdef __cplusplus
#include <cstdint>
namespace isocast::gl::shared {
struct alignas(16) vec4 {
  float x = 0, y = 0, z = 0, w = 0;
};
struct alignas(16) ivec4 {
  std::int32_t x = 0, y = 0, z = 0, w = 0;
};
using uint = std::uint32_t;
#endif

// Limits, equal to the CPU reference's (the parity test checks they agree).
#define ISOCAST_MAX_SURFACES 8
#define ISOCAST_MAX_CROSSINGS 8
#define ISOCAST_OPAQUE_ALPHA 0.99
#define ISOCAST_MARGIN_SAMPLES 1  // two-pass: start this many samples before a predicted crossing
#define ISOCAST_GROWTH_MAX_ROUNDS 64  // two-pass growth: rounds at most (cpu kGrowthMaxRounds)
#define ISOCAST_NOT_SEARCHED 2147483647  // growth: pass 2 never sampled the pixel (culled)
#define ISOCAST_GROWTH_MAX_GROUPS 65535  // growth's march: GL's least maximum work group count
#define ISOCAST_LOCAL_SIZE 8      // compute work groups are 8 x 8 pixels

// PixelClass (include/isocast/render.h) values.
#define ISOCAST_CLASS_TRACED 0
#define ISOCAST_CLASS_CULLED 1
#define ISOCAST_CLASS_INNER 2
#define ISOCAST_CLASS_OUTLINE 3
#define ISOCAST_CLASS_LAYER_CHANGE 4
#define ISOCAST_CLASS_COUNT 5

// Stats variant: 64-bit counters as (low, high) uint pairs in one storage buffer.
#define ISOCAST_COUNTER_PASS1 0
#define ISOCAST_COUNTER_PASS2 1
#define ISOCAST_COUNTER_SHADING 2
#define ISOCAST_COUNTER_GROWN 3          // pixels growth marched
#define ISOCAST_COUNTER_CLASS_SAMPLES 4  // + pixel class (pass 2 and growth)
#define ISOCAST_COUNTER_COUNT (4 + ISOCAST_CLASS_COUNT)

// A packed crossing of T: bits 0..23 lattice index k of the first sample past it, bit 24 rising,
// bits 25..27 the surface. The host refuses rays that could need k >= 2^24.
#define ISOCAST_CROSSING_K_MASK 0x00FFFFFFu
#define ISOCAST_CROSSING_RISING 0x01000000u
#define ISOCAST_CROSSING_SURFACE_SHIFT 25
#define ISOCAST_CROSSING_MAX_K 16777215

// AuxTexel::header: bits 0..3 layer + 1 (0: miss), bits 4..7 crossing count, bit 8 overflow
// (more crossings than remembered), bit 9 done (reached opacity 0.99).
#define ISOCAST_HEADER_COUNT_SHIFT 4
#define ISOCAST_HEADER_OVERFLOW 0x100u
#define ISOCAST_HEADER_DONE 0x200u

// Per-frame constants (uniform block, std140, binding 0). Everything the rays need is in index
// space, converted once from double on the host (src/gl/gl_renderer.cpp, frame_params()).
struct FrameParams {
  vec4 eye;      // index space: perspective eye, or ortho image-centre origin
  vec4 forward;  // index space: W2I * forward
  vec4 right;    // index space: W2I * right
  vec4 up;       // index space: W2I * up
  vec4 world_forward, world_right, world_up;  // world basis (the headlight direction)
  vec4 screen;          // sx = (px + 0.5) * x + y, sy = (py + 0.5) * z + w
  vec4 box_hi;          // xyz: index-space box of voxel centres (lo = 0); w: step h in mm
  vec4 normal_row0;     // transpose(W2I), row-major rows in xyz:
  vec4 normal_row1;     //   index-space gradient -> world normal
  vec4 normal_row2;
  vec4 shading;     // ambient, diffuse, specular, shininess
  vec4 background;  // rgba
  vec4 iso[ISOCAST_MAX_SURFACES];    // x: isovalue in the sampler's units
  vec4 color[ISOCAST_MAX_SURFACES];  // rgba, a = opacity
  ivec4 dims;    // volume nx, ny, nz; w: surface count
  ivec4 config;  // x: refine iterations, y: orthographic, z: n, w: cull footprint (2 or 4)
  ivec4 image;   // width, height, T width, T height
  ivec4 bricks;        // bricked variant: bricks per axis (x fastest in the brick index)
  ivec4 brick_stride;  // bricked variant: brick b of an axis starts at voxel b * stride
};

// One texel of the auxiliary image T (storage buffer, std430, binding 1): everything pass 2
// reads, and the texel's own pixel, which pass 2 copies.
struct AuxTexel {
  float depth;  // first hit (world mm from the ray origin), +inf on a miss
  uint color;   // the finished pixel, RGBA8 packed little-endian (r in the low byte)
  uint header;  // see ISOCAST_HEADER_*
  float t_in;   // the ray's lattice origin: crossing k lies at t_in + k*h (cpu RayResult::t_in)
  uint crossings[ISOCAST_MAX_CROSSINGS];  // see ISOCAST_CROSSING_*
};

#ifdef __cplusplus
}  // namespace isocast::gl::shared
#endif
#endif
