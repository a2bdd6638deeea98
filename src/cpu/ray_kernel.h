// The CPU backend's ray kernel: the shared kernel source (shaders/kernel_*.glsl), compiled as C++
// inside a class, so that its globals are one ray's state and its functions that ray's methods.
// What the CPU adds: the sampler of the volume in its stored type, and rays built in double
// from the Camera and rounded once (the GL backend builds them in float from FrameParams).
#pragma once

#include "core/frame_params.h"
#include "cpu/sampler.h"
#include "isocast/render.h"
#include "shaders/contract.h"

namespace isocast::cpu {

// The frame for the CPU kernels: what the GL kernels read, the camera the rays come from, and
// the volume's min-max pyramid when skipping.
struct FrameSetup {
  shader::FrameParams params;
  Camera camera;
  Mat3 world_to_index;
  Vec3 volume_origin;
  const std::uint32_t* pyramid = nullptr;
};

FrameSetup make_frame_setup(const Volume& volume, const Camera& camera,
                            const RenderSettings& settings);

}  // namespace isocast::cpu

namespace isocast::shader {

// One ray's lattice (kernel_lattice.glsl): r_o, r_d, r_t_in, r_h, r_first, r_count; and the
// finished pixel (kernel_pixel.glsl).
class RayLattice {
 public:
  explicit RayLattice(const cpu::FrameSetup& setup)
      : setup_(setup),
        eye_index_(setup.world_to_index * (setup.camera.eye - setup.volume_origin)),
        forward_index_(setup.world_to_index * setup.camera.forward),
        P(setup.params) {}

  // The ray through the centre of pixel (px, py): Camera::ray in double, moved into index space
  // and rounded to float once; then the slab test, in float as on the GPU. A perspective
  // camera's rays share its eye, an orthographic one's its direction: that one is moved into
  // index space once a frame, the same doubles.
  void make_ray(double px, double py) {
    Vec3 origin, dir;
    setup_.camera.ray(px, py, origin, dir);
    const bool ortho = setup_.camera.orthographic;
    const Vec3 o = ortho ? setup_.world_to_index * (origin - setup_.volume_origin) : eye_index_;
    const Vec3 d = ortho ? forward_index_ : setup_.world_to_index * dir;
    r_o = vec3(float(o.x), float(o.y), float(o.z));
    r_d = vec3(float(d.x), float(d.y), float(d.z));
    r_dir_world = vec3(float(dir.x), float(dir.y), float(dir.z));
    r_h = P.box_hi.w;
    clip_ray();
  }

 private:
  const cpu::FrameSetup& setup_;
  const Vec3 eye_index_, forward_index_;

 protected:
  // A copy, not a reference: the kernel's stores to its own members then cannot alias the
  // frame's parameters, which GCC would otherwise load again after each of them.
  const FrameParams P;

 public:
#include "shaders/kernel_lattice.glsl"
#include "shaders/kernel_pixel.glsl"
};

// The march, refinement, shading and two-pass search of one ray at a time over a volume of
// `Voxel`s. `aux`, two-pass only, is T (pass 2 reads it).
template <class Voxel>
class RayKernel : public RayLattice {
 public:
  RayKernel(const cpu::FrameSetup& setup, const cpu::Sampler<Voxel>& sampler,
            const AuxTexel* t = nullptr)
      : RayLattice(setup),
        sampler_(sampler),
        side_bounds_(P.dims.w == 1 ? sampler.side_bounds(P.iso[0].x)
                                   : typename cpu::Sampler<Voxel>::SideBounds{}),
        aux(t),
        pyr(setup.pyramid) {}

 private:
  // The sampler's reads are always inlined (cpu/sampler.h): GCC otherwise leaves them out of
  // line in the kernels' loops.
  [[gnu::always_inline]] float sample_volume(vec3 p) const { return sampler_.sample(p); }
  [[gnu::always_inline]] vec2 voxel_range(ivec3 c) const {
    return sampler_.corner_range(c.x, c.y, c.z);
  }
  // A box of voxel cells tested at once (kernel_walk.glsl box_active): the voxels of a box
  // are read once, not once for each of the cells that share them.
#define ISOCAST_VOXEL_BOX_RANGE
  vec2 voxel_box_range(ivec3 lo, ivec3 hi) const { return sampler_.box_range(lo, hi); }
  float e_v[8];  // kernel_exact.glsl's voxel cell: its range first, its voxels where needed
  // The exact walk reads only cells of the voxel grid.
  [[gnu::always_inline]] vec2 load_cell(ivec3 c) const {
    return sampler_.grid_cell_range(c.x, c.y, c.z);
  }
  [[gnu::always_inline]] void load_cell_voxels(ivec3 c) {
    sampler_.grid_cell_voxels(c.x, c.y, c.z, e_v);
  }
  // One isovalue's voxel cell (counted from the window's first voxel) decided in the voxels'
  // own type where it can be (kernel_exact.glsl cell_test; Sampler::grid_cell_side): 0 or 1,
  // the side of a cell that holds nothing, -1 where its range must say.
#define ISOCAST_VOXEL_SIDE
  [[gnu::always_inline]] int voxel_side(ivec3 c) const {
    return sampler_.grid_cell_side(c.x, c.y, c.z, side_bounds_);
  }
  float e_o[24];  // ... and the gradient's neighbours of it
  [[gnu::always_inline]] void load_neighbours(ivec3 c) {
    sampler_.cell_neighbours(c.x, c.y, c.z, e_o);
  }
  // A copy, as P: its fields stay in registers across the kernel's stores.
  const cpu::Sampler<Voxel> sampler_;
  const typename cpu::Sampler<Voxel>::SideBounds side_bounds_;
  const AuxTexel* aux;
  const uint* pyr;  // the min-max pyramid's words, when skipping
  // The kernels' reads of T and the pyramid (kernel_twopass.glsl, kernel_walk.glsl).
  float aux_depth(uint t) const { return aux[t].depth; }
  uint aux_color(uint t) const { return aux[t].color; }
  uint aux_header(uint t) const { return aux[t].header; }
  float aux_t_in(uint t) const { return aux[t].t_in; }
  uint aux_crossing(uint t, int c) const { return aux[t].crossings[c]; }
  float aux_beam(uint t) const { return aux[t].beam; }
  [[gnu::always_inline]] uint pyr_word(uint w) const { return pyr[w]; }

 public:
#include "shaders/kernel_ray.glsl"
#include "shaders/kernel_walk.glsl"
#include "shaders/kernel_march.glsl"
#include "shaders/kernel_exact.glsl"
#include "shaders/kernel_beam.glsl"
#include "shaders/kernel_twopass.glsl"
};

}  // namespace isocast::shader

namespace isocast::cpu {
using shader::AuxTexel;
using shader::RayKernel;
using shader::RayLattice;
}  // namespace isocast::cpu
