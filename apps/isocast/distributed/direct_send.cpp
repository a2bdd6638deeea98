#include "distributed/direct_send.h"

#include <chrono>

#include "isocast/error.h"

namespace isocast::cli {
namespace {

// Row y0 of rank r's band: the rows split as evenly as they go.
int band_start(int r, int ranks, int height) {
  return int(std::int64_t(height) * r / ranks);
}

// A contiguous MPI type of `bytes` bytes, freed with the object: counts are then pixels, which
// fit an int for every image side up to 16384.
class ByteType {
 public:
  explicit ByteType(int bytes) {
    MPI_Type_contiguous(bytes, MPI_BYTE, &type_);
    MPI_Type_commit(&type_);
  }
  ~ByteType() { MPI_Type_free(&type_); }
  ByteType(const ByteType&) = delete;
  ByteType& operator=(const ByteType&) = delete;
  MPI_Datatype get() const { return type_; }

 private:
  MPI_Datatype type_;
};

void check(int code, const char* what) {
  if (code == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(code, text, &length);
  throw InputError(std::string(what) + ": " + std::string(text, std::size_t(length)));
}

template <class T, class Whole>
void gather_band(const std::vector<T>& band, Whole& whole, const std::vector<int>& counts,
                 const std::vector<int>& displs, const ByteType& type, int rank) {
  check(MPI_Gatherv(band.data(), int(band.size()), type.get(), rank == 0 ? whole.data() : nullptr,
                    counts.data(), displs.data(), type.get(), 0, MPI_COMM_WORLD),
        "gathering the composited image");
}

}  // namespace

CompositeResult composite_direct_send(const MpiSession& mpi, const std::vector<PartPixel>& part,
                                      const std::vector<int>& order, int width, int height,
                                      const Rgba& background) {
  const auto start = std::chrono::steady_clock::now();
  const int ranks = mpi.size(), rank = mpi.rank();
  std::vector<int> counts(ranks), displs(ranks);
  for (int r = 0; r < ranks; ++r) {
    displs[r] = band_start(r, ranks, height) * width;
    counts[r] = band_start(r + 1, ranks, height) * width - displs[r];
  }
  const int mine = counts[rank];
  // Every rank's part of my band, one after the other in rank order.
  std::vector<PartPixel> received(std::size_t(mine) * ranks);
  std::vector<int> recv_counts(ranks, mine), recv_displs(ranks);
  for (int r = 0; r < ranks; ++r) recv_displs[r] = r * mine;
  const ByteType pixel(sizeof(PartPixel));
  check(MPI_Alltoallv(part.data(), counts.data(), displs.data(), pixel.get(), received.data(),
                      recv_counts.data(), recv_displs.data(), pixel.get(), MPI_COMM_WORLD),
        "sending the parts");
  std::vector<const PartPixel*> in_order;
  for (int r : order) in_order.push_back(received.data() + std::size_t(r) * mine);
  std::vector<Rgba8> color(mine);
  std::vector<float> depth(mine);
  std::vector<std::int8_t> layer(mine);
  composite_parts(in_order, std::size_t(mine), background, color.data(), depth.data(),
                  layer.data());

  CompositeResult out;
  if (rank == 0) {
    out.frame.color = Image<Rgba8>(width, height);
    out.frame.depth = Image<float>(width, height);
    out.frame.layer = Image<std::int8_t>(width, height);
  }
  gather_band(color, out.frame.color.pixels, counts, displs, ByteType(sizeof(Rgba8)), rank);
  gather_band(depth, out.frame.depth.pixels, counts, displs, ByteType(sizeof(float)), rank);
  gather_band(layer, out.frame.layer.pixels, counts, displs, ByteType(1), rank);
  for (int r = 0; r < ranks; ++r)
    if (r != rank) out.bytes_sent += std::uint64_t(counts[r]) * sizeof(PartPixel);
  if (rank != 0) out.bytes_sent += std::uint64_t(mine) * (sizeof(Rgba8) + sizeof(float) + 1);
  out.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
               .count();
  return out;
}

}  // namespace isocast::cli
