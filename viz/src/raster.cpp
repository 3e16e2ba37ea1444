#include "dfsr/viz/raster.hpp"

#include <png.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>
#include <string>

#include "dfsr/geometry/atomic_file.hpp"
#include "dfsr/viz/mesh.hpp"

namespace dfsr::viz {

Image::Image(int w, int h, Rgb fill) : width(w), height(h) {
  if (w <= 0 || h <= 0 || w > 16384 || h > 16384)
    throw Error("image size " + std::to_string(w) + " x " + std::to_string(h) +
                " is not in [1, 16384]");
  rgb.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
  for (std::size_t i = 0; i < rgb.size(); i += 3) {
    rgb[i] = fill.r;
    rgb[i + 1] = fill.g;
    rgb[i + 2] = fill.b;
  }
}

Rgb Image::At(int x, int y) const {
  const std::size_t i = 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                             static_cast<std::size_t>(x));
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

void Image::Set(int x, int y, Rgb c) {
  const std::size_t i = 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                             static_cast<std::size_t>(x));
  rgb[i] = c.r;
  rgb[i + 1] = c.g;
  rgb[i + 2] = c.b;
}

void Image::Paste(const Image& other, int x0, int y0) {
  for (int y = 0; y < other.height; ++y)
    for (int x = 0; x < other.width; ++x)
      if (x0 + x >= 0 && x0 + x < width && y0 + y >= 0 && y0 + y < height)
        Set(x0 + x, y0 + y, other.At(x, y));
}

namespace {

/// libpng's write callback: appends to the std::string behind the io pointer.
void AppendPngBytes(png_structp png, png_bytep data, png_size_t n) {
  static_cast<std::string*>(png_get_io_ptr(png))->append(reinterpret_cast<const char*>(data), n);
}

}  // namespace

void WritePng(const std::string& path, const Image& image) {
  // Encoded in memory, then written whole (WriteFileAtomically): a full disk is an error naming
  // the file, never a truncated PNG.
  std::string bytes;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    throw Error("libpng: cannot start writing " + path);
  }
  // libpng reports errors by longjmp; nothing with a destructor is created between here and
  // png_destroy_write_struct (`bytes` lives outside, and only libpng's callback appends to it).
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw Error("libpng: encoding " + path + " failed");
  }
  png_set_write_fn(png, &bytes, &AppendPngBytes, nullptr);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width),
               static_cast<png_uint_32>(image.height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, 9);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y)
    png_write_row(png, image.rgb.data() +
                           3 * static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  WriteFileAtomically(path, bytes);
}

Image ReadPng(const std::string& path) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str()))
    throw Error("cannot read PNG " + path + ": " + png.message);
  png.format = PNG_FORMAT_RGB;
  Image image(static_cast<int>(png.width), static_cast<int>(png.height), palette::kBackground);
  if (!png_image_finish_read(&png, nullptr, image.rgb.data(), 0, nullptr)) {
    png_image_free(&png);
    throw Error("cannot decode PNG " + path + ": " + png.message);
  }
  return image;
}

Camera Camera::Fit(const Aabb& bounds, const View& view, int width, int height, double margin) {
  if (bounds.IsEmpty()) throw Error("nothing to draw: the scene is empty");
  Camera c;
  c.width_ = width;
  c.height_ = height;
  c.perspective_ = view.perspective;
  const double az = view.azimuth_deg * std::numbers::pi / 180.0;
  const double el = std::clamp(view.elevation_deg, -90.0, 90.0) * std::numbers::pi / 180.0;
  const Vec3 to_eye(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  c.forward_ = -to_eye;
  // Straight down (or up) the z axis: keep +y up in the picture.
  const Vec3 world_up = std::abs(to_eye.z()) > 0.999 ? Vec3::UnitY() : Vec3::UnitZ();
  c.right_ = c.forward_.cross(world_up).normalized();
  c.up_ = c.right_.cross(c.forward_);
  c.centre_ = bounds.Center();
  const double usable = 1.0 - 2.0 * margin;
  if (!view.perspective) {
    double half_x = 1e-9, half_y = 1e-9;
    for (const Vec3& p : CornersOf(bounds)) {
      half_x = std::max(half_x, std::abs(c.right_.dot(p - c.centre_)));
      half_y = std::max(half_y, std::abs(c.up_.dot(p - c.centre_)));
    }
    c.scale_ = usable * std::min(width / (2.0 * half_x), height / (2.0 * half_y));
    c.eye_ = c.centre_ + to_eye * (bounds.Size().norm() + 1.0);
    c.metres_per_pixel_ = 1.0 / c.scale_;
    return c;
  }
  const double fov = std::clamp(view.fov_deg, 5.0, 120.0) * std::numbers::pi / 180.0;
  c.scale_ = 0.5 * height / std::tan(0.5 * fov);
  // The nearest eye from which every corner projects inside the usable frame: corner p at
  // (x, y) across and dz deeper than the centre needs scale |x| / (D + dz) <= usable W / 2.
  double distance = 1e-6;
  for (const Vec3& p : CornersOf(bounds)) {
    const Vec3 rel = p - c.centre_;
    const double dz = c.forward_.dot(rel);
    distance = std::max({distance, -dz + 1e-3 * bounds.Size().norm() + 1e-6,
                         c.scale_ * std::abs(c.right_.dot(rel)) / (usable * 0.5 * width) - dz,
                         c.scale_ * std::abs(c.up_.dot(rel)) / (usable * 0.5 * height) - dz});
  }
  c.eye_ = c.centre_ + to_eye * distance;
  c.metres_per_pixel_ = distance / c.scale_;
  return c;
}

Vec3 Camera::Project(const Vec3& p) const {
  const Vec3 d = p - eye_;
  const double x = right_.dot(d), y = up_.dot(d), depth = forward_.dot(d);
  if (!perspective_) return {0.5 * width_ + scale_ * x, 0.5 * height_ - scale_ * y, depth};
  const double z = std::max(depth, 1e-6);
  return {0.5 * width_ + scale_ * x / z, 0.5 * height_ - scale_ * y / z, -1.0 / z};
}

Rgb Scaled(Rgb c, double f) {
  f = std::clamp(f, 0.0, 1.0);
  auto s = [f](std::uint8_t v) { return static_cast<std::uint8_t>(std::lround(v * f)); };
  return {s(c.r), s(c.g), s(c.b)};
}

Canvas::Canvas(const Camera& camera, int width, int height, Rgb background)
    : camera_(camera),
      image_(width, height, background),
      depth_(static_cast<std::size_t>(width) * static_cast<std::size_t>(height),
             std::numeric_limits<double>::infinity()) {}

void Canvas::ClearDepth() {
  std::fill(depth_.begin(), depth_.end(), std::numeric_limits<double>::infinity());
}

bool Canvas::Plot(int x, int y, double key, Rgb c) {
  if (x < 0 || y < 0 || x >= image_.width || y >= image_.height) return false;
  double& d = depth_[static_cast<std::size_t>(y) * static_cast<std::size_t>(image_.width) +
                     static_cast<std::size_t>(x)];
  if (key >= d) return false;
  d = key;
  image_.Set(x, y, c);
  return true;
}

void Canvas::Triangle(const Vec3& a, const Vec3& b, const Vec3& c, Rgb colour, bool shade) {
  Rgb fill = colour;
  if (shade) {
    const Vec3 n = (b - a).cross(c - a);
    const double len = n.norm();
    if (len <= 0.0) return;
    fill = Scaled(colour, 0.45 + 0.55 * std::abs(n.dot(camera_.forward())) / len);
  }
  const Vec3 p0 = camera_.Project(a), p1 = camera_.Project(b), p2 = camera_.Project(c);
  const double area = (p1.x() - p0.x()) * (p2.y() - p0.y()) - (p2.x() - p0.x()) * (p1.y() - p0.y());
  if (std::abs(area) < 1e-12) return;
  const int x0 = std::max(0, static_cast<int>(std::floor(std::min({p0.x(), p1.x(), p2.x()}))));
  const int x1 =
      std::min(image_.width - 1, static_cast<int>(std::ceil(std::max({p0.x(), p1.x(), p2.x()}))));
  const int y0 = std::max(0, static_cast<int>(std::floor(std::min({p0.y(), p1.y(), p2.y()}))));
  const int y1 =
      std::min(image_.height - 1, static_cast<int>(std::ceil(std::max({p0.y(), p1.y(), p2.y()}))));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const double px = x + 0.5, py = y + 0.5;  // Pixel centres.
      const double w0 = ((p1.x() - px) * (p2.y() - py) - (p2.x() - px) * (p1.y() - py)) / area;
      const double w1 = ((p2.x() - px) * (p0.y() - py) - (p0.x() - px) * (p2.y() - py)) / area;
      const double w2 = 1.0 - w0 - w1;
      if (w0 < 0.0 || w1 < 0.0 || w2 < 0.0) continue;
      Plot(x, y, w0 * p0.z() + w1 * p1.z() + w2 * p2.z(), fill);
    }
}

void Canvas::Box(const std::array<Vec3, 8>& corners, Rgb colour, bool shade) {
  TriangleMesh m;
  m.AddBox(corners, colour, -1);
  for (const auto& t : m.triangles)
    Triangle(m.vertices[static_cast<std::size_t>(t[0])], m.vertices[static_cast<std::size_t>(t[1])],
             m.vertices[static_cast<std::size_t>(t[2])], colour, shade);
}

void Canvas::Translucent(const std::vector<Vec3>& polygon, Rgb colour, double alpha) {
  if (polygon.size() < 3) return;
  alpha = std::clamp(alpha, 0.0, 1.0);
  std::vector<Vec3> p;
  for (const Vec3& v : polygon) p.push_back(camera_.Project(v));
  double x0 = p[0].x(), x1 = x0, y0 = p[0].y(), y1 = y0, area = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& a = p[i];
    const Vec3& b = p[(i + 1) % p.size()];
    area += a.x() * b.y() - b.x() * a.y();
    x0 = std::min(x0, a.x()), x1 = std::max(x1, a.x()), y0 = std::min(y0, a.y()),
    y1 = std::max(y1, a.y());
  }
  if (std::abs(area) < 1e-12) return;
  const double sign = area > 0 ? 1.0 : -1.0;
  auto blend = [alpha](std::uint8_t o, std::uint8_t c) {
    return static_cast<std::uint8_t>(std::lround(alpha * c + (1.0 - alpha) * o));
  };
  const int ix0 = std::max(0, static_cast<int>(std::floor(x0)));
  const int ix1 = std::min(image_.width - 1, static_cast<int>(std::ceil(x1)));
  const int iy0 = std::max(0, static_cast<int>(std::floor(y0)));
  const int iy1 = std::min(image_.height - 1, static_cast<int>(std::ceil(y1)));
  for (int y = iy0; y <= iy1; ++y)
    for (int x = ix0; x <= ix1; ++x) {
      const double px = x + 0.5, py = y + 0.5;
      bool inside = true;
      for (std::size_t i = 0; i < p.size() && inside; ++i) {
        const Vec3& a = p[i];
        const Vec3& b = p[(i + 1) % p.size()];
        inside = sign * ((b.x() - a.x()) * (py - a.y()) - (b.y() - a.y()) * (px - a.x())) >= 0.0;
      }
      if (!inside) continue;
      const Rgb o = image_.At(x, y);
      image_.Set(x, y, {blend(o.r, colour.r), blend(o.g, colour.g), blend(o.b, colour.b)});
    }
}

void Canvas::Line(const Vec3& a, const Vec3& b, Rgb colour, int width) {
  // Drawn a few pixels' worth nearer the eye than the surface it outlines.
  const Vec3 bias = -camera_.forward() * (4.0 * camera_.metres_per_pixel());
  const Vec3 p = camera_.Project(a + bias), q = camera_.Project(b + bias);
  const int steps = std::max(
      1, static_cast<int>(std::ceil(std::max(std::abs(q.x() - p.x()), std::abs(q.y() - p.y())))));
  if (steps > 100000) return;  // Off-screen by far (a point behind the eye).
  const int r0 = -(width - 1) / 2, r1 = width / 2;
  for (int s = 0; s <= steps; ++s) {
    const double t = static_cast<double>(s) / steps;
    const int x = static_cast<int>(std::floor(p.x() + t * (q.x() - p.x())));
    const int y = static_cast<int>(std::floor(p.y() + t * (q.y() - p.y())));
    const double key = p.z() + t * (q.z() - p.z());
    for (int dy = r0; dy <= r1; ++dy)
      for (int dx = r0; dx <= r1; ++dx) Plot(x + dx, y + dy, key, colour);
  }
}

void Canvas::Dot(const Vec3& p, Rgb colour, int radius) {
  const Vec3 s = camera_.Project(p - camera_.forward() * (4.0 * camera_.metres_per_pixel()));
  const int x = static_cast<int>(std::floor(s.x())), y = static_cast<int>(std::floor(s.y()));
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx) Plot(x + dx, y + dy, s.z(), colour);
}

}  // namespace dfsr::viz
