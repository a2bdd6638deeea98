// MPI for `isocast render --distributed`: the session (init and finalize) and the rule that
// keeps a failure on one rank from hanging the others: every step that can fail is run on all
// ranks and agreed on before anyone goes on to communicate.
#pragma once

#include <mpi.h>

#include <stdexcept>
#include <string>

namespace isocast::cli {

// A step failed on some rank and every rank has said so on stderr (MpiSession::all): the job
// ends with exit status 2.
struct RankFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class MpiSession {
 public:
  MpiSession();
  ~MpiSession();  // MPI_Finalize
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }

  // Runs `step` on this rank, then agrees with all ranks on how it went: when it threw on any
  // of them, every rank prints "isocast: error: rank R of P: MESSAGE" with the first failed
  // rank's message, waits until all have, and throws RankFailure, so all of them stop instead
  // of waiting for the failed one. (mpirun ends the job when the first rank exits non-zero:
  // the wait lets every rank's message out first.)
  template <class F>
  void all(F&& step) {
    std::string error;
    try {
      step();
    } catch (const std::exception& e) {
      error = e.what();
      if (error.empty()) error = "failed";
    }
    agree(error);
  }

 private:
  void agree(const std::string& error);
  int rank_ = 0, size_ = 1;
};

}  // namespace isocast::cli
