#include "cpu/ray_kernel.h"

namespace isocast::cpu {

FrameSetup make_frame_setup(const Volume& volume, const Camera& camera,
                            const RenderSettings& settings) {
  FrameSetup f;
  f.params = make_frame_params(volume, camera, settings);
  f.camera = camera;
  f.world_to_index = inverse(volume.index_to_world());
  f.volume_origin = volume.geometry().origin;
  return f;
}

}  // namespace isocast::cpu
