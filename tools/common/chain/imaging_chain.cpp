// SPDX-License-Identifier: Apache-2.0
#include "tools/common/chain/imaging_chain.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace fidpose::tools::chain {

Camera Camera::pinhole(int width, int height, double focal_px) {
  Camera c;
  c.width = width;
  c.height = height;
  c.K = cv::Matx33d(focal_px, 0, (width - 1) / 2.0, 0, focal_px, (height - 1) / 2.0, 0, 0, 1);
  return c;
}

cv::Mat markerTexture(int dictionary, int id, int margin_cells, double black, double white) {
  const cv::Ptr<cv::aruco::Dictionary> dict =
      cv::aruco::getPredefinedDictionary(static_cast<cv::aruco::PREDEFINED_DICTIONARY_NAME>(dictionary));
  const int cells = dict->markerSize + 2;
  cv::Mat bits;
  dict->drawMarker(id, cells, bits, 1);  // one pixel per cell, the border one cell
  cv::Mat padded;
  cv::copyMakeBorder(bits, padded, margin_cells, margin_cells, margin_cells, margin_cells,
                     cv::BORDER_CONSTANT, cv::Scalar(255));
  cv::Mat texture;
  padded.convertTo(texture, CV_32F, (white - black) / 255.0, black);
  return texture;
}

namespace {

// The part of `rect` inside the w x h image.
cv::Rect clipped(const cv::Rect& rect, int w, int h) { return rect & cv::Rect(0, 0, w, h); }

// Homography from an element's texture coordinates (texel centres at integers, the texture spanning
// [-0.5, n - 0.5]) to the normalised image plane at pose (R, t).
cv::Matx33d textureToNormalised(const Element& e, const cv::Matx33d& R, const cv::Vec3d& t) {
  const cv::Vec3d p0(e.corners_T[0].x, e.corners_T[0].y, e.corners_T[0].z);
  const cv::Vec3d p1(e.corners_T[1].x, e.corners_T[1].y, e.corners_T[1].z);
  const cv::Vec3d p3(e.corners_T[3].x, e.corners_T[3].y, e.corners_T[3].z);
  const cv::Vec3d au = (p1 - p0) * (1.0 / e.texture.cols);
  const cv::Vec3d av = (p3 - p0) * (1.0 / e.texture.rows);
  const cv::Vec3d origin = p0 + 0.5 * au + 0.5 * av;  // where texel (0, 0)'s centre is
  const cv::Vec3d c0 = R * au, c1 = R * av, c2 = R * origin + t;
  return cv::Matx33d(c0[0], c1[0], c2[0], c0[1], c1[1], c2[1], c0[2], c1[2], c2[2]);
}

// Pixel bounding box of an element: its outline sampled densely (distortion bends straight sides).
bool elementBox(const Camera& cam, const Element& e, const cv::Matx33d& R, const cv::Vec3d& t,
                cv::Rect* box) {
  std::vector<cv::Point3d> outline;
  constexpr int kSteps = 32;
  for (int side = 0; side < 4; ++side) {
    const cv::Point3d a = e.corners_T[side], b = e.corners_T[(side + 1) % 4];
    for (int k = 0; k < kSteps; ++k) outline.push_back(a + (b - a) * (static_cast<double>(k) / kSteps));
  }
  for (const cv::Point3d& p : outline) {
    const cv::Vec3d pc = R * cv::Vec3d(p.x, p.y, p.z) + t;
    if (pc[2] <= 1e-6) return false;
  }
  std::vector<cv::Point2d> px;
  cv::Mat rvec;
  cv::Rodrigues(cv::Mat(R), rvec);
  cv::projectPoints(outline, rvec, cv::Mat(t), cv::Mat(cam.K), cv::Mat(cam.dist), px);
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const cv::Point2d& p : px) {
    x0 = std::min(x0, p.x);
    y0 = std::min(y0, p.y);
    x1 = std::max(x1, p.x);
    y1 = std::max(y1, p.y);
  }
  if (!(x1 > -1e6 && y1 > -1e6 && x0 < 1e6 && y0 < 1e6)) return false;
  const int ix0 = static_cast<int>(std::floor(x0)) - 2, iy0 = static_cast<int>(std::floor(y0)) - 2;
  *box = cv::Rect(ix0, iy0, static_cast<int>(std::ceil(x1)) + 3 - ix0,
                  static_cast<int>(std::ceil(y1)) + 3 - iy0);
  return true;
}

// The smallest and largest length in pixels of one cell step of the element's texture, along either of
// its axes, at its four corners.
void cellSizes(const Camera& cam, const Element& e, const cv::Matx33d& R, const cv::Vec3d& t, double* lo,
               double* hi) {
  const cv::Point3d du = (e.corners_T[1] - e.corners_T[0]) * (1.0 / e.texture.cols);
  const cv::Point3d dv = (e.corners_T[3] - e.corners_T[0]) * (1.0 / e.texture.rows);
  std::vector<cv::Point3d> pts;
  const double su[4] = {1, -1, -1, 1}, sv[4] = {1, 1, -1, -1};  // steps into the texture from each corner
  for (int k = 0; k < 4; ++k) {
    pts.push_back(e.corners_T[k]);
    pts.push_back(e.corners_T[k] + du * su[k]);
    pts.push_back(e.corners_T[k] + dv * sv[k]);
  }
  std::vector<cv::Point2d> px;
  cv::Mat rvec;
  cv::Rodrigues(cv::Mat(R), rvec);
  cv::projectPoints(pts, rvec, cv::Mat(t), cv::Mat(cam.K), cv::Mat(cam.dist), px);
  *lo = 1e300;
  *hi = 0.0;
  for (int k = 0; k < 4; ++k) {
    for (int a = 1; a <= 2; ++a) {
      const double len =
          cv::norm(px[static_cast<std::size_t>(3 * k + a)] - px[static_cast<std::size_t>(3 * k)]);
      *lo = std::min(*lo, len);
      *hi = std::max(*hi, len);
    }
  }
}

// A normalised kernel of the uniform disc of radius r samples.
cv::Mat discKernel(double r) {
  const int half = static_cast<int>(std::ceil(r));
  cv::Mat k(2 * half + 1, 2 * half + 1, CV_32F, cv::Scalar(0));
  for (int y = -half; y <= half; ++y) {
    for (int x = -half; x <= half; ++x) {
      if (x * x + y * y <= r * r) k.at<float>(y + half, x + half) = 1.0F;
    }
  }
  return k / cv::sum(k)[0];
}

// A normalised kernel of a centred straight segment of `length` samples at `angle`.
cv::Mat lineKernel(double length, double angle) {
  const int half = static_cast<int>(std::ceil(0.5 * length)) + 1;
  cv::Mat k(2 * half + 1, 2 * half + 1, CV_32F, cv::Scalar(0));
  const int steps = std::max(2, static_cast<int>(std::ceil(length)) * 4);
  for (int i = 0; i <= steps; ++i) {
    const double s = (static_cast<double>(i) / steps - 0.5) * length;
    const double x = s * std::cos(angle) + half, y = s * std::sin(angle) + half;
    // Bilinear splat, so that the kernel's centroid is the segment's middle.
    const int ix = static_cast<int>(std::floor(x)), iy = static_cast<int>(std::floor(y));
    const double fx = x - ix, fy = y - iy;
    k.at<float>(iy, ix) += static_cast<float>((1 - fx) * (1 - fy));
    k.at<float>(iy, ix + 1) += static_cast<float>(fx * (1 - fy));
    k.at<float>(iy + 1, ix) += static_cast<float>((1 - fx) * fy);
    k.at<float>(iy + 1, ix + 1) += static_cast<float>(fx * fy);
  }
  return k / cv::sum(k)[0];
}

}  // namespace

Renderer::Renderer(const Camera& camera, const Target& target) : camera_(camera), target_(target) {
  // The undistorted normalised coordinates of every pixel centre, from (-1, -1) to (width, height).
  const int w = camera_.width + 2, h = camera_.height + 2;
  std::vector<cv::Point2d> px;
  px.reserve(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) px.emplace_back(x - 1.0, y - 1.0);
  }
  std::vector<cv::Point2d> rays;
  if (camera_.distorted()) {
    cv::undistortPoints(px, rays, cv::Mat(camera_.K), cv::Mat(camera_.dist), cv::noArray(), cv::noArray(),
                        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 200, 1e-15));
  } else {
    rays.resize(px.size());
    for (std::size_t i = 0; i < px.size(); ++i) {
      rays[i] = {(px[i].x - camera_.K(0, 2)) / camera_.K(0, 0),
                 (px[i].y - camera_.K(1, 2)) / camera_.K(1, 1)};
    }
  }
  rays_ = cv::Mat(h, w, CV_64FC2);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const cv::Point2d& r = rays[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + x];
      rays_.at<cv::Vec2d>(y, x) = {r.x, r.y};
    }
  }
}

bool Renderer::formOptical(const cv::Matx33d& R_C_T, const cv::Vec3d& t_C_T, const Optics& optics) {
  R_ = R_C_T;
  t_ = t_C_T;
  background_ = optics.background * optics.illumination;
  const int S = kSupersample;
  const double reach = 4.0 * optics.gauss_sigma_px + optics.defocus_radius_px + 4.0 * optics.halo_sigma_px +
                       0.5 * optics.motion_px + 3.0;
  const int margin = static_cast<int>(std::ceil(reach));
  std::vector<cv::Rect> boxes;
  cv::Rect roi;
  for (const Element& e : target_.elements) {
    cv::Rect b;
    if (!elementBox(camera_, e, R_, t_, &b)) return false;
    boxes.push_back(b);
    roi = roi.area() == 0 ? b : (roi | b);
  }
  optical_ = cv::Mat(camera_.height, camera_.width, CV_32F, cv::Scalar(background_));
  roi = clipped(cv::Rect(roi.x - margin, roi.y - margin, roi.width + 2 * margin, roi.height + 2 * margin),
                camera_.width, camera_.height);
  if (roi.area() == 0) return false;

  // The rays of the region's samples: linear interpolation between pixel centres (cv::resize puts sample i
  // at (i + 0.5) / S - 0.5 of its source), the distortion being smooth on that scale.
  cv::Mat rays_hi;
  cv::resize(rays_(cv::Rect(roi.x, roi.y, roi.width + 2, roi.height + 2)), rays_hi,
             cv::Size((roi.width + 2) * S, (roi.height + 2) * S), 0, 0, cv::INTER_LINEAR);
  rays_hi = rays_hi(cv::Rect(S, S, roi.width * S, roi.height * S));

  cv::Mat canvas(roi.height * S, roi.width * S, CV_32F, cv::Scalar(optics.background));
  for (std::size_t i = 0; i < target_.elements.size(); ++i) {
    const Element& e = target_.elements[i];
    // The texture refined (a whole number f of texels per cell, each texel its cell's value) until a
    // texel is one sample spacing where the cells look smallest, so that a printed edge is a linear ramp
    // that some sample is always on, however it lies; padded by a quarter cell of the surround.
    double min_cell_px = 0.0, max_cell_px = 0.0;
    cellSizes(camera_, e, R_, t_, &min_cell_px, &max_cell_px);
    const int f = std::clamp(static_cast<int>(std::floor(S * min_cell_px)), 1, 1024);
    const double cell_px = max_cell_px;
    const int pad = std::max(1, f / 4);
    const double surround = e.surround >= 0.0 ? e.surround : optics.background;
    const int grow = static_cast<int>(std::ceil(0.25 * cell_px)) + 1;
    const cv::Rect grown(boxes[i].x - grow, boxes[i].y - grow, boxes[i].width + 2 * grow,
                         boxes[i].height + 2 * grow);
    const cv::Rect box = clipped(grown, camera_.width, camera_.height) & roi;
    if (box.area() == 0) continue;
    const cv::Rect sub((box.x - roi.x) * S, (box.y - roi.y) * S, box.width * S, box.height * S);
    // (By integer division: cv::resize's nearest neighbour rounds 1/f, and misplaces whole texels.)
    cv::Mat fine(e.texture.rows * f + 2 * pad, e.texture.cols * f + 2 * pad, CV_32F, cv::Scalar(surround));
    for (int y = 0; y < e.texture.rows * f; ++y) {
      const float* src = e.texture.ptr<float>(y / f);
      float* row = fine.ptr<float>(y + pad) + pad;
      for (int x = 0; x < e.texture.cols * f; ++x) row[x] = src[x / f];
    }
    cv::Mat map;
    cv::perspectiveTransform(rays_hi(sub), map, cv::Mat(textureToNormalised(e, R_, t_).inv()));
    // Cell coordinate c (texel centres at integers) is fine coordinate (c + 0.5) f - 0.5 + pad.
    cv::Mat map32;
    map.convertTo(map32, CV_32FC2, f, 0.5 * f - 0.5 + pad);
    cv::Mat dst = canvas(sub);
    cv::remap(fine, dst, map32, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
  }
  if (optics.illumination != 1.0) canvas *= optics.illumination;

  // The optics, at the samples' resolution.
  if (optics.gauss_sigma_px > 0.0 || optics.halo_fraction > 0.0) {
    cv::Mat core = canvas;
    if (optics.gauss_sigma_px > 0.0) {
      cv::GaussianBlur(canvas, core, cv::Size(0, 0), optics.gauss_sigma_px * S, 0, cv::BORDER_REPLICATE);
    }
    if (optics.halo_fraction > 0.0 && optics.halo_sigma_px > 0.0) {
      cv::Mat halo;
      cv::GaussianBlur(canvas, halo, cv::Size(0, 0), optics.halo_sigma_px * S, 0, cv::BORDER_REPLICATE);
      canvas = (1.0 - optics.halo_fraction) * core + optics.halo_fraction * halo;
    } else {
      canvas = core;
    }
  }
  if (optics.defocus_radius_px > 0.0) {
    cv::filter2D(canvas, canvas, -1, discKernel(optics.defocus_radius_px * S), cv::Point(-1, -1), 0,
                 cv::BORDER_REPLICATE);
  }
  if (optics.motion_px > 0.0) {
    cv::filter2D(canvas, canvas, -1, lineKernel(optics.motion_px * S, optics.motion_angle_rad),
                 cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  }
  // Each pixel integrates its S x S samples.
  cv::Mat low;
  cv::resize(canvas, low, roi.size(), 0, 0, cv::INTER_AREA);
  low.copyTo(optical_(roi));
  return true;
}

cv::Point2d Renderer::project(const cv::Point3d& p_T) const {
  std::vector<cv::Point3d> in{p_T};
  std::vector<cv::Point2d> out;
  cv::Mat rvec;
  cv::Rodrigues(cv::Mat(R_), rvec);
  cv::projectPoints(in, rvec, cv::Mat(t_), cv::Mat(camera_.K), cv::Mat(camera_.dist), out);
  return out[0];
}

cv::Mat Renderer::develop(const Development& dev, std::uint64_t seed) const {
  cv::RNG rng(seed * 2654435761ULL + 12345ULL);
  const int w = camera_.width, h = camera_.height;
  cv::Mat signal = optical_ * (dev.white_grey - dev.black_grey) + dev.black_grey;
  if (dev.vignetting > 0.0) {
    const double cx = camera_.K(0, 2), cy = camera_.K(1, 2);
    const double r2max = cx * cx + cy * cy;
    for (int y = 0; y < h; ++y) {
      float* row = signal.ptr<float>(y);
      for (int x = 0; x < w; ++x) {
        const double r2 = ((x - cx) * (x - cx) + (y - cy) * (y - cy)) / r2max;
        row[x] = static_cast<float>(dev.black_grey + (row[x] - dev.black_grey) * (1.0 - dev.vignetting * r2));
      }
    }
  }
  // Sensor noise: read noise and, with electrons_per_grey, photon noise of variance signal / that.
  const auto addNoise = [&](cv::Mat& img) {
    cv::Mat n(img.size(), CV_32F);
    rng.fill(n, cv::RNG::NORMAL, 0.0, 1.0);
    for (int y = 0; y < img.rows; ++y) {
      float* row = img.ptr<float>(y);
      const float* nr = n.ptr<float>(y);
      for (int x = 0; x < img.cols; ++x) {
        double var = dev.read_noise_grey * dev.read_noise_grey;
        if (dev.electrons_per_grey > 0.0)
          var += std::max(0.0, row[x] - dev.black_grey) / dev.electrons_per_grey;
        row[x] += static_cast<float>(std::sqrt(var) * nr[x]);
      }
    }
  };
  cv::Mat img;
  if (dev.bayer) {
    // An RGGB mosaic: each photosite sees one colour at its channel's sensitivity; a grey scene, so white
    // balance (the inverse sensitivities) restores grey after OpenCV's demosaic.
    constexpr double kSensitivity[3] = {0.55, 1.0, 0.7};  // R, G, B
    cv::Mat raw = signal.clone();
    for (int y = 0; y < h; ++y) {
      float* row = raw.ptr<float>(y);
      for (int x = 0; x < w; ++x) {
        const int c = (y % 2 == 0) ? (x % 2 == 0 ? 0 : 1) : (x % 2 == 0 ? 1 : 2);
        row[x] = static_cast<float>(dev.black_grey + (row[x] - dev.black_grey) * kSensitivity[c]);
      }
    }
    addNoise(raw);
    cv::Mat raw16;
    raw.convertTo(raw16, CV_16U, 64.0);  // a 14-bit raw
    cv::Mat bgr16;
    cv::cvtColor(raw16, bgr16, cv::COLOR_BayerBG2BGR);  // OpenCV names RGGB by its second row: BG
    cv::Mat bgr;
    bgr16.convertTo(bgr, CV_32FC3, 1.0 / 64.0);
    std::vector<cv::Mat> ch;
    cv::split(bgr, ch);
    for (int c = 0; c < 3; ++c) {
      const double s = kSensitivity[2 - c];  // ch is B, G, R
      ch[static_cast<std::size_t>(c)] =
          (ch[static_cast<std::size_t>(c)] - dev.black_grey) / s + dev.black_grey;
    }
    cv::merge(ch, bgr);
    cv::cvtColor(bgr, img, cv::COLOR_BGR2GRAY);
  } else {
    img = signal;
    addNoise(img);
  }
  if (dev.digital_blur_sigma_px > 0.0) {
    cv::GaussianBlur(img, img, cv::Size(0, 0), dev.digital_blur_sigma_px, 0, cv::BORDER_REPLICATE);
  }
  if (dev.gamma != 1.0) {
    cv::max(img, 0.0, img);
    cv::pow(img / 255.0, 1.0 / dev.gamma, img);
    img *= 255.0;
  }
  if (dev.denoise_strength > 0.0) {
    cv::Mat out;
    cv::bilateralFilter(img, out, 5, dev.denoise_strength, 1.5, cv::BORDER_REPLICATE);
    img = out;
  }
  if (dev.sharpen_amount > 0.0) {
    cv::Mat smooth;
    cv::GaussianBlur(img, smooth, cv::Size(0, 0), dev.sharpen_sigma_px, 0, cv::BORDER_REPLICATE);
    img = img + dev.sharpen_amount * (img - smooth);
  }
  cv::Mat grey;
  img.convertTo(grey, CV_8U);  // rounds and saturates
  if (dev.jpeg_quality > 0) {
    std::vector<std::uint8_t> bytes;
    cv::imencode(".jpg", grey, bytes, {cv::IMWRITE_JPEG_QUALITY, dev.jpeg_quality});
    grey = cv::imdecode(bytes, cv::IMREAD_GRAYSCALE);
  }
  return grey;
}

}  // namespace fidpose::tools::chain
