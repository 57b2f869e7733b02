#include <afford/reachability/slice.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <stb/stb_easy_font.h>
#include <stb/stb_image_write.h>

#include <afford/core/files.hpp>
#include <afford/robot/stability.hpp>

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

namespace {

// Margins of the framed figure (px): the title above, tick labels left and below, the colour bar
// and its labels on the right.
constexpr int kTop = 52, kBottom = 46, kLeft = 64, kRight = 96;
constexpr int kFontScale = 2;  // stb_easy_font's glyphs are ~7 px high: 14 px
constexpr int kBarWidth = 18;

struct Canvas {
  int width, height;
  std::vector<uint8_t> rgb;
  void fill(int x0, int y0, int x1, int y1, const uint8_t* c) {
    for (int y = std::max(0, y0); y < std::min(height, y1); ++y)
      for (int x = std::max(0, x0); x < std::min(width, x1); ++x)
        std::copy(c, c + 3, rgb.begin() + (static_cast<std::ptrdiff_t>(y) * width + x) * 3);
  }
  // Text at (x, y) (its top-left), in stb_easy_font's quads scaled by kFontScale.
  void text(int x, int y, const std::string& s, const uint8_t* c) {
    std::vector<char> buf(s.size() * 300 + 1000);  // stb_easy_font: ~270 bytes per glyph
    const int quads = stb_easy_font_print(0, 0, const_cast<char*>(s.c_str()), nullptr, buf.data(),
                                          static_cast<int>(buf.size()));
    const auto* v = reinterpret_cast<const float*>(buf.data());  // x, y, z, colour: 16 bytes
    for (int q = 0; q < quads; ++q, v += 16) {
      const auto px = [&](int i) { return x + static_cast<int>(v[4 * i] * kFontScale); };
      const auto py = [&](int i) { return y + static_cast<int>(v[4 * i + 1] * kFontScale); };
      fill(px(0), py(0), px(2), py(2), c);
    }
  }
  // A line 2 px wide from (x0, y0) to (x1, y1).
  void line(int x0, int y0, int x1, int y1, const uint8_t* c) {
    const int n = std::max({std::abs(x1 - x0), std::abs(y1 - y0), 1});
    for (int i = 0; i <= n; ++i) {
      const int x = x0 + (x1 - x0) * i / n, y = y0 + (y1 - y0) * i / n;
      fill(x, y, x + 2, y + 2, c);
    }
  }
  int text_width(const std::string& s) const {
    return stb_easy_font_width(const_cast<char*>(s.c_str())) * kFontScale;
  }
};

// Tick positions: a 1-2-5 step giving at most about 8 ticks over [lo, hi].
std::vector<double> ticks(double lo, double hi) {
  const double raw = (hi - lo) / 8;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double step = raw <= mag       ? mag
                      : raw <= 2 * mag ? 2 * mag
                      : raw <= 5 * mag ? 5 * mag
                                       : 10 * mag;
  std::vector<double> out;
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + 1e-9; t += step)
    out.push_back(std::abs(t) < 1e-12 ? 0.0 : t);
  return out;
}

void draw_axes(Canvas& c, const SliceImage& img, const SliceAnnotation& a) {
  static const uint8_t black[3] = {0, 0, 0};
  const auto x_of = [&](double u) {
    return kLeft + static_cast<int>((u - a.u_min_m) / (a.u_max_m - a.u_min_m) * img.width);
  };
  const auto y_of = [&](double v) {
    return kTop + img.height -
           static_cast<int>((v - a.v_min_m) / (a.v_max_m - a.v_min_m) * img.height);
  };
  for (const double u : ticks(a.u_min_m, a.u_max_m)) {
    const int x = x_of(u);
    c.fill(x, kTop + img.height, x + 1, kTop + img.height + 5, black);
    const auto label = fmt::format("{:g}", u);
    c.text(x - c.text_width(label) / 2, kTop + img.height + 8, label, black);
  }
  for (const double v : ticks(a.v_min_m, a.v_max_m)) {
    const int y = y_of(v);
    c.fill(kLeft - 5, y, kLeft, y + 1, black);
    const auto label = fmt::format("{:g}", v);
    c.text(kLeft - 8 - c.text_width(label), y - 6, label, black);
  }
  c.text(kLeft + (img.width - c.text_width(a.u_label)) / 2, kTop + img.height + 28, a.u_label,
         black);
  c.text(4, kTop - 16, a.v_label, black);
  for (const auto& outline : a.footprint_uv_m)  // the soles
    for (std::size_t i = 0; i + 1 < outline.size(); ++i)
      c.line(x_of(outline[i].first), y_of(outline[i].second), x_of(outline[i + 1].first),
             y_of(outline[i + 1].second), black);
  if (a.origin_uv_m) {  // S's origin: a black cross
    const int x = x_of(a.origin_uv_m->first), y = y_of(a.origin_uv_m->second);
    c.fill(x - 8, y - 1, x + 9, y + 2, black);
    c.fill(x - 1, y - 8, x + 2, y + 9, black);
    c.text(x + 5, y + 4, "S", black);
  }
}

void draw_colour_bar(Canvas& c, const SliceImage& img, const SliceAnnotation& a) {
  static const uint8_t black[3] = {0, 0, 0};
  const int x0 = kLeft + img.width + 16;
  for (int y = 0; y < img.height; ++y) {
    uint8_t px[3];
    quality_color(1.0 - static_cast<double>(y) / std::max(1, img.height - 1), px);
    c.fill(x0, kTop + y, x0 + kBarWidth, kTop + y + 1, px);
  }
  for (const double q : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    const int y = kTop + static_cast<int>((1.0 - q) * (img.height - 1));
    c.fill(x0 + kBarWidth, y, x0 + kBarWidth + 4, y + 1, black);
    c.text(x0 + kBarWidth + 7, y - 6, fmt::format("{:g}", q), black);
  }
  c.text(x0 - 6, kTop - 16, a.colour_label, black);
}

}  // namespace

SliceImage annotated(const SliceImage& img, const SliceAnnotation& a) {
  // The title on two lines when it is wider than the figure (the map, then the slice: "...: z =
  // 1.00 m, ..."), and the figure as wide as its longest line (a long title was cut at the edge).
  const int frame_width = img.width + kLeft + kRight;
  const auto width_of = [](const std::string& t) {
    return stb_easy_font_width(const_cast<char*>(t.c_str())) * kFontScale + 2 * 8;
  };
  std::vector<std::string> lines{a.title};
  if (const auto colon = a.title.find(": ");
      width_of(a.title) > frame_width && colon != std::string::npos)
    lines = {a.title.substr(0, colon + 1), a.title.substr(colon + 2)};
  int width = frame_width;
  for (const auto& l : lines) width = std::max(width, width_of(l));
  Canvas c{width, img.height + kTop + kBottom, {}};
  c.rgb.assign(static_cast<std::size_t>(c.width) * static_cast<std::size_t>(c.height) * 3, 255);
  for (int y = 0; y < img.height; ++y)
    std::copy(img.rgb.begin() + static_cast<std::ptrdiff_t>(y) * img.width * 3,
              img.rgb.begin() + static_cast<std::ptrdiff_t>(y + 1) * img.width * 3,
              c.rgb.begin() + (static_cast<std::ptrdiff_t>(kTop + y) * c.width + kLeft) * 3);
  static const uint8_t black[3] = {0, 0, 0};
  for (std::size_t i = 0; i < lines.size(); ++i)
    c.text(8, 4 + 16 * static_cast<int>(i), lines[i], black);
  draw_axes(c, img, a);
  draw_colour_bar(c, img, a);
  SliceImage out = img;
  out.width = c.width;
  out.height = c.height;
  out.rgb = std::move(c.rgb);
  return out;
}

SliceAnnotation annotation_of(const ReachabilityMap& map, char normal, double value,
                              std::string title) {
  const int k = normal == 'x' ? 0 : normal == 'y' ? 1 : 2;
  const int u = k == 0 ? 1 : 0, v = k == 2 ? 1 : 2;  // as render_slice
  const auto& s = map.grid().spec();
  const auto dims = map.grid().position_dims();
  static const char* const names[3] = {"x (m)", "y (m)", "z (m)"};
  SliceAnnotation a;
  a.title = std::move(title);
  a.u_label = names[u];
  a.v_label = names[v];
  a.u_min_m = s.min_m[u];
  a.u_max_m = s.min_m[u] + dims[static_cast<std::size_t>(u)] * s.cell_m;
  a.v_min_m = s.min_m[v];
  a.v_max_m = s.min_m[v] + dims[static_cast<std::size_t>(v)] * s.cell_m;
  // S's origin lies in the plane when the plane passes through it (within half a cell).
  if (std::abs(value) <= s.cell_m / 2 || k == 2) a.origin_uv_m = std::pair{0.0, 0.0};
  return a;
}

std::vector<std::vector<std::pair<double, double>>> footprint_uv(
    const std::vector<std::vector<Eigen::Vector3d>>& soles_contacts_S, char normal) {
  const int k = normal == 'x' ? 0 : normal == 'y' ? 1 : 2;
  const int u = k == 0 ? 1 : 0;  // as render_slice
  std::vector<std::vector<std::pair<double, double>>> out;
  for (const auto& contacts : soles_contacts_S) {
    if (contacts.empty()) continue;
    std::vector<std::pair<double, double>> outline;
    if (k == 2) {
      for (const auto& v : robot::support_polygon(contacts).vertices)
        outline.emplace_back(v.x(), v.y());
      if (!outline.empty()) outline.push_back(outline.front());
    } else {
      double lo = contacts.front()[u], hi = lo, z = 0;
      for (const auto& p : contacts) {
        lo = std::min(lo, p[u]);
        hi = std::max(hi, p[u]);
        z += p.z() / static_cast<double>(contacts.size());
      }
      outline = {{lo, z}, {hi, z}};
    }
    out.push_back(std::move(outline));
  }
  return out;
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
