// A small software rasteriser for dfsr's figures (the machine has no GPU, and a figure must
// come out the same everywhere): orthographic or perspective cameras, a z-buffer, flat-shaded
// triangles, depth-tested lines and dots, and PNG output through libpng.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "dfsr/geometry/aabb.hpp"
#include "dfsr/viz/palette.hpp"

namespace dfsr::viz {

/// An 8-bit RGB picture, rows top to bottom.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  ///< 3 bytes per pixel, row-major.

  Image() = default;
  Image(int w, int h, Rgb fill);
  Rgb At(int x, int y) const;
  void Set(int x, int y, Rgb c);
  /// Copies `other` into this image with its top-left corner at (x0, y0), clipped.
  void Paste(const Image& other, int x0, int y0);
};

/// Writes an 8-bit RGB PNG. Throws dfsr::Error if the file cannot be written.
void WritePng(const std::string& path, const Image& image);
/// Reads a PNG as 8-bit RGB (any PNG libpng decodes; alpha is dropped). Throws dfsr::Error
/// naming the file if it cannot be read or decoded.
Image ReadPng(const std::string& path);

/// Where the camera looks from: the direction from the scene's centre to the eye.
struct View {
  double azimuth_deg = -60.0;   ///< About z, from +x towards +y.
  double elevation_deg = 35.0;  ///< Above the xy plane; 90 looks straight down (x right, y up).
  bool perspective = true;      ///< false: orthographic.
  double fov_deg = 35.0;        ///< Vertical field of view of the perspective camera.

  static View TopDown() { return {0.0, 90.0, false, 35.0}; }
};

/// A camera fitted to a box: world points to pixel coordinates and a depth key.
class Camera {
 public:
  /// The camera that shows all of `bounds` in a width x height picture, `margin` (a fraction
  /// of the picture) left free at the sides.
  static Camera Fit(const Aabb& bounds, const View& view, int width, int height,
                    double margin = 0.04);
  /// (pixel x, pixel y, depth key): y grows downwards; a smaller key is nearer the eye. The key
  /// is affine in screen space (view depth for orthographic, -1/depth for perspective), so it
  /// interpolates linearly across a triangle.
  Vec3 Project(const Vec3& p) const;
  /// Unit vector from the eye into the scene.
  const Vec3& forward() const { return forward_; }
  /// Metres per pixel at the scene's centre.
  double metres_per_pixel() const { return metres_per_pixel_; }

 private:
  Vec3 centre_ = Vec3::Zero(), eye_ = Vec3::Zero();
  Vec3 right_ = Vec3::UnitX(), up_ = Vec3::UnitY(), forward_ = -Vec3::UnitZ();
  bool perspective_ = false;
  double scale_ = 1.0;  ///< Orthographic pixels per metre; perspective focal length (pixels).
  double metres_per_pixel_ = 1.0;
  int width_ = 0, height_ = 0;
};

/// A picture being drawn: colour and depth per pixel.
class Canvas {
 public:
  Canvas(const Camera& camera, int width, int height, Rgb background = palette::kBackground);

  /// A filled triangle (world coordinates). `shade`: flat Lambert shading with a light at the
  /// eye (the colour scaled by 0.45 + 0.55 |n·l|, so its hue stays); otherwise the colour as is.
  void Triangle(const Vec3& a, const Vec3& b, const Vec3& c, Rgb colour, bool shade = true);
  /// A box's 12 triangles (corners in Obb::Corners() order), shaded or not as Triangle.
  void Box(const std::array<Vec3, 8>& corners, Rgb colour, bool shade = true);
  /// A line of `width` pixels, drawn in front of the surfaces it lies on (depth-tested with a
  /// bias towards the eye of a few pixels' worth).
  void Line(const Vec3& a, const Vec3& b, Rgb colour, int width = 1);
  /// A filled square dot of side 2 radius + 1 pixels.
  void Dot(const Vec3& p, Rgb colour, int radius);

  /// A convex polygon (world points, in order around it) blended over what is drawn:
  /// colour · alpha + old · (1 - alpha), ignoring and keeping the depths (a translucent layer).
  void Translucent(const std::vector<Vec3>& polygon, Rgb colour, double alpha);

  /// Forgets the depths drawn so far: what is drawn next shows in front of them (an X-ray).
  void ClearDepth();

  const Image& image() const { return image_; }
  const Camera& camera() const { return camera_; }

 private:
  bool Plot(int x, int y, double key, Rgb c);
  Camera camera_;
  Image image_;
  std::vector<double> depth_;
};

/// `c` scaled by `f` in [0, 1] (a shade of the same hue).
Rgb Scaled(Rgb c, double f);

}  // namespace dfsr::viz
