// Sort-last compositing over MPI by direct send: the image is cut into one band of rows per
// rank; every rank sends each band of its part to the band's rank, which composites the parts
// front to back (composite_parts) and sends its finished band to rank 0.
#pragma once

#include <cstdint>
#include <vector>

#include "distributed/mpi_session.h"
#include "isocast/distributed.h"

namespace isocast::cli {

struct CompositeResult {
  Frame frame;                    // rank 0: colour, depth and layer of the whole image
  double ms = 0;                  // this rank's time in compositing, exchanges included
  std::uint64_t bytes_sent = 0;   // by this rank, to other ranks
};

// `part`: this rank's pixels (part_pixels), `order`: the ranks front to back.
CompositeResult composite_direct_send(const MpiSession& mpi, const std::vector<PartPixel>& part,
                                      const std::vector<int>& order, int width, int height,
                                      const Rgba& background);

}  // namespace isocast::cli
