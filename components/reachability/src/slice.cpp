#include <afford/reachability/slice.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <stb/stb_image_write.h>

#include <afford/core/files.hpp>

namespace afford::reachability {
void quality_color(double q, uint8_t* px) {
  const double r = std::clamp(1.5 - std::abs(4 * q - 3), 0.0, 1.0);
  const double g = std::clamp(1.5 - std::abs(4 * q - 2), 0.0, 1.0);
  const double b = std::clamp(1.5 - std::abs(4 * q - 1), 0.0, 1.0);
  px[0] = static_cast<uint8_t>(255 * r);
  px[1] = static_cast<uint8_t>(255 * g);
  px[2] = static_cast<uint8_t>(255 * b);
}

namespace {

constexpr uint8_t kUnreached = 230;  // light grey

}  // namespace

SliceImage render_slice(const ReachabilityMap& map, char normal, double value,
                        const OrientationSet* set, int scale) {
  const int k = normal == 'x' ? 0 : normal == 'y' ? 1 : normal == 'z' ? 2 : -1;
  if (k < 0) throw std::invalid_argument("slice: the normal must be x, y or z");
  if (scale < 1 || scale > 64)
    throw std::invalid_argument("slice: scale must be in 1..64 pixels per cell");
  const Grid& g = map.grid();
  const auto& s = g.spec();
  if (!(value >= s.min_m[k] && value < s.max_m[k])) {
    throw std::invalid_argument(fmt::format("slice: {} = {} m is outside the map [{}, {})", normal,
                                            value, s.min_m[k], s.max_m[k]));
  }
  // Image axes: u to the right, v up (rows from the top), over the two other axes.
  const int u = k == 0 ? 1 : 0, v = k == 2 ? 1 : 2;
  const auto dims = g.position_dims();
  SliceImage img;
  img.cells_u = dims[static_cast<std::size_t>(u)];
  img.cells_v = dims[static_cast<std::size_t>(v)];
  img.width = img.cells_u * scale;
  img.height = img.cells_v * scale;
  img.rgb.assign(static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height) * 3, 0);
  img.quality.assign(static_cast<std::size_t>(img.cells_u) * static_cast<std::size_t>(img.cells_v),
                     0.0);
  const int n_orient = g.orientation_cells();
  for (int row = 0; row < img.cells_v; ++row) {
    const int iv = img.cells_v - 1 - row;
    for (int iu = 0; iu < img.cells_u; ++iu) {
      Eigen::Vector3d p;
      p[k] = value;
      p[u] = s.min_m[u] + (iu + 0.5) * s.cell_m;
      p[v] = s.min_m[v] + (iv + 0.5) * s.cell_m;
      double q = 0;
      if (set) {
        q = best_quality(map, p, *set);
      } else {
        const int64_t pi = g.position_index(p);
        const uint8_t* c =
            map.cells().data() + static_cast<std::size_t>(pi) * static_cast<std::size_t>(n_orient);
        q = ReachabilityMap::dequantize(*std::max_element(c, c + n_orient));
      }
      img.quality[static_cast<std::size_t>(row) * static_cast<std::size_t>(img.cells_u) +
                  static_cast<std::size_t>(iu)] = q;
      uint8_t px[3] = {kUnreached, kUnreached, kUnreached};
      if (q > 0) quality_color(q, px);
      for (int y = 0; y < scale; ++y) {
        for (int x = 0; x < scale; ++x) {
          const std::size_t o =
              (static_cast<std::size_t>(row * scale + y) * static_cast<std::size_t>(img.width) +
               static_cast<std::size_t>(iu * scale + x)) *
              3;
          std::copy(px, px + 3, img.rgb.begin() + static_cast<std::ptrdiff_t>(o));
        }
      }
    }
  }
  return img;
}

void normalize(SliceImage& img) {
  const double top =
      img.quality.empty() ? 0.0 : *std::max_element(img.quality.begin(), img.quality.end());
  if (!(top > 0)) return;
  const int scale = img.cells_u > 0 ? img.width / img.cells_u : 1;
  for (int row = 0; row < img.cells_v; ++row) {
    for (int iu = 0; iu < img.cells_u; ++iu) {
      double& q = img.quality[static_cast<std::size_t>(row * img.cells_u + iu)];
      if (!(q > 0)) continue;
      q /= top;
      uint8_t px[3];
      quality_color(q, px);
      for (int y = 0; y < scale; ++y)
        for (int x = 0; x < scale; ++x)
          std::copy(px, px + 3,
                    img.rgb.begin() + static_cast<std::ptrdiff_t>(
                                          ((row * scale + y) * img.width + iu * scale + x) * 3));
    }
  }
}

void write_png(const std::string& path, const SliceImage& img) {
  // Encoded in memory, then written with every write checked (stb's own file writer ignores a
  // failed fclose: "-o /dev/full" said "wrote"), never over a device, FIFO or link.
  std::string png;
  const auto append = [](void* out, void* data, int size) {
    static_cast<std::string*>(out)->append(static_cast<const char*>(data),
                                           static_cast<size_t>(size));
  };
  if (stbi_write_png_to_func(append, &png, img.width, img.height, 3, img.rgb.data(),
                             img.width * 3) == 0)
    throw std::runtime_error(fmt::format("cannot encode PNG '{}'", path));
  files::write_atomically(path, png);  // files::FileError naming path
}

}  // namespace afford::reachability
