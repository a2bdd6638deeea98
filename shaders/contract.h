// The kernel contract: every constant, limit, binding point and shared struct of the ray kernels,
// defined once for the C++ backend and the GLSL one. C++ includes it (after shaders/shim.h);
// the GL host pastes it in front of the kernels (src/gl/shader_program.cpp). The host checks
// the struct layouts and the public mirrors of these values (include/isocast/render.h) with
// static_assert in src/core/frame_params.cpp.
//
// Structs hold only vec4 / ivec4 and 32-bit scalars, so std140 (the uniform block) and std430
// (the storage buffers) lay them out as C++ does.
#ifndef ISOCAST_SHADERS_CONTRACT_H
#define ISOCAST_SHADERS_CONTRACT_H

#ifdef __cplusplus
#include "shaders/shim.h"
namespace isocast::shader {
#endif

// ---------------------------------------------------------------- limits
#define ISOCAST_MAX_SURFACES 8
#define ISOCAST_MAX_CROSSINGS 8  // crossings a ray remembers (T needs them)
#define ISOCAST_MIN_N 1          // two-pass reduction factor of T
#define ISOCAST_MAX_N 64
#define ISOCAST_MAX_IMAGE_SIDE 16384
#define ISOCAST_MAX_REFINE 30          // bisection steps per crossing
#define ISOCAST_MIN_STEP_VOXELS 64     // the step is at least 1/64 of the smallest spacing
#define ISOCAST_OPAQUE_ALPHA 0.99f     // early ray termination
#define ISOCAST_MARGIN_SAMPLES 1       // two-pass: start this many samples before a prediction
#define ISOCAST_GROWTH_MAX_ROUNDS 64   // growth: rounds at most
#define ISOCAST_NOT_SEARCHED 2147483647  // growth: pass 2 never sampled the pixel (culled)
#define ISOCAST_MAX_LEVELS 4             // levels of the min-max pyramid
#define ISOCAST_MAX_CELL 256             // its largest cell side, in voxel cells
#define ISOCAST_BEAM_VOXEL_BOX 2.0f  // a beam box over more voxel cells a pixel stops at the pyramid

// ---------------------------------------------------------------- GL dispatch and bindings
#define ISOCAST_LOCAL_SIZE 8             // compute work groups are 8 x 8 invocations
#define ISOCAST_GROWTH_MAX_GROUPS 65535  // growth's march: GL's least maximum work group count
#define ISOCAST_BIND_FRAME 0             // uniform block: FrameParams
#define ISOCAST_BIND_AUX 1               // storage: T, AuxTexel[]
#define ISOCAST_BIND_BRICKS 2            // storage: per-brick atlas offsets
#define ISOCAST_BIND_COUNTERS 3          // storage: the stats variant's counters
#define ISOCAST_BIND_GROWTH 4            // storage: growth's header and candidate list
#define ISOCAST_BIND_PYRAMID 5           // storage: the min-max pyramid's cells
#define ISOCAST_UNIT_VOLUME 0            // texture unit of the volume (or its atlas)
#define ISOCAST_IMAGE_COLOR 0            // image units of the frame's images
#define ISOCAST_IMAGE_DEPTH 1
#define ISOCAST_IMAGE_LAYER 2
#define ISOCAST_IMAGE_CLASS 3
#define ISOCAST_IMAGE_SEARCHED 4  // growth: the first lattice sample a pixel was searched from
#define ISOCAST_IMAGE_FOUND 5     // growth: the round a pixel was found in (0: pass 2, -1: not)

// ---------------------------------------------------------------- pixel classes
// PixelClass (include/isocast/render.h) values: the paper's Fig. 4.
#define ISOCAST_CLASS_TRACED 0
#define ISOCAST_CLASS_CULLED 1
#define ISOCAST_CLASS_INNER 2
#define ISOCAST_CLASS_OUTLINE 3
#define ISOCAST_CLASS_LAYER_CHANGE 4
#define ISOCAST_CLASS_COUNT 5

// ---------------------------------------------------------------- counters (GL stats variant)
// 64-bit counters as (low, high) uint pairs in one storage buffer.
#define ISOCAST_COUNTER_PASS1 0
#define ISOCAST_COUNTER_PASS2 1
#define ISOCAST_COUNTER_SHADING 2
#define ISOCAST_COUNTER_GROWN 3          // pixels growth marched
#define ISOCAST_COUNTER_CELLS 4          // walk steps of the skipping marches and the beams
#define ISOCAST_COUNTER_CERTIFIED 5      // pixels started past their entry by a certificate
#define ISOCAST_COUNTER_CORRECTED 6      // pixels whose T prediction the certificate refused
#define ISOCAST_COUNTER_CLASS_SAMPLES 7  // + pixel class (pass 2 and growth)
#define ISOCAST_COUNTER_FALLBACK (7 + ISOCAST_CLASS_COUNT)  // + class: marched from the entry
#define ISOCAST_COUNTER_CELLS_PASS1 (7 + 2 * ISOCAST_CLASS_COUNT)  // pass 1's share of CELLS
// Exact intersection: voxel values read and voxel cells tested, in all and in pass 1.
#define ISOCAST_COUNTER_READS (8 + 2 * ISOCAST_CLASS_COUNT)
#define ISOCAST_COUNTER_READS_PASS1 (9 + 2 * ISOCAST_CLASS_COUNT)
#define ISOCAST_COUNTER_TESTS (10 + 2 * ISOCAST_CLASS_COUNT)
#define ISOCAST_COUNTER_TESTS_PASS1 (11 + 2 * ISOCAST_CLASS_COUNT)
#define ISOCAST_COUNTER_BEAM_STEPS (12 + 2 * ISOCAST_CLASS_COUNT)  // pass 1's beams' steps
#define ISOCAST_COUNTER_BEAM_CELLS (13 + 2 * ISOCAST_CLASS_COUNT)  // ... and the cells covered
#define ISOCAST_COUNTER_COUNT (14 + 2 * ISOCAST_CLASS_COUNT)

// ---------------------------------------------------------------- T's packed texels
// A crossing: bits 0..23 the lattice index k of the first sample past it, bit 24 rising,
// bits 25..27 the surface. Settings that allow rays of 2^24 samples or more are refused.
#define ISOCAST_CROSSING_K_MASK 0x00FFFFFFu
#define ISOCAST_CROSSING_RISING 0x01000000u
#define ISOCAST_CROSSING_SURFACE_SHIFT 25
#define ISOCAST_CROSSING_MAX_K 16777215
// AuxTexel::header: bits 0..3 layer + 1 (0: miss), bits 4..7 crossing count, bit 8 overflow
// (more crossings than remembered), bit 9 done (reached ISOCAST_OPAQUE_ALPHA).
#define ISOCAST_HEADER_LAYER_MASK 0xFu
#define ISOCAST_HEADER_COUNT_SHIFT 4
#define ISOCAST_HEADER_OVERFLOW 0x100u
#define ISOCAST_HEADER_DONE 0x200u

// ---------------------------------------------------------------- the min-max pyramid
// A cell's range as stored: for 8- and 16-bit volumes one word, the minimum in the low 16 bits
// and the maximum in the high ones, unsigned or signed; otherwise two words, the minimum and
// the maximum as floats. Levels follow each other in one array (FrameParams::skip_offset).
#define ISOCAST_RANGE_U16 0
#define ISOCAST_RANGE_I16 1
#define ISOCAST_RANGE_F32 2
// FrameParams::skip.w flags: the marches skip (else the pyramid serves certification alone);
// samples come from the texture unit's filter (placed to 1/256 voxel).
#define ISOCAST_SKIP_MARCHES 1
#define ISOCAST_SKIP_FILTERED 2
// ... and the walks look down to voxel cells, whose ranges come from their 8 voxels.
#define ISOCAST_SKIP_VOXELS 4

// ---------------------------------------------------------------- growth's buffer
// Growth's storage buffer starts with these words, reset before every round: the hits of the
// round, its candidates, the march's indirect dispatch (x, y, z) and padding; the list follows.
#define ISOCAST_GROWTH_HEADER_WORDS 8
#define ISOCAST_GROWTH_DISPATCH_WORD 2

// Per-frame constants (uniform block, std140). Everything the rays need is in index space,
// converted once from double on the host (src/core/frame_params.cpp).
struct FrameParams {
  vec4 eye;      // index space: perspective eye, or ortho image-centre origin
  vec4 forward;  // index space: W2I * forward
  vec4 right;    // index space: W2I * right
  vec4 up;       // index space: W2I * up
  vec4 world_forward;
  vec4 world_right;
  vec4 world_up;     // world basis (the headlight direction)
  vec4 screen;       // sx = (px + 0.5) * x + y, sy = (py + 0.5) * z + w
  vec4 box_hi;       // xyz: index-space box of voxel centres (lo = 0); w: step h in mm
  vec4 normal_row0;  // transpose(W2I), row-major rows in xyz:
  vec4 normal_row1;  //   index-space gradient -> world normal
  vec4 normal_row2;
  vec4 shading;     // ambient, diffuse, specular, shininess
  vec4 background;  // rgba
  vec4 iso[ISOCAST_MAX_SURFACES];    // x: isovalue in the sampler's units, y: in data units
  vec4 color[ISOCAST_MAX_SURFACES];  // rgba, a = opacity
  ivec4 dims;          // volume nx, ny, nz; w: surface count
  ivec4 config;        // x: refine iterations, y: orthographic, z: n, w: cull footprint (2 or 4)
  ivec4 image;         // width, height, T width, T height
  ivec4 bricks;        // GL bricked variant: bricks per axis (x fastest in the brick index)
  ivec4 brick_stride;  // GL bricked variant: brick b of an axis starts at voxel b * stride
  // Empty-space skipping (kernel_walk.glsl). skip: x levels of the min-max pyramid (0: none),
  // y its range format (ISOCAST_RANGE_*), z words per cell, w flags (ISOCAST_SKIP_*).
  // skip_grid[l]: xyz cells per axis, w the cell side in voxel cells. skip_offset: the first
  // word of each level.
  ivec4 skip;
  ivec4 skip_grid[ISOCAST_MAX_LEVELS];
  ivec4 skip_offset;
  // Certified two-pass (kernel_beam.glsl): x, y bound the distance t of every sample of every
  // ray of the frame (world mm; the volume's bounding sphere); z 1 to certify, 0 not.
  vec4 beam;
  // Distributed rendering (isocast/distributed.h). window: xyz the first voxel the sampler and
  // the pyramid hold, in the whole volume's index space (0 unless a brick); w 1 when every ray
  // takes only its part: the samples p with own_lo <= p < own_hi (xyz, per axis), and the one
  // before the first of them; exact (mode.x): the voxel cells m with own_lo <= m < own_hi.
  // window_dims: xyz the voxels held per axis. region_lo .. region_hi (xyz) hold every sample
  // and cell of every ray's part (the beams look no further).
  ivec4 window;
  ivec4 window_dims;
  vec4 own_lo;
  vec4 own_hi;
  vec4 region_lo;
  vec4 region_hi;
  // x: 1 for the exact intersection (kernel_exact.glsl), 0 for the sampled lattice.
  ivec4 mode;
};

// One texel of the auxiliary image T (storage buffer, std430): everything pass 2 reads, and
// the texel's own pixel, which pass 2 copies.
struct AuxTexel {
  float depth;  // first hit (world mm from the ray origin), +inf on a miss
  uint color;   // the finished pixel, RGBA8 packed little-endian (r in the low byte)
  uint header;  // see ISOCAST_HEADER_*
  float t_in;   // the ray's lattice origin: crossing k lies at t_in + k*h
  uint crossings[ISOCAST_MAX_CROSSINGS];  // see ISOCAST_CROSSING_*
  // Certified two-pass: no ray of the pixels of the cell this texel starts (texels i..i+1,
  // j..j+1) has a sample in an active cell before this distance; +inf: none anywhere.
  float beam;
};

#ifdef __cplusplus
}  // namespace isocast::shader
#endif
#endif
