// SPDX-License-Identifier: Apache-2.0
#include "camera/calibration_text.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "camera/distortion_check.hpp"
#include "text/fields.hpp"
#include "text/yaml.hpp"

namespace fidpose {

namespace {

constexpr int kMaxDistortion =
    16;  // read up to 16 so that 12 and 14 (thin prism, tilt) get their own message

/// A small matrix read from a `{rows, cols, [dt], data}` mapping, with the node of each element.
struct MatrixText {
  std::int64_t rows = 0;
  std::int64_t cols = 0;
  int count = 0;
  double data[kMaxDistortion] = {};
  const YamlNode* items[kMaxDistortion] = {};
  const YamlNode* node = nullptr;  ///< the matrix mapping
  std::string path;
};

/// Reads matrix `key` of the root mapping into `m` (at most `capacity` elements); the tag, when there is
/// one, is OpenCV's `!!opencv-matrix`.
bool readMatrix(Fields& root, const char* key, int capacity, MatrixText* m) {
  if (!root.require(key)) return false;
  Fields mat = root.section(key, "opencv-matrix");
  if (!root.ok()) return false;
  m->node = mat.node();
  m->path = key;
  if (m->node == nullptr) return root.fail(key, "expected a matrix (a mapping with rows, cols and data)");
  mat.allowKeys({"rows", "cols", "dt", "data"});
  mat.require("rows");
  mat.require("cols");
  mat.require("data");
  mat.integer("rows", 0, 1000, &m->rows);
  mat.integer("cols", 0, 1000, &m->cols);
  std::string dt;
  mat.choice("dt", {"d", "f"}, &dt);
  if (!mat.ok()) return false;
  const YamlNode& data = *mat.value("data");
  if (!data.isSequence())
    return mat.fail("data", "must be a sequence of numbers ([a, b, ...]), not " + shownValue(data));
  const std::int64_t count = static_cast<std::int64_t>(data.items.size());
  if (count != m->rows * m->cols) {
    return mat.fail("data", std::to_string(count) + " numbers, but rows x cols = " + std::to_string(m->rows) +
                                " x " + std::to_string(m->cols) + " = " + std::to_string(m->rows * m->cols));
  }
  if (count > capacity) {
    return root.fail(key, std::to_string(m->rows) + " x " + std::to_string(m->cols) + " is too large");
  }
  for (int i = 0; i < count; ++i) {
    const YamlNode& item = data.items[static_cast<std::size_t>(i)];
    if (!scalarToDouble(item, &m->data[i])) {
      return root.failAt(item, m->path + ".data[" + std::to_string(i) + "]",
                         "must be a finite number, not " + shownValue(item));
    }
    m->items[i] = &item;
  }
  m->count = static_cast<int>(count);
  return true;
}

/// Lens family and required coefficient counts from `distortion_model` / `fisheye_model`.
bool readLensModel(Fields& root, LensModel* lens, std::string* model_name) {
  *lens = LensModel::kRadTan;
  root.choice("distortion_model", {"plumb_bob", "rational_polynomial", "equidistant", "fisheye"}, model_name);
  if (*model_name == "equidistant" || *model_name == "fisheye") *lens = LensModel::kFisheye;
  int flag = -1;
  if (!root.integer("fisheye_model", 0, 1, &flag)) return false;
  if (flag >= 0) {
    const LensModel from_flag = flag == 1 ? LensModel::kFisheye : LensModel::kRadTan;
    if (!model_name->empty() && from_flag != *lens) {
      return root.failAt(*root.value("fisheye_model"), "fisheye_model",
                         std::to_string(flag) + " contradicts distortion_model at line " +
                             std::to_string(root.value("distortion_model")->line),
                         StatusCode::kInvalidArgument);
    }
    *lens = from_flag;
  }
  return root.ok();
}

bool checkCoefficientCount(Fields& root, const MatrixText& d, LensModel lens, const std::string& model_name) {
  const int n = d.count;
  const char* what = nullptr;
  if (model_name == "plumb_bob") {
    if (n != 0 && n != 4 && n != 5)
      what = "plumb_bob takes 5 coefficients (k1 k2 p1 p2 k3; 4 or none accepted)";
  } else if (model_name == "rational_polynomial") {
    if (n != 8) what = "rational_polynomial takes 8 coefficients (k1 k2 p1 p2 k3 k4 k5 k6)";
  } else if (lens == LensModel::kFisheye) {
    if (n != 4) what = "the fisheye model takes 4 coefficients (k1 k2 k3 k4)";
  } else if (n == 12 || n == 14) {
    what = "thin-prism and tilted-sensor models (12 or 14 coefficients) are not supported";
  } else if (n != 0 && n != 4 && n != 5 && n != 8) {
    what = "radial-tangential takes 4, 5 or 8 coefficients";
  }
  if (what == nullptr) return true;
  return root.failAt(*d.node, d.path, std::to_string(n) + " given; " + what, StatusCode::kInvalidArgument);
}

bool checkCameraMatrix(Fields& root, const MatrixText& K) {
  if (K.rows != 3 || K.cols != 3) {
    return root.failAt(*K.node, K.path,
                       std::to_string(K.rows) + " x " + std::to_string(K.cols) + ", expected 3 x 3",
                       StatusCode::kInvalidArgument);
  }
  char text[96];
  static constexpr const char* kFocalNames[2] = {"fx (data[0])", "fy (data[4])"};
  for (int j = 0; j < 2; ++j) {
    const int i = j == 0 ? 0 : 4;
    if (!(K.data[i] > 0.0)) {
      std::snprintf(text, sizeof text, "%s = %g must be positive", kFocalNames[j], K.data[i]);
      return root.failAt(*K.items[i], K.path, text, StatusCode::kInvalidArgument);
    }
  }
  if (std::abs(K.data[1]) > 1e-9 * K.data[0]) {
    std::snprintf(text, sizeof text, "skew (data[1]) = %g is not supported (must be 0)", K.data[1]);
    return root.failAt(*K.items[1], K.path, text, StatusCode::kInvalidArgument);
  }
  if (K.data[3] != 0.0 || K.data[6] != 0.0 || K.data[7] != 0.0 || K.data[8] != 1.0) {
    return root.failAt(*K.items[3], K.path,
                       "expected [fx 0 cx; 0 fy cy; 0 0 1] (data[3], data[6], data[7] = 0 and data[8] = 1)",
                       StatusCode::kInvalidArgument);
  }
  return true;
}

/// Largest distortion coefficient magnitude taken: calibrations, rational ones included, stay far below.
constexpr double kMaxCoefficient = 1e6;
/// Largest focal length taken, pixels.
constexpr double kMaxFocal = 1e7;

/// Refuses values no calibration has: a coefficient or a focal length beyond the bounds above.
bool checkPlausible(Fields& root, const MatrixText& K, const MatrixText& D, LensModel lens) {
  static constexpr const char* kRadTanNames[8] = {"k1", "k2", "p1", "p2", "k3", "k4", "k5", "k6"};
  static constexpr const char* kFisheyeNames[4] = {"k1", "k2", "k3", "k4"};
  char text[128];
  for (int j = 0; j < 2; ++j) {
    const int i = j == 0 ? 0 : 4;
    if (K.data[i] > kMaxFocal) {
      std::snprintf(text, sizeof text, "%s = %g is not a plausible focal length (at most %g pixels)",
                    j == 0 ? "fx" : "fy", K.data[i], kMaxFocal);
      return root.failAt(*K.items[i], K.path + ".data[" + std::to_string(i) + "]", text,
                         StatusCode::kInvalidArgument);
    }
  }
  for (int i = 0; i < D.count && i < 8; ++i) {
    if (std::abs(D.data[i]) > kMaxCoefficient) {
      std::snprintf(
          text, sizeof text, "%s = %g is not a plausible distortion coefficient (|value| at most %g)",
          lens == LensModel::kFisheye ? kFisheyeNames[i % 4] : kRadTanNames[i], D.data[i], kMaxCoefficient);
      return root.failAt(*D.items[i], D.path + ".data[" + std::to_string(i) + "]", text,
                         StatusCode::kInvalidArgument);
    }
  }
  return true;
}

/// The image size from the file or the caller.
bool readImageSize(Fields& root, const CalibrationOptions& options, int* width, int* height) {
  root.integer("image_width", 1, CameraModel::kMaxImageSide, width);
  root.integer("image_height", 1, CameraModel::kMaxImageSide, height);
  if (!root.ok()) return false;
  const bool has_width = root.has("image_width");
  if (has_width != root.has("image_height")) {
    return root.fail({},
                     std::string(has_width ? "image_height" : "image_width") + ": missing (" +
                         (has_width ? "image_width" : "image_height") + " is given)",
                     StatusCode::kNotFound);
  }
  const bool given = options.image_width > 0 && options.image_height > 0;
  if (!has_width) {
    if (given) {
      *width = options.image_width;
      *height = options.image_height;
      return true;
    }
    return root.fail({}, "image_width, image_height: missing (the file has no image size and none was given)",
                     StatusCode::kNotFound);
  }
  if (given && (*width != options.image_width || *height != options.image_height)) {
    return root.failAt(*root.value("image_width"), "image_width, image_height",
                       std::to_string(*width) + " x " + std::to_string(*height) +
                           " in the file, but the images are " + std::to_string(options.image_width) + " x " +
                           std::to_string(options.image_height),
                       StatusCode::kInvalidArgument);
  }
  return true;
}

}  // namespace

ParseError parseCameraCalibration(std::string_view text, CameraCalibration* out,
                                  const CalibrationOptions& options) {
  YamlNode tree;
  if (ParseError e = parseYaml(text, &tree); !e.ok()) return e;
  ParseError error;
  Fields root(&tree, "", &error);
  if (!root.present() && error.ok()) {
    root.fail({}, "empty: a calibration is a mapping with camera_matrix and distortion_coefficients");
  }
  MatrixText K;
  MatrixText D;
  LensModel lens = LensModel::kRadTan;
  std::string model_name;
  int width = 0, height = 0;
  std::string name;
  const bool read = root.ok() && readMatrix(root, "camera_matrix", 9, &K) && checkCameraMatrix(root, K) &&
                    readLensModel(root, &lens, &model_name) &&
                    readMatrix(root, "distortion_coefficients", kMaxDistortion, &D);
  if (!read) return error;
  if (D.count > 0 && D.rows != 1 && D.cols != 1) {
    root.failAt(*D.node, D.path,
                std::to_string(D.rows) + " x " + std::to_string(D.cols) + ", expected a row or column vector",
                StatusCode::kInvalidArgument);
    return error;
  }
  if (!checkCoefficientCount(root, D, lens, model_name) || !checkPlausible(root, K, D, lens) ||
      !readImageSize(root, options, &width, &height) || !root.text("camera_name", &name)) {
    return error;
  }

  CameraCalibration result;
  const std::span<const double> k(D.data, static_cast<std::size_t>(D.count));
  result.camera = lens == LensModel::kFisheye
                      ? CameraModel::fisheye(width, height, K.data[0], K.data[4], K.data[2], K.data[5], k)
                      : CameraModel::radTan(width, height, K.data[0], K.data[4], K.data[2], K.data[5], k);
  if (const Status s = result.camera.validate(); !s.ok()) {
    return ParseError::failure(s.code, 0, 0, {}, "%s",
                               s.detail != nullptr ? s.detail : statusMessage(s.code));
  }
  if (const DistortionInvertibility inv = checkDistortionInvertible(result.camera); !inv.ok) {
    root.failAt(*D.node, D.path, inv.text, StatusCode::kInvalidArgument);
    return error;
  }
  std::string_view head = text;
  if (head.substr(0, 3) == "\xEF\xBB\xBF") head.remove_prefix(3);
  const bool opencv = head.substr(0, 9) == "%YAML:1.0" || K.node->tag == "opencv-matrix";
  result.format = opencv ? CalibrationFormat::kOpenCvFileStorage : CalibrationFormat::kRosCameraInfo;
  const std::size_t n = std::min<std::size_t>(name.size(), CameraCalibration::kNameCapacity - 1);
  std::memcpy(result.camera_name, name.data(), n);
  result.camera_name[n] = '\0';
  *out = result;
  return ParseError::success();
}

}  // namespace fidpose
