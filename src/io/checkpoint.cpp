#include "io/checkpoint.hpp"

#include <cerrno>
#include <cstring>
#include <algorithm>
#include <numeric>
#include <string_view>
#include <system_error>
#include <fstream>
#include <sstream>
#include <type_traits>

#include <fmt/format.h>

#include "core/error.hpp"
#include "io/atomic_file.hpp"

namespace gransph {

namespace {

constexpr char magic[8] = {'G', 'R', 'S', 'P', 'H', 'C', 'K', 'P'};           // a whole checkpoint
constexpr char manifest_magic[8] = {'G', 'R', 'S', 'P', 'H', 'M', 'A', 'N'};  // the list of the pieces
constexpr char piece_magic[8] = {'G', 'R', 'S', 'P', 'H', 'P', 'C', 'E'};     // one rank's particles
constexpr std::size_t header_size = 8 + 4 + 4 + 8 + 8;

// Arrays stored as raw bytes: scalars and Eigen's fixed-size matrices (plain doubles, no padding).
template <class T>
constexpr bool plain_data = std::is_trivially_copyable_v<T> || std::is_same_v<T, Vec<2>> ||
                            std::is_same_v<T, Vec<3>> || std::is_same_v<T, Mat<2>> || std::is_same_v<T, Tensor3>;
static_assert(sizeof(Vec<2>) == 2 * sizeof(double) && sizeof(Vec<3>) == 3 * sizeof(double) &&
              sizeof(Mat<2>) == 4 * sizeof(double) && sizeof(Tensor3) == 9 * sizeof(double));

class Writer {
 public:
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* b = reinterpret_cast<const char*>(&v);
    out_.append(b, sizeof(T));
  }
  void str(const std::string& s) {
    pod<std::uint64_t>(s.size());
    out_ += s;
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    static_assert(plain_data<T>);
    pod<std::uint64_t>(v.size());
    if (!v.empty()) out_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  std::string& bytes() { return out_; }

 private:
  std::string out_;
};

class Reader {
 public:
  Reader(const std::string& file, const char* data, std::size_t n) : file_(file), p_(data), end_(data + n) {}
  template <class T>
  T pod() {
    T v;
    need(sizeof(T));
    std::memcpy(&v, p_, sizeof(T));
    p_ += sizeof(T);
    return v;
  }
  std::string str() {
    const auto n = pod<std::uint64_t>();
    need(n);
    std::string s(p_, n);
    p_ += n;
    return s;
  }
  template <class T>
  void vec(std::vector<T>& v, std::size_t expected, const char* what) {
    static_assert(plain_data<T>);
    const auto n = pod<std::uint64_t>();
    if (n != expected)
      throw CheckpointError(file_, fmt::format("damaged: {} has {} entries, expected {}", what, n, expected));
    if (n > static_cast<std::uint64_t>(end_ - p_) / sizeof(T)) fail();
    v.resize(n);
    if (n) std::memcpy(static_cast<void*>(v.data()), p_, n * sizeof(T));
    p_ += n * sizeof(T);
  }
  bool at_end() const { return p_ == end_; }
  std::uint64_t left() const { return static_cast<std::uint64_t>(end_ - p_); }
  const std::string& file() const { return file_; }
  template <class T>
  T peek() {
    const char* at = p_;
    const T v = pod<T>();
    p_ = at;
    return v;
  }

 private:
  void need(std::uint64_t n) const {
    if (n > static_cast<std::uint64_t>(end_ - p_)) fail();
  }
  [[noreturn]] void fail() const { throw CheckpointError(file_, "damaged: the payload ends early"); }
  std::string file_;
  const char* p_;
  const char* end_;
};

// The file: magic, version, reserved, payload length, checksum, payload.
constexpr std::size_t frame_header = 32;  // put in front of the payload in its buffer: reserved, no copy
std::string framed(const char (&kind)[8], std::string payload) {
  std::string out(kind, sizeof kind);
  Writer h;
  h.pod(checkpoint_format_version);
  h.pod<std::uint32_t>(0);
  h.pod<std::uint64_t>(payload.size());
  h.pod<std::uint64_t>(fnv1a64(payload.data(), payload.size()));
  out += h.bytes();
  payload.insert(0, out);
  return payload;
}

std::string read_bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw CheckpointError(file.string(), std::string("cannot read: ") + std::strerror(errno));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The payload of a file of `kind`, its header checked.
std::string_view unframe(const std::string& name, const std::string& bytes, const char (&kind)[8]) {
  if (bytes.size() < header_size || std::memcmp(bytes.data(), kind, sizeof kind) != 0)
    throw CheckpointError(name, &kind[0] == &piece_magic[0] ? "not a gransph checkpoint piece (wrong magic)"
                                                    : "not a gransph checkpoint (wrong magic)");
  Reader hr(name, bytes.data() + sizeof kind, header_size - sizeof kind);
  const auto version = hr.pod<std::uint32_t>();
  hr.pod<std::uint32_t>();
  const auto length = hr.pod<std::uint64_t>();
  const auto checksum = hr.pod<std::uint64_t>();
  if (version != checkpoint_format_version)
    throw CheckpointError(name, fmt::format("checkpoint format version {}, this gransph reads version {}", version,
                                            checkpoint_format_version));
  if (length != bytes.size() - header_size)
    throw CheckpointError(name, fmt::format("damaged: {} payload bytes, the header says {} (truncated?)",
                                            bytes.size() - header_size, length));
  const char* payload = bytes.data() + header_size;
  if (fnv1a64(payload, length) != checksum) throw CheckpointError(name, "damaged: checksum mismatch");
  return {payload, length};
}

template <int Dim>
void write_bookkeeping(Writer& w, const Checkpoint<Dim>& ck) {
  w.pod(ck.case_hash);
  w.pod(ck.time);
  w.pod(ck.last_dt);
  w.pod<std::int64_t>(ck.steps);
  w.pod<std::int32_t>(ck.next_frame);
  w.pod<std::int32_t>(ck.frames);
  w.pod(ck.rest_since);
  w.pod(ck.wall_seconds);
  w.pod<std::int32_t>(ck.restarts);
  w.pod<std::uint8_t>(ck.finished ? 1 : 0);
  w.str(ck.stop_reason);
  w.pod<std::uint64_t>(ck.pvd_frames.size());
  for (const auto& [t, f] : ck.pvd_frames) w.pod(t), w.str(f);
  w.str(ck.diagnostics_csv), w.str(ck.shear_csv), w.str(ck.hazard_maps);
}

template <int Dim>
void read_bookkeeping(Reader& r, Checkpoint<Dim>& ck, std::uint64_t expected_case_hash) {
  const std::string& name = r.file();
  ck.case_hash = r.pod<std::uint64_t>();
  if (expected_case_hash != 0 && ck.case_hash != expected_case_hash)
    throw CheckpointError(name, fmt::format("written for a different case (case hash {:016x}, this case {:016x}): "
                                            "restart with the same case file and --set options",
                                            ck.case_hash, expected_case_hash));
  ck.time = r.pod<double>();
  ck.last_dt = r.pod<double>();
  ck.steps = static_cast<long>(r.pod<std::int64_t>());
  ck.next_frame = r.pod<std::int32_t>();
  ck.frames = r.pod<std::int32_t>();
  ck.rest_since = r.pod<double>();
  ck.wall_seconds = r.pod<double>();
  ck.restarts = r.pod<std::int32_t>();
  ck.finished = r.pod<std::uint8_t>() != 0;
  ck.stop_reason = r.str();
  const auto n_frames = r.pod<std::uint64_t>();
  if (n_frames > r.left()) throw CheckpointError(name, "damaged: frame count");
  for (std::uint64_t i = 0; i < n_frames; ++i) {
    const double t = r.pod<double>();
    ck.pvd_frames.emplace_back(t, r.str());
  }
  ck.diagnostics_csv = r.str(), ck.shear_csv = r.str(), ck.hazard_maps = r.str();
  if (ck.frames < 0 || ck.next_frame < 0 || static_cast<std::uint64_t>(ck.frames) != n_frames)
    throw CheckpointError(name, "damaged: frame bookkeeping");
}

template <int Dim>
void read_dimension(Reader& r, const std::string& name) {
  const auto dim = r.pod<std::int32_t>();
  if (dim != Dim) throw CheckpointError(name, fmt::format("written by a {}D run, this case is {}D", dim, Dim));
}

template <int Dim>
void write_particles(Writer& w, const Particles<Dim>& p) {
  w.pod<std::int32_t>(Dim);
  w.pod<std::uint64_t>(p.size());
  w.pod<std::uint64_t>(p.n_material);
  Particles<Dim>::for_each_field(p, [&](const auto& v, const Field&) { w.vec(v); });
}

template <int Dim>
std::size_t particles_bytes(const Particles<Dim>& p) {  // what write_particles writes
  std::size_t n = sizeof(std::int32_t) + 2 * sizeof(std::uint64_t);
  Particles<Dim>::for_each_field(p, [&](const auto& v, const Field&) { n += sizeof(std::uint64_t) + v.size() * sizeof(v[0]); });
  return n;
}

template <int Dim>
void read_particles(Reader& r, Particles<Dim>& p, const std::string& name) {
  read_dimension<Dim>(r, name);
  const auto n = r.pod<std::uint64_t>();
  const auto nm = r.pod<std::uint64_t>();
  if (nm > n || n > r.left()) throw CheckpointError(name, "damaged: particle counts");
  p.n_material = nm;
  Particles<Dim>::for_each_field(p, [&](auto& v, const Field& f) {
    r.vec(v, f.range == FieldRange::all ? n : f.range == FieldRange::material ? nm : n - nm, f.name);
  });
}

// One rank's piece of a checkpoint: its owned particles and their serial-order keys.
template <int Dim>
struct Piece {
  Particles<Dim> p;
  std::vector<std::uint64_t> keys;
};

// A piece as the manifest `manifest` lists it: the file's length and checksum must be the listed ones.
template <int Dim>
Piece<Dim> read_piece(const std::filesystem::path& file, std::uint64_t length, std::uint64_t checksum,
                      const std::string& manifest) {
  const std::string name = file.string();
  std::error_code ec;
  if (!std::filesystem::exists(file, ec))
    throw CheckpointError(name, "missing: the piece that the manifest " + manifest + " lists");
  const std::string bytes = read_bytes(file);
  if (bytes.size() != length || fnv1a64(bytes.data(), bytes.size()) != checksum)
    throw CheckpointError(name, "not the piece that the manifest " + manifest +
                                    " lists (its length or checksum differs: overwritten by a later checkpoint?)");
  const std::string_view payload = unframe(name, bytes, piece_magic);
  Reader r(name, payload.data(), payload.size());
  r.pod<std::uint64_t>();  // case hash and steps: those of the manifest (the checksum says so)
  r.pod<std::int64_t>();
  Piece<Dim> piece;
  const auto n_keys = r.peek<std::uint64_t>();
  r.vec(piece.keys, n_keys, "keys");
  read_particles(r, piece.p, name);
  if (piece.keys.size() != piece.p.size()) throw CheckpointError(name, "damaged: one key per particle expected");
  if (!r.at_end()) throw CheckpointError(name, "damaged: trailing bytes after the payload");
  return piece;
}

// The pieces' particles in the serial order: material first, each kind by key.
template <int Dim>
Particles<Dim> merge_pieces(std::vector<Piece<Dim>>& pieces, std::vector<std::uint64_t>* sorted_keys = nullptr) {
  Particles<Dim> q;
  std::vector<std::uint64_t> keys;
  for (const Piece<Dim>& piece : pieces) {
    q.n_material += piece.p.n_material;
    keys.insert(keys.end(), piece.keys.begin(), piece.keys.begin() + piece.p.n_material);
  }
  for (const Piece<Dim>& piece : pieces) keys.insert(keys.end(), piece.keys.begin() + piece.p.n_material, piece.keys.end());
  // Each field: the pieces' material entries, then their boundary entries (those a field's range holds).
  std::size_t k = 0;
  Particles<Dim>::for_each_field(q, [&](auto& v, const Field& f) {
    using Values = std::decay_t<decltype(v)>;
    for (int part = 0; part < 2; ++part) {
      if (!Particles<Dim>::holds(f.range, part == 0)) continue;
      for (Piece<Dim>& piece : pieces) {
        std::size_t j = 0;
        Particles<Dim>::for_each_field(piece.p, [&](auto& w, const Field&) {
          if constexpr (std::is_same_v<std::decay_t<decltype(w)>, Values>)
            if (j == k) {
              const auto mid = w.begin() + static_cast<std::ptrdiff_t>(piece.p.index(f.range, piece.p.n_material));
              if (part == 0) v.insert(v.end(), w.begin(), mid);
              else v.insert(v.end(), mid, w.end());
            }
          ++j;
        });
      }
    }
    ++k;
  });
  std::vector<std::uint32_t> order(q.size());
  std::iota(order.begin(), order.end(), 0u);
  auto by_key = [&](std::uint32_t a, std::uint32_t b) { return keys[a] < keys[b]; };
  std::sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(q.n_material), by_key);
  std::sort(order.begin() + static_cast<std::ptrdiff_t>(q.n_material), order.end(), by_key);
  std::vector<double> scratch;
  q.reorder(order, scratch);
  if (sorted_keys) {
    sorted_keys->resize(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) (*sorted_keys)[k] = keys[order[k]];
  }
  return q;
}

void hash_node(const toml::node& n, std::uint64_t& h) {
  const auto type = static_cast<std::uint8_t>(n.type());
  h = fnv1a64(&type, 1, h);
  if (auto* t = n.as_table()) {
    for (const auto& [k, v] : *t) {
      const std::string key(k.str());
      const std::uint64_t len = key.size();
      h = fnv1a64(&len, sizeof len, h);
      h = fnv1a64(key.data(), key.size(), h);
      hash_node(v, h);
    }
  } else if (auto* a = n.as_array()) {
    const std::uint64_t len = a->size();
    h = fnv1a64(&len, sizeof len, h);
    for (const auto& v : *a) hash_node(v, h);
  } else if (auto* d = n.as_floating_point()) {
    const double v = d->get();
    h = fnv1a64(&v, sizeof v, h);
  } else if (auto* i = n.as_integer()) {
    const std::int64_t v = i->get();
    h = fnv1a64(&v, sizeof v, h);
  } else if (auto* b = n.as_boolean()) {
    const std::uint8_t v = b->get() ? 1 : 0;
    h = fnv1a64(&v, 1, h);
  } else if (auto* s = n.as_string()) {
    const std::string& v = s->get();
    const std::uint64_t len = v.size();
    h = fnv1a64(&len, sizeof len, h);
    h = fnv1a64(v.data(), v.size(), h);
  }
}

}  // namespace

std::uint64_t fnv1a64(const void* data, std::size_t n, std::uint64_t seed) {
  const auto* b = static_cast<const unsigned char*>(data);
  std::uint64_t h = seed;
  for (std::size_t i = 0; i < n; ++i) {
    h ^= b[i];
    h *= 1099511628211ull;
  }
  return h;
}

std::uint64_t case_hash(const Case& c) {
  toml::table t = c.resolved;
  if (auto* sec = t["case"].as_table()) {
    sec->erase("end_time");
    sec->erase("checkpoint_interval");
  }
  // The time-step safety factors may change on a restart: the remedy a blow-up's message names.
  if (auto* sec = t["numerics"].as_table())
    for (const char* k : {"cfl", "cfl_viscous", "cfl_force"}) sec->erase(k);
  t.erase("parallel");  // the decomposition: the results do not depend on it (parallel/slabs.hpp)
  std::uint64_t h = fnv1a64("gransph-case", 12);
  hash_node(t, h);
  return h;
}

std::filesystem::path checkpoint_path(const std::filesystem::path& out_dir, int slot) {
  return out_dir / (slot == 0 ? "checkpoint_A.bin" : "checkpoint_B.bin");
}

std::filesystem::path checkpoint_piece_path(const std::filesystem::path& out_dir, int slot, int rank) {
  return out_dir / fmt::format("checkpoint_{}.{}.bin", slot == 0 ? 'A' : 'B', rank);
}

template <int Dim>
void write_checkpoint(const std::filesystem::path& file, const Checkpoint<Dim>& ck) {
  Writer w;
  write_bookkeeping(w, ck);
  write_particles(w, ck.particles);
  write_file_atomically(file, framed(magic, std::move(w.bytes())));
}

template <int Dim>
CheckpointPiece write_checkpoint_piece(const std::filesystem::path& file, const Particles<Dim>& owned,
                                       const std::vector<std::uint64_t>& keys, std::uint64_t case_hash, long steps) {
  Writer w;
  w.bytes().reserve(frame_header + 3 * sizeof(std::uint64_t) + keys.size() * sizeof(std::uint64_t) + particles_bytes(owned));
  w.pod(case_hash);
  w.pod<std::int64_t>(steps);
  w.vec(keys);
  write_particles(w, owned);
  const std::string bytes = framed(piece_magic, std::move(w.bytes()));
  write_file_atomically(file, bytes);
  return {file.filename().string(), bytes.size(), fnv1a64(bytes.data(), bytes.size())};
}

template <int Dim>
void write_checkpoint_manifest(const std::filesystem::path& file, const Checkpoint<Dim>& ck,
                               const std::vector<CheckpointPiece>& pieces) {
  Writer w;
  write_bookkeeping(w, ck);
  w.pod<std::int32_t>(Dim);
  w.pod<std::uint64_t>(pieces.size());
  for (const CheckpointPiece& piece : pieces) w.str(piece.file), w.pod(piece.length), w.pod(piece.checksum);
  write_file_atomically(file, framed(manifest_magic, std::move(w.bytes())));
}

template <int Dim>
CheckpointIndex<Dim> read_checkpoint_index(const std::filesystem::path& file, std::uint64_t expected_case_hash) {
  const std::string name = file.string();
  const std::string bytes = read_bytes(file);
  const bool manifest = bytes.size() >= sizeof magic && std::memcmp(bytes.data(), manifest_magic, sizeof magic) == 0;
  const std::string_view payload = unframe(name, bytes, manifest ? manifest_magic : magic);
  Reader r(name, payload.data(), payload.size());
  CheckpointIndex<Dim> index;
  read_bookkeeping(r, index.ck, expected_case_hash);
  if (manifest) {
    read_dimension<Dim>(r, name);
    const auto n_pieces = r.pod<std::uint64_t>();
    if (n_pieces == 0 || n_pieces > payload.size()) throw CheckpointError(name, "damaged: piece count");
    index.pieces.resize(n_pieces);
    for (CheckpointPiece& piece : index.pieces) {
      piece.file = r.str();
      piece.length = r.pod<std::uint64_t>();
      piece.checksum = r.pod<std::uint64_t>();
    }
  } else {
    read_particles(r, index.ck.particles, name);
  }
  if (!r.at_end()) throw CheckpointError(name, "damaged: trailing bytes after the payload");
  return index;
}

bool is_checkpoint_manifest(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  char head[sizeof manifest_magic] = {};
  in.read(head, sizeof head);
  return in && std::memcmp(head, manifest_magic, sizeof head) == 0;
}

template <int Dim>
std::string checkpoint_bookkeeping(const Checkpoint<Dim>& ck) {
  Writer w;
  write_bookkeeping(w, ck);
  return w.bytes();
}

template <int Dim>
Checkpoint<Dim> checkpoint_of_bookkeeping(const std::string& bytes) {
  Reader r("the checkpoint's bookkeeping sent by rank 0", bytes.data(), bytes.size());
  Checkpoint<Dim> ck;
  read_bookkeeping(r, ck, 0);
  return ck;
}

template <int Dim>
Particles<Dim> read_checkpoint_pieces(const std::filesystem::path& manifest, const std::vector<CheckpointPiece>& pieces,
                                      std::size_t first, std::size_t last, std::vector<std::uint64_t>& keys) {
  std::vector<Piece<Dim>> read;
  for (std::size_t j = first; j < last && j < pieces.size(); ++j)
    read.push_back(read_piece<Dim>(manifest.parent_path() / pieces[j].file, pieces[j].length, pieces[j].checksum,
                                   manifest.string()));
  return merge_pieces(read, &keys);
}

template <int Dim>
Checkpoint<Dim> read_checkpoint(const std::filesystem::path& file, std::uint64_t expected_case_hash) {
  CheckpointIndex<Dim> index = read_checkpoint_index<Dim>(file, expected_case_hash);
  if (!index.pieces.empty()) {
    std::vector<std::uint64_t> keys;
    index.ck.particles = read_checkpoint_pieces<Dim>(file, index.pieces, 0, index.pieces.size(), keys);
  }
  return std::move(index.ck);
}

template void write_checkpoint(const std::filesystem::path&, const Checkpoint<2>&);
template void write_checkpoint(const std::filesystem::path&, const Checkpoint<3>&);
template Checkpoint<2> read_checkpoint(const std::filesystem::path&, std::uint64_t);
template Checkpoint<3> read_checkpoint(const std::filesystem::path&, std::uint64_t);
template std::string checkpoint_bookkeeping(const Checkpoint<2>&);
template std::string checkpoint_bookkeeping(const Checkpoint<3>&);
template Checkpoint<2> checkpoint_of_bookkeeping(const std::string&);
template Checkpoint<3> checkpoint_of_bookkeeping(const std::string&);
template CheckpointIndex<2> read_checkpoint_index(const std::filesystem::path&, std::uint64_t);
template CheckpointIndex<3> read_checkpoint_index(const std::filesystem::path&, std::uint64_t);
template Particles<2> read_checkpoint_pieces(const std::filesystem::path&, const std::vector<CheckpointPiece>&,
                                             std::size_t, std::size_t, std::vector<std::uint64_t>&);
template Particles<3> read_checkpoint_pieces(const std::filesystem::path&, const std::vector<CheckpointPiece>&,
                                             std::size_t, std::size_t, std::vector<std::uint64_t>&);
template CheckpointPiece write_checkpoint_piece(const std::filesystem::path&, const Particles<2>&,
                                                const std::vector<std::uint64_t>&, std::uint64_t, long);
template CheckpointPiece write_checkpoint_piece(const std::filesystem::path&, const Particles<3>&,
                                                const std::vector<std::uint64_t>&, std::uint64_t, long);
template void write_checkpoint_manifest(const std::filesystem::path&, const Checkpoint<2>&,
                                        const std::vector<CheckpointPiece>&);
template void write_checkpoint_manifest(const std::filesystem::path&, const Checkpoint<3>&,
                                        const std::vector<CheckpointPiece>&);
}  // namespace gransph
