#pragma once
// Checkpoints: the full particle state, the integrator state and the run's output bookkeeping,
// enough to continue a run bit-identically (`gransph run CASE --restart OUT_DIR`).
//
// File layout (little-endian, host doubles):
//   8 bytes   magic "GRSPHCKP"
//   u32       format version (checkpoint_format_version)
//   u32       reserved (0)
//   u64       payload length in bytes
//   u64       FNV-1a 64 of the payload
//   payload   see checkpoint.cpp (write_checkpoint): bookkeeping, then the dimension and every
//             field of the particle registry (Particles::for_each_field) in its order
// Written atomically (complete or absent); the newest two are kept (checkpoint_A.bin / _B.bin).
//
// On several ranks each rank writes its piece, checkpoint_A.R.bin (R its rank; magic "GRSPHPCE",
// the same header; payload: case hash, steps, the keys of its owned particles in the serial order
// (parallel/slabs.hpp), the dimension and the fields of its owned particles), and then rank 0 the
// manifest checkpoint_A.bin (magic "GRSPHMAN"; payload: the bookkeeping as above, the dimension,
// and per piece its file name, length and FNV-1a 64 of the whole file). read_checkpoint reads either:
// a manifest with every piece it lists (each must have the listed length and checksum: a piece
// overwritten by a later checkpoint is refused) merged into the serial order — on any rank count.
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "case/case.hpp"
#include "particles/particles.hpp"

namespace gransph {

// 2: the dimension in the payload, no strain_rate_norm. 3: normal on the boundary particles only.
// 4: the hazard maps so far (a DEM run).
constexpr std::uint32_t checkpoint_format_version = 4;

template <int Dim>
struct Checkpoint {
  std::uint64_t case_hash = 0;  // case_hash() of the case that wrote it
  // integrator
  double time = 0, last_dt = 0;
  long steps = 0;
  // output bookkeeping
  int next_frame = 1;  // index of the next output time (t_out = next_frame * output_interval)
  int frames = 0;      // frames written so far (the next VTU's number)
  double rest_since = -1.0;
  double wall_seconds = 0;  // wall time of the run so far (over all its restarts)
  int restarts = 0;
  bool finished = false;  // the run reached its end (end_time or at rest)
  std::string stop_reason;
  std::vector<std::pair<double, std::string>> pvd_frames;  // (time, relative file)
  std::string diagnostics_csv, shear_csv;
  std::string hazard_maps;  // on a DEM: HazardMaps::state() (empty otherwise)
  Particles<Dim> particles;
};

// FNV-1a 64 over a byte range (chainable through `seed`).
std::uint64_t fnv1a64(const void* data, std::size_t n, std::uint64_t seed = 14695981039346656037ull);

// A hash of everything in the resolved case that determines the simulated state: every key but
// case.end_time (a run may be continued to a later end) and case.checkpoint_interval.
std::uint64_t case_hash(const Case& c);

// Serialises and writes atomically; throws Error naming the file on failure.
template <int Dim>
void write_checkpoint(const std::filesystem::path& file, const Checkpoint<Dim>& ck);

// A piece as written: what its manifest lists.
struct CheckpointPiece {
  std::string file;  // the name, in the manifest's folder
  std::uint64_t length = 0, checksum = 0;
};

// One rank's piece: its owned particles (material first, each kind in key order) and their keys.
template <int Dim>
CheckpointPiece write_checkpoint_piece(const std::filesystem::path& file, const Particles<Dim>& owned,
                                       const std::vector<std::uint64_t>& keys, std::uint64_t case_hash, long steps);
// The manifest: `ck`'s bookkeeping (its particles are not written) and the pieces, in rank order.
template <int Dim>
void write_checkpoint_manifest(const std::filesystem::path& file, const Checkpoint<Dim>& ck,
                               const std::vector<CheckpointPiece>& pieces);

// Reads and checks magic, version, length, checksum and (expected_case_hash != 0) the case; a
// manifest with its pieces, merged.
// Throws CheckpointError naming the file and what is wrong.
template <int Dim>
Checkpoint<Dim> read_checkpoint(const std::filesystem::path& file, std::uint64_t expected_case_hash);

// The same in parts, for a restart on several ranks where each reads only some of the pieces:
// the file checked as above, its bookkeeping and the pieces its manifest lists (not read); a whole
// (serial) checkpoint has no pieces and its particles are read with it.
template <int Dim>
struct CheckpointIndex {
  Checkpoint<Dim> ck;
  std::vector<CheckpointPiece> pieces;
};
template <int Dim>
CheckpointIndex<Dim> read_checkpoint_index(const std::filesystem::path& file, std::uint64_t expected_case_hash);
// Whether `file` starts as a manifest does (its first 8 bytes; not checked further).
bool is_checkpoint_manifest(const std::filesystem::path& file);
// A checkpoint's bookkeeping (all but its particles) as bytes, and back: what a restart on several
// ranks sends from rank 0, which read a whole checkpoint, to the others.
template <int Dim>
std::string checkpoint_bookkeeping(const Checkpoint<Dim>& ck);
template <int Dim>
Checkpoint<Dim> checkpoint_of_bookkeeping(const std::string& bytes);
// Pieces [first, last) of the manifest `manifest` lists, each checked against it (a piece missing,
// damaged or overwritten throws CheckpointError naming it): their particles in the serial order
// (material first, each kind by key), and their keys in `keys`.
template <int Dim>
Particles<Dim> read_checkpoint_pieces(const std::filesystem::path& manifest, const std::vector<CheckpointPiece>& pieces,
                                      std::size_t first, std::size_t last, std::vector<std::uint64_t>& keys);

// The two checkpoint slots in an output folder.
std::filesystem::path checkpoint_path(const std::filesystem::path& out_dir, int slot);  // slot 0: A, 1: B
// Rank `rank`'s piece of the slot's checkpoint: checkpoint_A.R.bin.
std::filesystem::path checkpoint_piece_path(const std::filesystem::path& out_dir, int slot, int rank);

}  // namespace gransph
