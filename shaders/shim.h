// The language shim that lets one kernel source compile as GLSL 4.50, GLSL ES 3.00 and C++20.
//
// The shared kernel files (kernel_*.glsl) are written in the common subset of the two languages:
// GLSL types and functions (vec3, ivec3, uint, floor, clamp, min, ...), which C++ gets from GLM
// with GLSL's semantics; float literals with an `f` suffix (C++ would make `1.0` a double);
// component access (.x, .r), never swizzles; no array parameters; for ES, no `const` locals
// (ES wants constant initializers), explicit int/uint/float conversions, and T and the pyramid
// read through accessor functions (aux_header(t), pyr_word(w), ...) each backend defines.
// What differs is behind these macros. In C++ the kernel files are included into a class body (src/cpu/ray_kernel.h), so
// their globals become the members of one ray's state and their functions its methods; in GLSL
// the host pastes them after this file and the contract (src/gl/shader_program.cpp).
#ifndef ISOCAST_SHADERS_SHIM_H
#define ISOCAST_SHADERS_SHIM_H

#ifdef __cplusplus
#include <glm/glm.hpp>

#include <cmath>

namespace isocast::shader {
using namespace glm;  // the GLSL names, inside this namespace only
// GLSL's abs of a float clears the sign bit, one instruction; GLM's compares and negates.
using glm::abs;
[[gnu::always_inline]] inline float abs(float x) { return std::fabs(x); }
}  // namespace isocast::shader

#define ISOCAST_OUT(type) type&
#define ISOCAST_INOUT(type) type&
// The functions of the walks' inner loops, inlined into them on the CPU (GCC's heuristics
// otherwise keep them out of line, and the ray's state in memory across each call).
#define ISOCAST_INLINE [[gnu::always_inline]]
// The kernels' hot functions built for x86-64-v3 (AVX2, BMI2: three-operand forms, fewer moves)
// and for any x86-64, picked when the program loads (CMakeLists.txt ISOCAST_ISA_CLONES). The
// same floats in both: no fma (below), and every other operation is IEEE's in either.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(ISOCAST_NO_ISA_CLONES)
#define ISOCAST_CLONED __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define ISOCAST_CLONED
#endif
// A short loop of constant trip count unrolled, so that its indices into the cell's arrays are
// constants (GCC keeps the gradient's 8 corners a loop otherwise).
#define ISOCAST_UNROLL _Pragma("GCC unroll 8")
// C++ does not contract a*b+c into an fma: the build says -ffp-contract=off (CMakeLists.txt);
// GLSL must be told so with `precise`.
#define ISOCAST_PRECISE
// The CPU always counts samples and records every ray's crossings; it costs nothing measurable.
#define ISOCAST_COUNT(var) ++var
#define ISOCAST_RECORD true
#else
#define ISOCAST_OUT(type) out type
#define ISOCAST_INOUT(type) inout type
#define ISOCAST_INLINE
#define ISOCAST_CLONED
#define ISOCAST_UNROLL
#ifdef GL_ES  // GLSL ES 3.00 (WebGL2) has no `precise`: its compiler may fuse (docs/design.md)
#define ISOCAST_PRECISE
precision highp float;
precision highp int;
#else
#define ISOCAST_PRECISE precise
#endif
#ifdef ISOCAST_STATS
#define ISOCAST_COUNT(var) ++var
#else
#define ISOCAST_COUNT(var)
#endif
#ifdef ISOCAST_RECORD_CROSSINGS
#define ISOCAST_RECORD true
#else
#define ISOCAST_RECORD false
#endif
#endif

#endif
