// Temporary .pgmap format used until libs/messaging exists (see map_io.hpp):
// "PGMAPTMP" | u32 version | i32 nx ny nz orientations | f64 cell_size origin[3] |
// strings robot urdf_hash config_hash fingerprint (u32 length + bytes) | i64 utime | i32 shard_k shard_n |
// u8 push[cells*72] | u8 grasp[cells*72] | u8 done[cells] | u64 FNV-1a of all bytes before.
#include "map_io.hpp"

#if !PUSHGRASP_HAVE_MESSAGING

#include "pushgrasp/core/util.hpp"
#include "pushgrasp/reachability/builder.hpp"

#include <cstring>
#include <stdexcept>
#include <string>

namespace pushgrasp::reach_app {
namespace {

constexpr char kMagic[8] = {'P', 'G', 'M', 'A', 'P', 'T', 'M', 'P'};
constexpr std::uint32_t kVersion = 2;

std::uint64_t fnv1a(const char* data, std::size_t n) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (std::size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 0x100000001b3ull;
  }
  return h;
}

template <class T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}
void putString(std::string& out, const std::string& s) {
  put(out, static_cast<std::uint32_t>(s.size()));
  out += s;
}

struct Reader {
  const std::string& bytes;
  std::size_t pos;
  std::size_t end;
  std::string file;
  void need(std::size_t n) const {
    if (n > end - pos) throw std::invalid_argument(file + ": truncated reach map file");
  }
  template <class T>
  T get() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, bytes.data() + pos, sizeof(T));
    pos += sizeof(T);
    return v;
  }
  std::string getString() {
    const auto n = get<std::uint32_t>();
    if (n > 4096) throw std::invalid_argument(file + ": corrupt reach map file (string length " + std::to_string(n) + ")");
    need(n);
    std::string s = bytes.substr(pos, n);
    pos += n;
    return s;
  }
  void getBytes(std::vector<std::uint8_t>& v, std::size_t n) {
    need(n);
    v.assign(bytes.begin() + static_cast<std::ptrdiff_t>(pos), bytes.begin() + static_cast<std::ptrdiff_t>(pos + n));
    pos += n;
  }
};

}  // namespace

void saveReachMap(const std::filesystem::path& file, const reachability::ReachMap& m) {
  reachability::validateMap(m, file.string());
  std::string out(kMagic, sizeof(kMagic));
  put(out, kVersion);
  put(out, static_cast<std::int32_t>(m.nx));
  put(out, static_cast<std::int32_t>(m.ny));
  put(out, static_cast<std::int32_t>(m.nz));
  put(out, static_cast<std::int32_t>(m.orientations));
  put(out, m.cell_size_m);
  for (int i = 0; i < 3; ++i) put(out, m.origin_W[i]);
  putString(out, m.provenance.robot);
  putString(out, m.provenance.urdf_hash);
  putString(out, m.provenance.config_hash);
  putString(out, m.provenance.fingerprint);
  put(out, static_cast<std::int64_t>(m.provenance.created_utime));
  put(out, static_cast<std::int32_t>(m.provenance.shard_k));
  put(out, static_cast<std::int32_t>(m.provenance.shard_n));
  out.append(reinterpret_cast<const char*>(m.push.data()), m.push.size());
  out.append(reinterpret_cast<const char*>(m.grasp.data()), m.grasp.size());
  out.append(reinterpret_cast<const char*>(m.done.data()), m.done.size());
  put(out, fnv1a(out.data(), out.size()));
  core::writeFileAtomic(file, out);
}

reachability::ReachMap loadReachMap(const std::filesystem::path& file) {
  const std::string bytes = core::readFile(file);
  const std::string name = file.string();
  if (bytes.size() < sizeof(kMagic) + 8 || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0)
    throw std::invalid_argument(name + ": not a reach map file (bad magic)");
  Reader r{bytes, sizeof(kMagic), bytes.size() - 8, name};
  const auto version = r.get<std::uint32_t>();
  if (version != kVersion) throw std::invalid_argument(name + ": unsupported reach map version " + std::to_string(version));
  reachability::ReachMap m;
  m.nx = r.get<std::int32_t>();
  m.ny = r.get<std::int32_t>();
  m.nz = r.get<std::int32_t>();
  m.orientations = r.get<std::int32_t>();
  if (m.nx <= 0 || m.ny <= 0 || m.nz <= 0 || m.nx > 10000 || m.ny > 10000 || m.nz > 10000 || m.orientations != 72)
    throw std::invalid_argument(name + ": corrupt reach map file (grid header)");
  m.cell_size_m = r.get<double>();
  for (int i = 0; i < 3; ++i) m.origin_W[i] = r.get<double>();
  m.provenance.robot = r.getString();
  m.provenance.urdf_hash = r.getString();
  m.provenance.config_hash = r.getString();
  m.provenance.fingerprint = r.getString();
  m.provenance.created_utime = r.get<std::int64_t>();
  m.provenance.shard_k = r.get<std::int32_t>();
  m.provenance.shard_n = r.get<std::int32_t>();
  const std::size_t n = static_cast<std::size_t>(m.cells()) * static_cast<std::size_t>(m.orientations);
  r.getBytes(m.push, n);
  r.getBytes(m.grasp, n);
  r.getBytes(m.done, static_cast<std::size_t>(m.cells()));
  if (r.pos != r.end) throw std::invalid_argument(name + ": corrupt reach map file (trailing bytes)");
  std::uint64_t sum;
  std::memcpy(&sum, bytes.data() + bytes.size() - 8, 8);
  if (sum != fnv1a(bytes.data(), bytes.size() - 8)) throw std::invalid_argument(name + ": corrupt reach map file (checksum mismatch)");
  reachability::validateMap(m, name);
  return m;
}

}  // namespace pushgrasp::reach_app

#endif
