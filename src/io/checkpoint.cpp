#include "io/checkpoint.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <type_traits>

#include <fmt/format.h>

#include "core/error.hpp"
#include "io/atomic_file.hpp"

namespace gransph {

namespace {

constexpr char magic[8] = {'G', 'R', 'S', 'P', 'H', 'C', 'K', 'P'};
constexpr std::size_t header_size = 8 + 4 + 4 + 8 + 8;

// Arrays stored as raw bytes: scalars and Eigen's fixed-size matrices (plain doubles, no padding).
template <class T>
constexpr bool plain_data = std::is_trivially_copyable_v<T> || std::is_same_v<T, Vec<2>> ||
                            std::is_same_v<T, Vec<3>> || std::is_same_v<T, Tensor3>;
static_assert(sizeof(Vec<2>) == 2 * sizeof(double) && sizeof(Vec<3>) == 3 * sizeof(double) &&
              sizeof(Tensor3) == 9 * sizeof(double));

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

 private:
  void need(std::uint64_t n) const {
    if (n > static_cast<std::uint64_t>(end_ - p_)) fail();
  }
  [[noreturn]] void fail() const { throw CheckpointError(file_, "damaged: the payload ends early"); }
  std::string file_;
  const char* p_;
  const char* end_;
};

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
  std::uint64_t h = fnv1a64("gransph-case", 12);
  hash_node(t, h);
  return h;
}

std::filesystem::path checkpoint_path(const std::filesystem::path& out_dir, int slot) {
  return out_dir / (slot == 0 ? "checkpoint_A.bin" : "checkpoint_B.bin");
}

template <int Dim>
void write_checkpoint(const std::filesystem::path& file, const Checkpoint<Dim>& ck) {
  Writer w;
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
  w.str(ck.diagnostics_csv);
  w.str(ck.shear_csv);
  const Particles<Dim>& p = ck.particles;
  w.pod<std::int32_t>(Dim);
  w.pod<std::uint64_t>(p.size());
  w.pod<std::uint64_t>(p.n_material);
  Particles<Dim>::for_each_field(p, [&](const auto& v, const Field&) { w.vec(v); });

  const std::string& payload = w.bytes();
  std::string out(magic, sizeof magic);
  Writer h;
  h.pod(checkpoint_format_version);
  h.pod<std::uint32_t>(0);
  h.pod<std::uint64_t>(payload.size());
  h.pod<std::uint64_t>(fnv1a64(payload.data(), payload.size()));
  out += h.bytes();
  out += payload;
  write_file_atomically(file, out);
}

template <int Dim>
Checkpoint<Dim> read_checkpoint(const std::filesystem::path& file, std::uint64_t expected_case_hash) {
  const std::string name = file.string();
  std::ifstream in(file, std::ios::binary);
  if (!in) throw CheckpointError(name, std::string("cannot read: ") + std::strerror(errno));
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string bytes = ss.str();
  if (bytes.size() < header_size || std::memcmp(bytes.data(), magic, sizeof magic) != 0)
    throw CheckpointError(name, "not a gransph checkpoint (wrong magic)");
  Reader hr(name, bytes.data() + sizeof magic, header_size - sizeof magic);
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

  Reader r(name, payload, length);
  Checkpoint<Dim> ck;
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
  if (n_frames > length) throw CheckpointError(name, "damaged: frame count");
  for (std::uint64_t i = 0; i < n_frames; ++i) {
    const double t = r.pod<double>();
    ck.pvd_frames.emplace_back(t, r.str());
  }
  ck.diagnostics_csv = r.str();
  ck.shear_csv = r.str();
  Particles<Dim>& p = ck.particles;
  const auto dim = r.pod<std::int32_t>();
  if (dim != Dim) throw CheckpointError(name, fmt::format("written by a {}D run, this case is {}D", dim, Dim));
  const auto n = r.pod<std::uint64_t>();
  const auto nm = r.pod<std::uint64_t>();
  if (nm > n || n > length) throw CheckpointError(name, "damaged: particle counts");
  p.n_material = nm;
  Particles<Dim>::for_each_field(p, [&](auto& v, const Field& f) {
    r.vec(v, f.range == FieldRange::all ? n : nm, f.name);
  });
  if (!r.at_end()) throw CheckpointError(name, "damaged: trailing bytes after the payload");
  if (ck.frames < 0 || ck.next_frame < 0 || static_cast<std::uint64_t>(ck.frames) != n_frames)
    throw CheckpointError(name, "damaged: frame bookkeeping");
  return ck;
}

template void write_checkpoint(const std::filesystem::path&, const Checkpoint<2>&);
template void write_checkpoint(const std::filesystem::path&, const Checkpoint<3>&);
template Checkpoint<2> read_checkpoint(const std::filesystem::path&, std::uint64_t);
template Checkpoint<3> read_checkpoint(const std::filesystem::path&, std::uint64_t);

}  // namespace gransph
