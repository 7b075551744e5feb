#include "core/render/plan_render.h"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "absl/strings/str_cat.h"
#include "core/common/angles.h"
#include "core/common/status_macros.h"
#include "core/mesh/mesh_writer.h"
#include "core/render/bitmap_font.h"
#include "core/visibility/ray_caster.h"
#include "tbb/parallel_for.h"

namespace sp {
namespace {

constexpr Rgb kBackground = {246, 246, 242};
constexpr Rgb kInk = {30, 30, 30};

class Canvas {
 public:
  Canvas(Image* image, int x0, int width) : image_(image), x0_(x0), width_(width) {}
  int width() const { return width_; }
  int height() const { return image_->height; }
  void Set(int x, int y, const Rgb& c) {
    if (x < 0 || y < 0 || x >= width_ || y >= image_->height) return;
    uint8_t* p = &image_->rgb[3 * (static_cast<size_t>(y) * image_->width + x0_ + x)];
    p[0] = c[0];
    p[1] = c[1];
    p[2] = c[2];
  }
  void Disc(double cx, double cy, double r, const Rgb& c) {
    for (int y = static_cast<int>(cy - r); y <= static_cast<int>(cy + r) + 1; ++y) {
      for (int x = static_cast<int>(cx - r); x <= static_cast<int>(cx + r) + 1; ++x) {
        if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r) Set(x, y, c);
      }
    }
  }
  void Line(double x0, double y0, double x1, double y1, double thickness, const Rgb& c) {
    const double len = std::hypot(x1 - x0, y1 - y0);
    const int steps = std::max(1, static_cast<int>(len * 2));
    for (int i = 0; i <= steps; ++i) {
      const double t = static_cast<double>(i) / steps;
      Disc(x0 + t * (x1 - x0), y0 + t * (y1 - y0), thickness / 2, c);
    }
  }
  void Rect(int x, int y, int w, int h, const Rgb& c) {
    for (int j = y; j < y + h; ++j) {
      for (int i = x; i < x + w; ++i) Set(i, j, c);
    }
  }
  // Text with the 5 x 7 font scaled by `scale`; returns the width drawn.
  int Text(int x, int y, const std::string& text, int scale, const Rgb& c) {
    int cursor = x;
    for (char ch : text) {
      const auto glyph = render_internal::Glyph(ch);
      for (int row = 0; row < 7; ++row) {
        for (int col = 0; col < 5; ++col) {
          if ((glyph[row] >> (4 - col)) & 1) Rect(cursor + col * scale, y + row * scale, scale, scale, c);
        }
      }
      cursor += 6 * scale;
    }
    return cursor - x;
  }

 private:
  Image* image_;
  int x0_;
  int width_;
};

Rgb Shade(const Rgb& c, double f) {
  return {static_cast<uint8_t>(std::clamp(c[0] * f, 0.0, 255.0)),
          static_cast<uint8_t>(std::clamp(c[1] * f, 0.0, 255.0)),
          static_cast<uint8_t>(std::clamp(c[2] * f, 0.0, 255.0))};
}

struct Camera {
  Vec3 forward, right, up, centre;
  double half_extent = 1.0;
  double scale = 1.0;  // pixels per mesh unit
  int width = 0, height = 0;

  // Pixel position of a point (orthographic).
  std::pair<double, double> Project(const Vec3& p) const {
    const Vec3 d = p - centre;
    return {width / 2.0 + Dot(d, right) * scale, height / 2.0 - Dot(d, up) * scale};
  }
};

Camera MakeCamera(const Vec3& view_from, const Vec3& centre, double radius, int width, int height) {
  Camera cam;
  cam.forward = -Normalized(view_from);
  const Vec3 world_up = std::abs(cam.forward.z) < 0.95 ? Vec3{0, 0, 1} : Vec3{0, 1, 0};
  cam.right = Normalized(Cross(cam.forward, world_up));
  cam.up = Cross(cam.right, cam.forward);
  cam.centre = centre;
  cam.width = width;
  cam.height = height;
  cam.half_extent = 1.6 * radius;
  cam.scale = std::min(width, height) / (2.0 * cam.half_extent);
  return cam;
}

void DrawPanel(Canvas& canvas, const RayCaster& caster, const TriangleMesh& mesh, const SetupPlan& plan,
               const std::vector<Rgb>& colors, const Camera& cam, const std::string& title) {
  const double back = 4.0 * cam.half_extent;
  tbb::parallel_for(0, cam.height, [&](int y) {
    for (int x = 0; x < cam.width; ++x) {
      const double u = (x + 0.5 - cam.width / 2.0) / cam.scale;
      const double v = (cam.height / 2.0 - y - 0.5) / cam.scale;
      const Vec3 origin = cam.centre + cam.right * u + cam.up * v - cam.forward * back;
      const auto hit = caster.Intersect(origin, cam.forward);
      if (!hit) continue;
      const Vec3 n = FaceNormal(mesh, hit->face);
      const double lambert = std::abs(Dot(n, cam.forward));
      // Faces seen from behind (inside of an open part) are darker.
      const double facing = Dot(n, cam.forward) < 0 ? 1.0 : 0.55;
      canvas.Set(x, y, Shade(colors[hit->face], (0.35 + 0.65 * lambert) * facing));
    }
  });
  // Arrows from the part's centre along every setup direction.
  for (size_t k = 0; k < plan.setups.size(); ++k) {
    const Vec3 d = plan.setups[k].direction;
    const Vec3 tip = cam.centre + d * (1.35 * cam.half_extent / 1.6);
    const auto [x0, y0] = cam.Project(cam.centre);
    const auto [x1, y1] = cam.Project(tip);
    const Rgb ink = Shade(SetupColor(static_cast<int32_t>(k)), 0.6);
    canvas.Line(x0, y0, x1, y1, 4, ink);
    const double len = std::hypot(x1 - x0, y1 - y0);
    if (len > 8) {
      const double ux = (x1 - x0) / len, uy = (y1 - y0) / len;
      for (double side : {-1.0, 1.0}) {
        canvas.Line(x1, y1, x1 - 16 * ux + side * 8 * uy, y1 - 16 * uy - side * 8 * ux, 4, ink);
      }
    } else {
      canvas.Disc(x1, y1, 9, ink);  // pointing at the viewer
    }
    canvas.Text(static_cast<int>(x1 + 8), static_cast<int>(y1 - 20), absl::StrCat("N", k + 1), 3, ink);
  }
  canvas.Text(12, 12, title, 2, kInk);
}

}  // namespace

Rgb SetupColor(int32_t setup) {
  static constexpr Rgb kPalette[] = {{66, 133, 244}, {234, 120, 36}, {52, 168, 83}, {171, 71, 188},
                                     {0, 172, 193},  {244, 180, 0},  {121, 85, 72}, {233, 30, 99}};
  if (setup == kUnassignedFace) return {219, 40, 40};
  if (setup < 0) return {120, 120, 120};
  return kPalette[setup % 8];
}

Rgb UnreachableColor() { return {40, 40, 40}; }

std::vector<Rgb> FaceColors(const SetupPlan& plan) {
  std::vector<Rgb> colors(plan.face_setup.size());
  for (size_t f = 0; f < colors.size(); ++f) colors[f] = SetupColor(plan.face_setup[f]);
  return colors;
}

absl::Status WritePlanPly(const std::string& path, const TriangleMesh& mesh, const SetupPlan& plan,
                          const std::vector<Rgb>& face_colors) {
  if (plan.face_setup.size() != mesh.faces.size()) {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": the plan has ", plan.face_setup.size(), " faces but the mesh ", mesh.faces.size()));
  }
  if (!face_colors.empty() && face_colors.size() != mesh.faces.size()) {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": ", face_colors.size(), " face colours for ", mesh.faces.size(), " faces"));
  }
  return WriteFileBytes(
      path, SerializePly(mesh, PlyEncoding::kBinaryLittleEndian, face_colors.empty() ? FaceColors(plan) : face_colors));
}

absl::StatusOr<Image> RenderPlan(const TriangleMesh& mesh, const SetupPlan& plan, const RenderOptions& options) {
  if (plan.face_setup.size() != mesh.faces.size()) {
    return absl::InvalidArgumentError("render: the plan and the mesh have different face counts");
  }
  if (options.panel_width < 64 || options.panel_height < 64 || options.panel_width > 8192 ||
      options.panel_height > 8192) {
    return absl::InvalidArgumentError("render: panel size outside 64..8192 pixels");
  }
  if (!options.face_colors.empty() && options.face_colors.size() != mesh.faces.size()) {
    return absl::InvalidArgumentError("render: face_colors must have one colour per face");
  }
  const std::vector<Rgb> colors = options.face_colors.empty() ? FaceColors(plan) : options.face_colors;
  SP_ASSIGN_OR_RETURN(std::unique_ptr<RayCaster> caster, RayCaster::Build(mesh));
  Vec3 lo = mesh.vertices.empty() ? Vec3{} : mesh.vertices[0], hi = lo;
  for (const Vec3& v : mesh.vertices) {
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], v[c]);
      hi[c] = std::max(hi[c], v[c]);
    }
  }
  const Vec3 centre = (lo + hi) * 0.5;
  const double radius = std::max(0.5 * Norm(hi - lo), 1e-12);
  // One panel per setup direction (at most two), each tilted 35 degrees so its arrow shows.
  std::vector<Vec3> views;
  for (size_t k = 0; k < std::min<size_t>(2, plan.setups.size()); ++k) views.push_back(plan.setups[k].direction);
  if (views.empty()) views.push_back(Normalized(Vec3{1, -1, 1}));
  const int panels = static_cast<int>(views.size());
  const int legend_height = 40;
  Image image;
  image.width = options.panel_width * panels;
  image.height = options.panel_height + legend_height;
  image.rgb.assign(static_cast<size_t>(image.width) * image.height * 3, 0);
  for (size_t i = 0; i < image.rgb.size(); i += 3) {
    image.rgb[i] = kBackground[0];
    image.rgb[i + 1] = kBackground[1];
    image.rgb[i + 2] = kBackground[2];
  }
  for (int p = 0; p < panels; ++p) {
    const Vec3 d = views[p];
    const Vec3 side = AnyOrthogonal(d);
    const double tilt = 35.0 * kDegToRad;
    const Vec3 from = Normalized(d * std::cos(tilt) + side * std::sin(tilt) + Vec3{0, 0, 0.2});
    Canvas canvas(&image, p * options.panel_width, options.panel_width);
    const Camera cam = MakeCamera(from, centre, radius, options.panel_width, options.panel_height);
    DrawPanel(canvas, *caster, mesh, plan, colors, cam,
              plan.setups.empty() ? std::string("NO SETUP") : absl::StrCat("VIEW NEAR SETUP ", p + 1));
    if (p > 0) canvas.Rect(0, 0, 2, image.height, {200, 200, 200});
  }
  // Legend: one swatch per setup, plus unassigned and invalid faces when there are any.
  Canvas legend(&image, 0, image.width);
  int x = 12;
  const int y = options.panel_height + 10;
  auto entry = [&](int32_t setup, const std::string& label) {
    legend.Rect(x, y, 20, 20, SetupColor(setup));
    x += 28 + legend.Text(x + 28, y + 3, label, 2, kInk) + 16;
  };
  if (!options.face_colors.empty()) {
    x += legend.Text(x, y + 3, "COLOURED BY CAD FACE", 2, kInk) + 16;
  } else {
    for (size_t k = 0; k < plan.setups.size(); ++k) {
      entry(static_cast<int32_t>(k), absl::StrCat("SETUP ", k + 1));
    }
    if (std::count(plan.face_setup.begin(), plan.face_setup.end(), kUnassignedFace) > 0) {
      entry(kUnassignedFace, "UNASSIGNED");
    }
    if (std::count(plan.face_setup.begin(), plan.face_setup.end(), kInvalidFace) > 0) entry(kInvalidFace, "INVALID");
  }
  legend.Text(x + 8, y + 3, absl::StrCat("COVERAGE ", static_cast<int>(plan.coverage * 1000) / 10.0, "%"), 2, kInk);
  return image;
}

absl::Status WritePng(const std::string& path, const Image& image) {
  const std::string tmp = path + ".tmp";
  std::FILE* file = std::fopen(tmp.c_str(), "wb");
  if (file == nullptr) return absl::InvalidArgumentError(absl::StrCat(path, ": cannot write"));
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  if (png == nullptr || info == nullptr) {
    png_destroy_write_struct(&png, &info);
    std::fclose(file);
    std::remove(tmp.c_str());
    return absl::InternalError("libpng: out of memory");
  }
  // libpng reports errors by longjmp; nothing with a destructor lives across this frame.
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(file);
    std::remove(tmp.c_str());
    return absl::InvalidArgumentError(absl::StrCat(path, ": PNG write failed"));
  }
  png_init_io(png, file);
  png_set_IHDR(png, info, image.width, image.height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y) {
    png_write_row(png, const_cast<png_bytep>(&image.rgb[3 * static_cast<size_t>(y) * image.width]));
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fclose(file) != 0 || std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    return absl::InvalidArgumentError(absl::StrCat(path, ": write failed"));
  }
  return absl::OkStatus();
}

}  // namespace sp
