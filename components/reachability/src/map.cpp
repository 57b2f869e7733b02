#include <afford/reachability/map.hpp>

#include <afford/core/files.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <zstd.h>

namespace afford::reachability {
namespace {

constexpr char kMagic[8] = {'A', 'F', 'F', 'R', 'M', 'A', 'P', '\0'};
// 2: the header ends with the sample ranges. Version 1 files are read as one range from
// sample_offset.
constexpr uint32_t kVersion = 2;
constexpr uint32_t kMaxRanges = 1u << 20;  // a guard against a corrupted count
// Map files above this are refused: the largest grid (4 Gi cells) compresses far below it.
constexpr uintmax_t kMaxMapFileBytes = 8ull << 30;
constexpr int kZstdLevel = 3;  // zstd's default: ~0.3 s for 100 MB of mostly-zero cells

uint64_t fnv1a(const uint8_t* p, std::size_t n, uint64_t h = 1469598103934665603ull) {
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

class Writer {
 public:
  void u8(uint8_t v) { buf.push_back(v); }
  void u32(uint32_t v) { raw(&v, 4); }
  void u64(uint64_t v) { raw(&v, 8); }
  void f64(double v) { raw(&v, 8); }
  void str(const std::string& s) {
    u32(static_cast<uint32_t>(s.size()));
    raw(s.data(), s.size());
  }
  void raw(const void* p, std::size_t n) {
    const auto* b = static_cast<const uint8_t*>(p);
    buf.insert(buf.end(), b, b + n);
  }
  std::vector<uint8_t> buf;
};

class Reader {
 public:
  Reader(const uint8_t* p, std::size_t n, std::string file)
      : p_(p), n_(n), file_(std::move(file)) {}
  uint8_t u8() { return take<uint8_t>(); }
  uint32_t u32() { return take<uint32_t>(); }
  uint64_t u64() { return take<uint64_t>(); }
  double f64() { return take<double>(); }
  std::string str() {
    const uint32_t len = u32();
    if (len > n_ - pos_ || len > 4096)
      throw MapError(fmt::format("{}: corrupted header (a string of {} bytes)", file_, len));
    std::string s(reinterpret_cast<const char*>(p_ + pos_), len);
    pos_ += len;
    return s;
  }
  std::size_t pos() const { return pos_; }

 private:
  template <class T>
  T take() {
    if (sizeof(T) > n_ - pos_) throw MapError(fmt::format("{}: truncated header", file_));
    T v;
    std::memcpy(&v, p_ + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  const uint8_t* p_;
  std::size_t n_, pos_ = 0;
  std::string file_;
};

void write_header(Writer& w, const MapHeader& h) {
  w.str(h.robot_name);
  w.u64(h.urdf_hash);
  w.str(h.end_effector);
  w.str(h.frame);
  w.f64(h.stance_width_m);
  w.u8(static_cast<uint8_t>(h.kind));
  for (int i = 0; i < 3; ++i) w.f64(h.grid.min_m[i]);
  for (int i = 0; i < 3; ++i) w.f64(h.grid.max_m[i]);
  w.f64(h.grid.cell_m);
  w.u32(static_cast<uint32_t>(h.grid.dir_per_face));
  w.u32(static_cast<uint32_t>(h.grid.twist_bins));
  w.u64(h.seed);
  w.u64(h.samples);
  w.u64(h.sample_offset);
  w.str(h.note);
  w.u32(static_cast<uint32_t>(h.ranges.size()));
  for (const auto& r : h.ranges) {
    w.u64(r.first);
    w.u64(r.end);
  }
}

std::vector<SampleRange> read_ranges(Reader& r, uint32_t version, const MapHeader& h,
                                     const std::string& file) {
  if (version < 2) {
    if (h.seed == 0 || h.samples == 0) return {};
    return {{h.sample_offset, h.sample_offset + h.samples}};
  }
  const uint32_t n = r.u32();
  if (n > kMaxRanges) throw MapError(fmt::format("{}: corrupted header ({} ranges)", file, n));
  std::vector<SampleRange> out(n);
  for (auto& x : out) {
    x.first = r.u64();
    x.end = r.u64();
    if (x.end <= x.first || (&x != &out.front() && x.first <= (&x - 1)->end))
      throw MapError(fmt::format("{}: corrupted header (sample ranges out of order)", file));
  }
  return out;
}

MapHeader read_header(Reader& r, uint32_t version, const std::string& file) {
  MapHeader h;
  h.robot_name = r.str();
  h.urdf_hash = r.u64();
  h.end_effector = r.str();
  h.frame = r.str();
  h.stance_width_m = r.f64();
  const uint8_t kind = r.u8();
  if (kind > static_cast<uint8_t>(QualityKind::fused_min)) {
    throw MapError(fmt::format("{}: unknown quality kind {}", file, kind));
  }
  h.kind = static_cast<QualityKind>(kind);
  for (int i = 0; i < 3; ++i) h.grid.min_m[i] = r.f64();
  for (int i = 0; i < 3; ++i) h.grid.max_m[i] = r.f64();
  h.grid.cell_m = r.f64();
  h.grid.dir_per_face = static_cast<int>(r.u32());
  h.grid.twist_bins = static_cast<int>(r.u32());
  h.seed = r.u64();
  h.samples = r.u64();
  h.sample_offset = r.u64();
  h.note = r.str();
  h.ranges = read_ranges(r, version, h, file);
  try {
    h.grid.validate();
  } catch (const std::invalid_argument& e) {
    throw MapError(fmt::format("{}: corrupted header: {}", file, e.what()));
  }
  return h;
}

}  // namespace

const char* to_string(QualityKind k) {
  switch (k) {
    case QualityKind::stability:
      return "stability";
    case QualityKind::manipulability:
      return "manipulability";
    case QualityKind::fused_product:
      return "fused-product";
    case QualityKind::fused_weighted:
      return "fused-weighted";
    default:
      return "fused-min";
  }
}

QualityKind quality_kind_from_string(const std::string& s) {
  for (auto k : {QualityKind::stability, QualityKind::manipulability, QualityKind::fused_product,
                 QualityKind::fused_weighted, QualityKind::fused_min}) {
    if (s == to_string(k)) return k;
  }
  throw std::invalid_argument(
      fmt::format("unknown quality kind '{}' (stability, manipulability)", s));
}

ReachabilityMap::ReachabilityMap(MapHeader header)
    : header_(std::move(header)), grid_(header_.grid) {
  header_.grid.validate();
  cells_.assign(grid_.size(), 0);
}

uint8_t ReachabilityMap::quantize(double q) {
  if (!(q > 0)) return 0;
  return static_cast<uint8_t>(std::clamp(std::ceil(q * 255.0), 1.0, 255.0));
}

void ReachabilityMap::raise(uint64_t index, uint8_t q) {
  std::atomic_ref<uint8_t> cell(cells_[static_cast<std::size_t>(index)]);
  uint8_t cur = cell.load(std::memory_order_relaxed);
  while (q > cur && !cell.compare_exchange_weak(cur, q, std::memory_order_relaxed)) {
  }
}

uint64_t ReachabilityMap::filled() const {
  return static_cast<uint64_t>(
      cells_.size() - static_cast<std::size_t>(std::count(cells_.begin(), cells_.end(), 0)));
}

std::vector<uint64_t> ReachabilityMap::histogram(int bins) const {
  std::vector<uint64_t> h(static_cast<std::size_t>(bins), 0);
  for (uint8_t v : cells_) {
    if (v == 0) continue;
    h[std::min<std::size_t>(static_cast<std::size_t>((v - 1) * bins / 255),
                            static_cast<std::size_t>(bins - 1))]++;
  }
  return h;
}

void ReachabilityMap::check_compatible(const ReachabilityMap& o, const std::string& what) const {
  const auto& a = header_;
  const auto& b = o.header_;
  if (a.robot_name != b.robot_name || a.urdf_hash != b.urdf_hash) {
    throw MapError(
        fmt::format("{}: maps of different robots ({} and {})", what, a.robot_name, b.robot_name));
  }
  if (a.end_effector != b.end_effector) {
    throw MapError(fmt::format("{}: maps of different end effectors ({} and {})", what,
                               a.end_effector, b.end_effector));
  }
  if (!(a.grid == b.grid) || a.frame != b.frame || a.stance_width_m != b.stance_width_m) {
    throw MapError(fmt::format("{}: maps on different grids or stances", what));
  }
}

void ReachabilityMap::merge(const ReachabilityMap& o) {
  check_compatible(o, "merge");
  if (header_.kind != o.header_.kind) {
    throw MapError(fmt::format("merge: maps of different quality kinds ({} and {})",
                               to_string(header_.kind), to_string(o.header_.kind)));
  }
  if (header_.seed == o.header_.seed && header_.seed != 0) {
    try {
      header_.ranges = join_ranges(header_.ranges, o.header_.ranges);  // before any cell changes
    } catch (const MapError& e) {
      throw MapError(
          fmt::format("merge: both maps hold samples of seed {}: {}", header_.seed, e.what()));
    }
    header_.sample_offset = header_.ranges.empty() ? 0 : header_.ranges.front().first;
  } else {
    header_.seed = 0;  // a mix of seeds: no single seed and no range describes it
    header_.sample_offset = 0;
    header_.ranges.clear();
  }
  for (std::size_t i = 0; i < cells_.size(); ++i) cells_[i] = std::max(cells_[i], o.cells_[i]);
  header_.samples += o.header_.samples;
}

std::vector<SampleRange> join_ranges(const std::vector<SampleRange>& a,
                                     const std::vector<SampleRange>& b) {
  std::vector<SampleRange> all = a;
  all.insert(all.end(), b.begin(), b.end());
  std::sort(all.begin(), all.end(),
            [](const SampleRange& x, const SampleRange& y) { return x.first < y.first; });
  std::vector<SampleRange> out;
  for (const auto& r : all) {
    if (!out.empty() && r.first < out.back().end) {
      throw MapError(
          fmt::format("samples [{}, {}) and [{}, {}) overlap (generate the parts with "
                      "--part K/N or another seed)",
                      out.back().first, out.back().end, r.first, r.end));
    }
    if (!out.empty() && r.first == out.back().end)
      out.back().end = r.end;  // adjacent: one range
    else
      out.push_back(r);
  }
  return out;
}

void ReachabilityMap::save(const std::string& path) const {
  Writer w;
  w.raw(kMagic, 8);
  w.u32(kVersion);
  Writer h;
  write_header(h, header_);
  w.u32(static_cast<uint32_t>(h.buf.size()));
  w.raw(h.buf.data(), h.buf.size());
  std::vector<uint8_t> z(ZSTD_compressBound(cells_.size()));
  const std::size_t zn =
      ZSTD_compress(z.data(), z.size(), cells_.data(), cells_.size(), kZstdLevel);
  if (ZSTD_isError(zn))
    throw MapError(fmt::format("{}: compression failed: {}", path, ZSTD_getErrorName(zn)));
  w.u64(cells_.size());
  w.u64(zn);
  w.raw(z.data(), zn);
  w.u64(fnv1a(w.buf.data(), w.buf.size()));
  // A reader never sees half a file; a device or link at path is never replaced.
  files::write_atomically(
      path, std::string_view(reinterpret_cast<const char*>(w.buf.data()), w.buf.size()));
}

ReachabilityMap ReachabilityMap::load(const std::string& path) {
  uintmax_t size = 0;
  try {  // a regular file: a device (/dev/zero) would be read without end
    size = files::check_input(path, kMaxMapFileBytes, "map file");
  } catch (const files::FileError& e) {
    throw MapError(e.what());
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MapError(fmt::format("cannot read map file '{}'", path));
  std::vector<uint8_t> buf(size);
  in.read(reinterpret_cast<char*>(buf.data()), static_cast<std::streamsize>(size));
  if (static_cast<uintmax_t>(in.gcount()) != size)
    throw MapError(fmt::format("{}: read {} of its {} bytes", path, in.gcount(), size));
  return from_bytes(buf, path);
}

uint64_t ReachabilityMap::checksum(const uint8_t* data, std::size_t bytes) {
  return fnv1a(data, bytes);
}

ReachabilityMap ReachabilityMap::from_bytes(const std::vector<uint8_t>& buf,
                                            const std::string& path) {
  if (buf.size() < 8 + 4 + 4 + 8 || std::memcmp(buf.data(), kMagic, 8) != 0) {
    throw MapError(fmt::format("{}: not an afford reachability map (bad magic)", path));
  }
  Reader r(buf.data(), buf.size(), path);
  for (int i = 0; i < 8; ++i) r.u8();
  const uint32_t version = r.u32();
  if (version < 1 || version > kVersion) {
    throw MapError(fmt::format("{}: map format version {}, this build reads versions 1 to {}", path,
                               version, kVersion));
  }
  const uint32_t hlen = r.u32();
  if (hlen > buf.size() - r.pos()) throw MapError(fmt::format("{}: truncated file (header)", path));
  Reader hr(buf.data() + r.pos(), hlen, path);
  MapHeader header = read_header(hr, version, path);
  for (uint32_t i = 0; i < hlen; ++i) r.u8();
  const uint64_t raw = r.u64();
  const uint64_t zn = r.u64();
  if (zn > buf.size() || zn + 8 != buf.size() - r.pos()) {
    throw MapError(fmt::format(
        "{}: truncated or extended file ({} bytes of payload and 8 of checksum expected, {} "
        "present)",
        path, zn, buf.size() - r.pos()));
  }
  const std::size_t payload = r.pos();
  uint64_t stored;
  std::memcpy(&stored, buf.data() + payload + zn, 8);
  if (stored != fnv1a(buf.data(), payload + zn))
    throw MapError(fmt::format("{}: checksum mismatch: the file is corrupted", path));
  const std::size_t cells = Grid(header.grid).size();  // before allocating them
  if (raw != cells)
    throw MapError(fmt::format("{}: payload of {} cells for a grid of {}", path, raw, cells));
  ReachabilityMap m(std::move(header));
  const std::size_t got =
      ZSTD_decompress(m.cells_.data(), m.cells_.size(), buf.data() + payload, zn);
  if (ZSTD_isError(got) || got != raw) throw MapError(fmt::format("{}: corrupted payload", path));
  return m;
}

namespace {

ReachabilityMap fused(const std::vector<const ReachabilityMap*>& maps, QualityKind kind,
                      const std::string& what) {
  if (maps.empty()) throw MapError(what + ": no maps given");
  for (std::size_t i = 1; i < maps.size(); ++i) maps[0]->check_compatible(*maps[i], what);
  MapHeader h = maps[0]->header();
  h.kind = kind;
  h.note = what + " of";
  for (const auto* m : maps) h.note += std::string(" ") + to_string(m->header().kind);
  return ReachabilityMap(h);
}

}  // namespace

ReachabilityMap fuse_product(const std::vector<const ReachabilityMap*>& maps) {
  ReachabilityMap out = fused(maps, QualityKind::fused_product, "product");
  for (std::size_t i = 0; i < out.cells().size(); ++i) {
    double q = 1;
    for (const auto* m : maps) q *= ReachabilityMap::dequantize(m->cells()[i]);
    out.cells()[i] = ReachabilityMap::quantize(q);
  }
  return out;
}

ReachabilityMap fuse_weighted(const std::vector<const ReachabilityMap*>& maps,
                              const std::vector<double>& w) {
  if (w.size() != maps.size()) throw MapError("weighted fusion: one weight per map is needed");
  double sum = 0;
  for (double x : w) {
    if (!(x >= 0) || !std::isfinite(x))
      throw MapError("weighted fusion: weights must be finite and >= 0");
    sum += x;
  }
  if (sum <= 0) throw MapError("weighted fusion: the weights sum to 0");
  ReachabilityMap out = fused(maps, QualityKind::fused_weighted, "weighted sum");
  for (std::size_t i = 0; i < out.cells().size(); ++i) {
    double q = 0;
    bool all = true;
    for (std::size_t k = 0; k < maps.size(); ++k) {
      const uint8_t v = maps[k]->cells()[i];
      all = all && v > 0;
      q += w[k] / sum * ReachabilityMap::dequantize(v);
    }
    // A pose unreached in any map is unreached: a weighted sum must not make it reachable.
    out.cells()[i] = all ? ReachabilityMap::quantize(q) : 0;
  }
  return out;
}

ReachabilityMap fuse_min(const std::vector<const ReachabilityMap*>& maps) {
  ReachabilityMap out = fused(maps, QualityKind::fused_min, "minimum");
  for (std::size_t i = 0; i < out.cells().size(); ++i) {
    uint8_t v = 255;
    for (const auto* m : maps) v = std::min(v, m->cells()[i]);
    out.cells()[i] = v;
  }
  return out;
}

}  // namespace afford::reachability
