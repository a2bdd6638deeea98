#include "distributed/mpi_session.h"

#include <cstdio>
#include <vector>

namespace isocast::cli {

MpiSession::MpiSession() {
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (!initialized) MPI_Init(nullptr, nullptr);
  // Errors come back as codes, so that a failed call is reported like any other failure.
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() { MPI_Finalize(); }

void MpiSession::agree(const std::string& error) {
  // The first rank that failed, or size_ when none did.
  const int mine = error.empty() ? size_ : rank_;
  int first = size_;
  MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  if (first == size_) return;
  int length = first == rank_ ? int(error.size()) : 0;
  MPI_Bcast(&length, 1, MPI_INT, first, MPI_COMM_WORLD);
  std::vector<char> text(error.begin(), error.end());
  text.resize(std::size_t(length));
  MPI_Bcast(text.data(), length, MPI_CHAR, first, MPI_COMM_WORLD);
  const std::string message = "rank " + std::to_string(first) + " of " + std::to_string(size_) +
                              ": " + std::string(text.begin(), text.end());
  std::fprintf(stderr, "isocast: error: %s\n", message.c_str());
  std::fflush(stderr);
  MPI_Barrier(MPI_COMM_WORLD);
  throw RankFailure(message);
}

}  // namespace isocast::cli
