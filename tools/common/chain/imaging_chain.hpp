// SPDX-License-Identifier: Apache-2.0
#pragma once
// An image formation that shares no code with src/sim, built on OpenCV, for checking that the detector's
// corners and the reported uncertainty hold on images the project did not make (chain_trials.hpp's matrix,
// run by tests/unit/estimate/test_imaging_chains.cpp and `fidpose bench --chains`).
//
// The scene is a planar target (printed markers on a white plate, or a marker with a white margin) on a
// grey background. It is formed at kSupersample x the camera's resolution: each high-resolution sample
// reads the printed cells where its centre sees the target (through the camera's own distortion by
// cv::undistortPoints), the optical PSF is applied at that resolution, and cv::resize's area averaging
// integrates each pixel. The cells are read from a texture refined until a texel is at most an eighth of
// a pixel, with cv::remap's bilinear interpolation: a printed edge is then a ramp an eighth of a pixel
// wide (a blur of 0.04 px, symmetric) whose samples move continuously with the edge. Nearest-texel
// sampling would place every edge that runs along the sample rows or columns (or a diagonal) on the
// sample lattice, up to 1/16 px off, the same way in every pixel along it. What a camera does after its
// pixels have integrated the light follows: vignetting, photon and read noise, a Bayer mosaic and OpenCV's
// demosaic, a digital blur, denoising, unsharp-mask sharpening, a tone curve, 8-bit quantisation and a JPEG
// round trip (cv::imencode), each optional and in the order a camera's image signal processor applies them.
//
//     chain::Camera cam = chain::Camera::pinhole(640, 480, 600.0);
//     chain::Target target;                   // markers: texture + corners in the target frame
//     chain::Renderer r(cam, target);
//     r.formOptical(R_C_T, t_C_T, optics);          // the light each pixel integrated (noise-free)
//     cv::Mat grey = r.develop(sensor, isp, seed);  // one noise realisation, 8-bit, CV_8UC1

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace fidpose::tools::chain {

/// High-resolution samples per pixel along each axis.
inline constexpr int kSupersample = 8;

/// An OpenCV camera: K and the distortion coefficients (k1 k2 p1 p2 k3) as cv::projectPoints takes them.
struct Camera {
  int width = 0;
  int height = 0;
  cv::Matx33d K = cv::Matx33d::eye();
  cv::Vec<double, 5> dist = {0, 0, 0, 0, 0};
  static Camera pinhole(int width, int height, double focal_px);
  [[nodiscard]] bool distorted() const { return cv::norm(dist) > 0.0; }
};

/// One planar element of the target: a texture whose texel (c, r) is the printed square of that column
/// and row, and the target-frame positions of the texture's outer corners (top-left, top-right,
/// bottom-right, bottom-left as the texture is displayed), all in one plane.
struct Element {
  cv::Mat texture;  ///< CV_32F, reflectance in [0, 1]
  cv::Point3d corners_T[4];
  /// The reflectance around the element (the plate a marker is printed on), or < 0 for the background
  /// (Optics::background): a quarter cell of it pads the texture, so that the element's own outline is an
  /// interpolated edge like its inner ones rather than the point-sampled cut of the texture's end.
  double surround = -1.0;
};

/// The target: its elements, painted in order (a plate first, then the markers on it).
struct Target {
  std::vector<Element> elements;
};

/// The marker image of OpenCV's `dictionary` (a cv::aruco::PREDEFINED_DICTIONARY_NAME) for `id`, one
/// texel per cell with the one-cell black border, and `margin_cells` white cells around it; black ink at
/// `black`, paper at `white` reflectance.
cv::Mat markerTexture(int dictionary, int id, int margin_cells, double black = 0.04, double white = 0.9);

/// What forms the image before the pixels integrate it (at kSupersample x resolution).
struct Optics {
  double gauss_sigma_px = 0.0;   ///< Gaussian PSF, pixels
  double defocus_radius_px = 0;  ///< uniform disc (geometric defocus), pixels
  double halo_sigma_px = 0.0;    ///< a second, wide Gaussian component (flare, scatter), pixels
  double halo_fraction = 0.0;    ///< its share of the energy
  double motion_px = 0.0;        ///< straight motion blur over the exposure, pixels (centred)
  double motion_angle_rad = 0;   ///< its direction in the image
  double background = 0.45;      ///< reflectance around the target
  double illumination = 1.0;     ///< scales every reflectance
};

/// The sensor and what the camera's processing does after the pixels integrate, applied in this order.
struct Development {
  double white_grey = 235.0;         ///< grey level of reflectance 1 at full illumination (linear)
  double black_grey = 0.0;           ///< grey level of reflectance 0 (the sensor's black level)
  double vignetting = 0.0;           ///< relative loss of light at the image corners (quadratic falloff)
  double read_noise_grey = 2.0;      ///< signal-independent noise, grey levels RMS
  double electrons_per_grey = 0;     ///< photon (shot) noise: variance = signal / this; 0 for none
  bool bayer = false;                ///< RGGB mosaic, noise per photosite, OpenCV's demosaic, then grey
  double digital_blur_sigma_px = 0;  ///< Gaussian blur of the sampled, noisy image
  double gamma = 1.0;                ///< tone curve out = 255 (in / 255)^(1 / gamma)
  double denoise_strength = 0;       ///< bilateral filter's range sigma, grey levels (0: none)
  double sharpen_amount = 0;         ///< unsharp mask I + a (I - G_s * I) (0: none)
  double sharpen_sigma_px = 1.0;     ///< its Gaussian
  int jpeg_quality = 0;              ///< JPEG round trip at this quality after 8-bit rounding (0: none)
};

/// Forms images of one target through one camera.
class Renderer {
 public:
  Renderer(const Camera& camera, const Target& target);

  /// Forms the noise-free irradiance image (CV_32F, reflectance x illumination) of the target at pose
  /// (R_C_T, t_C_T): x_C = R_C_T x_T + t_C_T. False when no part of the target is in front of the camera.
  bool formOptical(const cv::Matx33d& R_C_T, const cv::Vec3d& t_C_T, const Optics& optics);

  /// One realisation of `dev` over the last formOptical image, 8-bit grey (CV_8UC1), noise from `seed`.
  [[nodiscard]] cv::Mat develop(const Development& dev, std::uint64_t seed) const;

  /// The exact pixel positions of the target-frame point p_T at the last pose (cv::projectPoints).
  [[nodiscard]] cv::Point2d project(const cv::Point3d& p_T) const;

  /// The last irradiance image.
  [[nodiscard]] const cv::Mat& optical() const { return optical_; }

 private:
  Camera camera_;
  Target target_;
  cv::Mat rays_;  // CV_64FC2: undistorted normalised coordinates of every pixel centre, with one pixel margin
  cv::Matx33d R_ = cv::Matx33d::eye();
  cv::Vec3d t_ = {0, 0, 1};
  cv::Mat optical_;
  double background_ = 0.45;
};

}  // namespace fidpose::tools::chain
