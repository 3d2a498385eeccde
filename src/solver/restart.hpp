#pragma once
// Checkpoints of a run in its output folder: the newest valid one to continue from, and the two
// slots (checkpoint_A.bin / checkpoint_B.bin) written in turn, so that the newest valid
// checkpoint is never the one being overwritten.
#include <filesystem>
#include <functional>
#include <string>
#include <utility>

#include "case/case.hpp"
#include "io/checkpoint.hpp"
#include "parallel/communicator.hpp"

namespace gransph {

template <int Dim>
struct RestartPoint {
  Checkpoint<Dim> ck;  // on several ranks ck.particles are this rank's part (below)
  std::vector<std::uint64_t> keys;  // on several ranks: the serial-order keys of ck.particles
  std::filesystem::path file;
  int slot = 0;
};

// The newest valid checkpoint in `dir`; a damaged or foreign one is reported through `warn` and
// skipped. Refuses a checkpoint whose diagnostics.csv has other columns (an older gransph) and a
// run that already finished at or after case.end_time.
//
// On several ranks (collective): every rank reads the manifests, then only its part of the pieces
// — of P pieces on Q ranks rank r reads pieces [r P / Q, (r + 1) P / Q), about a share's worth, so
// that no rank holds the whole system (the particles then go to their owners: Solver::restore);
// on P = Q ranks rank r reads piece r. A piece that is missing, damaged or overwritten refuses its
// checkpoint on every rank, named by the lowest rank that found it. A whole (serial) checkpoint is
// read and checked by rank 0 alone, which sends its bookkeeping to the others.
template <int Dim>
RestartPoint<Dim> load_restart_point(const std::filesystem::path& dir, const Case& c,
                                     const std::function<void(const std::string&)>& warn,
                                     const Communicator& comm);

class CheckpointSlots {
 public:
  // `next_slot`: where the next checkpoint goes (0: A); after a restart, never the slot continued from.
  CheckpointSlots(std::filesystem::path dir, int next_slot) : dir_(std::move(dir)), next_(next_slot) {}
  // Writes `ck` to the older slot (and removes that slot's pieces of an earlier run on several ranks); returns its file.
  template <int Dim>
  std::filesystem::path write(const Checkpoint<Dim>& ck);
  // On several ranks: every rank writes its piece of the next checkpoint; once all are written, rank
  // 0 the manifest (`ck` without particles) and the other ranks skip() to the next slot.
  template <int Dim>
  CheckpointPiece write_piece(const Particles<Dim>& owned, const std::vector<std::uint64_t>& keys,
                              std::uint64_t case_hash, long steps, int rank) const;
  template <int Dim>
  std::filesystem::path write_manifest(const Checkpoint<Dim>& ck, const std::vector<CheckpointPiece>& pieces);
  std::filesystem::path skip() {  // returns the manifest's file
    const std::filesystem::path file = checkpoint_path(dir_, next_);
    next_ = 1 - next_;
    return file;
  }

 private:
  void remove_pieces_from(int first_rank) const;  // of the next slot
  std::filesystem::path dir_;
  int next_;
};

}  // namespace gransph
