// SPDX-License-Identifier: Apache-2.0
#include "camera/calibration_text.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "camera/yaml_subset.hpp"

namespace fidpose {

namespace {

constexpr int kMaxDistortion =
    16;  // read up to 16 so that 12 and 14 (thin prism, tilt) get their own message

/// A small matrix read from a `{rows, cols, [dt], data}` mapping, with the line of each element.
struct MatrixText {
  long long rows = 0;
  long long cols = 0;
  int count = 0;
  double data[kMaxDistortion] = {};
  int lines[kMaxDistortion] = {};
  int line = 0;  ///< line of the key
};

ReadError parseError(int line, const char* field, const char* what) {
  return ReadError::failure(StatusCode::kParseError, line, "%s: %s", field, what);
}

ReadError readSize(const YamlNode& node, const char* field, long long* value) {
  if (node.kind != YamlKind::kScalar || node.quoted || !parseYamlInteger(node.text, value)) {
    return ReadError::failure(StatusCode::kParseError, node.value_line, "%s: not an integer ('%.*s')", field,
                              static_cast<int>(node.text.size()), node.text.data());
  }
  return ReadError::success();
}

/// Reads matrix `key` of the root mapping into `m` (at most `capacity` elements).
ReadError readMatrix(const YamlDocument& doc, const char* key, int capacity, MatrixText* m) {
  const YamlNode* node = doc.find(doc.root(), key);
  if (node == nullptr) return ReadError::failure(StatusCode::kNotFound, 0, "%s: missing", key);
  m->line = node->line;
  if (node->kind != YamlKind::kMapping) {
    return parseError(node->line, key, "expected a matrix (a mapping with rows, cols and data)");
  }
  if (!node->tag.empty() && node->tag != "opencv-matrix") {
    return ReadError::failure(StatusCode::kParseError, node->line, "%s: unsupported tag '!!%.*s'", key,
                              static_cast<int>(node->tag.size()), node->tag.data());
  }
  const YamlNode* rows = nullptr;
  const YamlNode* cols = nullptr;
  const YamlNode* data = nullptr;
  for (const YamlNode* e = doc.firstChild(*node); e != nullptr; e = doc.nextSibling(*e)) {
    if (e->key == "rows") {
      rows = e;
    } else if (e->key == "cols") {
      cols = e;
    } else if (e->key == "data") {
      data = e;
    } else if (e->key == "dt") {
      if (e->kind != YamlKind::kScalar || !(e->text == "d" || e->text == "f")) {
        return ReadError::failure(StatusCode::kParseError, e->line,
                                  "%s.dt: unsupported element type '%.*s' (expected d or f)", key,
                                  static_cast<int>(e->text.size()), e->text.data());
      }
    } else {
      return ReadError::failure(StatusCode::kParseError, e->line,
                                "%s: unexpected key '%.*s' (a matrix has rows, cols, dt and data)", key,
                                static_cast<int>(e->key.size()), e->key.data());
    }
  }
  char field[64];
  for (const char* part : {"rows", "cols", "data"}) {
    const YamlNode* n = part[0] == 'r' ? rows : part[0] == 'c' ? cols : data;
    if (n == nullptr)
      return ReadError::failure(StatusCode::kNotFound, node->line, "%s.%s: missing", key, part);
  }
  std::snprintf(field, sizeof(field), "%s.rows", key);
  if (ReadError e = readSize(*rows, field, &m->rows); !e.ok()) return e;
  std::snprintf(field, sizeof(field), "%s.cols", key);
  if (ReadError e = readSize(*cols, field, &m->cols); !e.ok()) return e;
  if (m->rows < 0 || m->cols < 0 || m->rows > 1000 || m->cols > 1000) {
    return ReadError::failure(StatusCode::kParseError, rows->line,
                              "%s: rows %lld x cols %lld is out of range", key, m->rows, m->cols);
  }
  if (data->kind != YamlKind::kSequence) {
    return parseError(data->value_line, key, "data is not a sequence ([a, b, ...])");
  }
  YamlSequenceReader reader(doc, *data);
  YamlItem item;
  int count = 0;
  while (reader.next(&item)) {
    double v = 0.0;
    if (item.nested || item.quoted || !parseYamlNumber(item.text, &v)) {
      return ReadError::failure(StatusCode::kParseError, item.line, "%s.data[%d]: not a number ('%.*s')", key,
                                count, static_cast<int>(item.text.size()), item.text.data());
    }
    if (count < capacity) {
      m->data[count] = v;
      m->lines[count] = item.line;
    }
    ++count;
  }
  m->count = count;
  if (count != m->rows * m->cols) {
    return ReadError::failure(StatusCode::kParseError, data->value_line,
                              "%s.data: %d numbers, but rows x cols = %lld x %lld = %lld", key, count,
                              m->rows, m->cols, m->rows * m->cols);
  }
  if (count > capacity) {
    return ReadError::failure(StatusCode::kParseError, data->value_line, "%s: %lld x %lld is too large", key,
                              m->rows, m->cols);
  }
  return ReadError::success();
}

/// Reads the optional positive integer `key` of the root mapping; `*present` tells whether it was there.
ReadError readImageSide(const YamlDocument& doc, const char* key, int* value, bool* present) {
  const YamlNode* node = doc.find(doc.root(), key);
  *present = node != nullptr;
  if (node == nullptr) return ReadError::success();
  long long v = 0;
  if (ReadError e = readSize(*node, key, &v); !e.ok()) return e;
  if (v <= 0 || v > CameraModel::kMaxImageSide) {
    return ReadError::failure(StatusCode::kInvalidArgument, node->line, "%s: %lld is not in 1..%d", key, v,
                              CameraModel::kMaxImageSide);
  }
  *value = static_cast<int>(v);
  return ReadError::success();
}

/// Lens family and required coefficient counts from `distortion_model` / `fisheye_model`.
ReadError readLensModel(const YamlDocument& doc, LensModel* lens, const char** model_name) {
  *lens = LensModel::kRadTan;
  *model_name = nullptr;
  const YamlNode* model = doc.find(doc.root(), "distortion_model");
  if (model != nullptr) {
    if (model->kind != YamlKind::kScalar)
      return parseError(model->line, "distortion_model", "expected a name");
    const std::string_view name = model->text;
    if (name == "plumb_bob") {
      *model_name = "plumb_bob";
    } else if (name == "rational_polynomial") {
      *model_name = "rational_polynomial";
    } else if (name == "equidistant" || name == "fisheye") {
      *model_name = name == "fisheye" ? "fisheye" : "equidistant";
      *lens = LensModel::kFisheye;
    } else {
      return ReadError::failure(StatusCode::kInvalidArgument, model->line,
                                "distortion_model: '%.*s' is not supported (plumb_bob, rational_polynomial, "
                                "equidistant or fisheye)",
                                static_cast<int>(name.size()), name.data());
    }
  }
  const YamlNode* flag = doc.find(doc.root(), "fisheye_model");
  if (flag != nullptr) {
    long long v = 0;
    if (ReadError e = readSize(*flag, "fisheye_model", &v); !e.ok()) return e;
    if (v != 0 && v != 1) return parseError(flag->line, "fisheye_model", "expected 0 or 1");
    const LensModel from_flag = v == 1 ? LensModel::kFisheye : LensModel::kRadTan;
    if (model != nullptr && from_flag != *lens) {
      return ReadError::failure(StatusCode::kInvalidArgument, flag->line,
                                "fisheye_model: %lld contradicts distortion_model at line %d", v,
                                model->line);
    }
    *lens = from_flag;
  }
  return ReadError::success();
}

constexpr const char* kRadTanNames[8] = {"k1", "k2", "p1", "p2", "k3", "k4", "k5", "k6"};
constexpr const char* kFisheyeNames[4] = {"k1", "k2", "k3", "k4"};

ReadError checkCoefficientCount(const MatrixText& d, LensModel lens, const char* model_name) {
  const int n = d.count;
  const char* what = nullptr;
  if (model_name != nullptr && std::strcmp(model_name, "plumb_bob") == 0) {
    if (n != 0 && n != 4 && n != 5)
      what = "plumb_bob takes 5 coefficients (k1 k2 p1 p2 k3; 4 or none accepted)";
  } else if (model_name != nullptr && std::strcmp(model_name, "rational_polynomial") == 0) {
    if (n != 8) what = "rational_polynomial takes 8 coefficients (k1 k2 p1 p2 k3 k4 k5 k6)";
  } else if (lens == LensModel::kFisheye) {
    if (n != 4) what = "the fisheye model takes 4 coefficients (k1 k2 k3 k4)";
  } else if (n == 12 || n == 14) {
    what = "thin-prism and tilted-sensor models (12 or 14 coefficients) are not supported";
  } else if (n != 0 && n != 4 && n != 5 && n != 8) {
    what = "radial-tangential takes 4, 5 or 8 coefficients";
  }
  if (what != nullptr) {
    return ReadError::failure(StatusCode::kInvalidArgument, d.line, "distortion_coefficients: %d given; %s",
                              n, what);
  }
  return ReadError::success();
}

}  // namespace

ReadError parseCameraCalibration(std::string_view text, CameraCalibration* out,
                                 const CalibrationOptions& options) {
  YamlDocument doc;
  if (ReadError e = doc.parse(text); !e.ok()) return e;

  MatrixText K;
  if (ReadError e = readMatrix(doc, "camera_matrix", 9, &K); !e.ok()) return e;
  if (K.rows != 3 || K.cols != 3) {
    return ReadError::failure(StatusCode::kInvalidArgument, K.line,
                              "camera_matrix: %lld x %lld, expected 3 x 3", K.rows, K.cols);
  }
  for (int i = 0; i < 9; ++i) {
    if (!std::isfinite(K.data[i])) {
      return ReadError::failure(StatusCode::kInvalidArgument, K.lines[i],
                                "camera_matrix.data[%d]: not finite", i);
    }
  }
  static constexpr const char* kFocalNames[2] = {"fx (data[0])", "fy (data[4])"};
  for (int j = 0; j < 2; ++j) {
    const int i = j == 0 ? 0 : 4;
    if (!(K.data[i] > 0.0)) {
      return ReadError::failure(StatusCode::kInvalidArgument, K.lines[i],
                                "camera_matrix: %s = %g must be positive", kFocalNames[j], K.data[i]);
    }
  }
  if (std::abs(K.data[1]) > 1e-9 * K.data[0]) {
    return ReadError::failure(StatusCode::kInvalidArgument, K.lines[1],
                              "camera_matrix: skew (data[1]) = %g is not supported (must be 0)", K.data[1]);
  }
  if (K.data[3] != 0.0 || K.data[6] != 0.0 || K.data[7] != 0.0 || K.data[8] != 1.0) {
    return ReadError::failure(
        StatusCode::kInvalidArgument, K.lines[3],
        "camera_matrix: expected [fx 0 cx; 0 fy cy; 0 0 1] (data[3], data[6], data[7] = 0 "
        "and data[8] = 1)");
  }

  LensModel lens = LensModel::kRadTan;
  const char* model_name = nullptr;
  if (ReadError e = readLensModel(doc, &lens, &model_name); !e.ok()) return e;
  MatrixText D;
  if (ReadError e = readMatrix(doc, "distortion_coefficients", kMaxDistortion, &D); !e.ok()) return e;
  if (D.count > 0 && D.rows != 1 && D.cols != 1) {
    return ReadError::failure(StatusCode::kInvalidArgument, D.line,
                              "distortion_coefficients: %lld x %lld, expected a row or column vector", D.rows,
                              D.cols);
  }
  if (ReadError e = checkCoefficientCount(D, lens, model_name); !e.ok()) return e;
  for (int i = 0; i < D.count; ++i) {
    if (!std::isfinite(D.data[i])) {
      return ReadError::failure(StatusCode::kInvalidArgument, D.lines[i],
                                "distortion_coefficients.data[%d] (%s): not finite", i,
                                lens == LensModel::kFisheye ? kFisheyeNames[i] : kRadTanNames[i]);
    }
  }

  int width = 0, height = 0;
  bool has_width = false, has_height = false;
  if (ReadError e = readImageSide(doc, "image_width", &width, &has_width); !e.ok()) return e;
  if (ReadError e = readImageSide(doc, "image_height", &height, &has_height); !e.ok()) return e;
  if (has_width != has_height) {
    return ReadError::failure(StatusCode::kNotFound, 0, "%s: missing (%s is given)",
                              has_width ? "image_height" : "image_width",
                              has_width ? "image_width" : "image_height");
  }
  const bool given = options.image_width > 0 && options.image_height > 0;
  if (!has_width) {
    if (!given) {
      return ReadError::failure(
          StatusCode::kNotFound, 0,
          "image_width, image_height: missing (the file has no image size and none was given)");
    }
    width = options.image_width;
    height = options.image_height;
  } else if (given && (width != options.image_width || height != options.image_height)) {
    return ReadError::failure(StatusCode::kInvalidArgument, doc.find(doc.root(), "image_width")->line,
                              "image_width, image_height: %d x %d in the file, but the images are %d x %d",
                              width, height, options.image_width, options.image_height);
  }

  CameraCalibration result;
  const std::span<const double> k(D.data, static_cast<std::size_t>(D.count));
  result.camera = lens == LensModel::kFisheye
                      ? CameraModel::fisheye(width, height, K.data[0], K.data[4], K.data[2], K.data[5], k)
                      : CameraModel::radTan(width, height, K.data[0], K.data[4], K.data[2], K.data[5], k);
  if (const Status s = result.camera.validate(); !s.ok()) {
    return ReadError::failure(s.code, 0, "%s", s.detail != nullptr ? s.detail : statusMessage(s.code));
  }
  const YamlNode* tag_source = doc.find(doc.root(), "camera_matrix");
  std::string_view head = text;
  if (head.size() >= 3 && head.substr(0, 3) == "\xEF\xBB\xBF") head.remove_prefix(3);
  const bool opencv = head.substr(0, std::min<std::size_t>(head.size(), 9)) == "%YAML:1.0" ||
                      (tag_source != nullptr && tag_source->tag == "opencv-matrix");
  result.format = opencv ? CalibrationFormat::kOpenCvFileStorage : CalibrationFormat::kRosCameraInfo;
  if (const YamlNode* name = doc.find(doc.root(), "camera_name"); name != nullptr) {
    if (name->kind != YamlKind::kScalar) return parseError(name->line, "camera_name", "expected a name");
    const std::size_t n = std::min<std::size_t>(name->text.size(), CameraCalibration::kNameCapacity - 1);
    std::memcpy(result.camera_name, name->text.data(), n);
    result.camera_name[n] = '\0';
  }
  *out = result;
  return ReadError::success();
}

}  // namespace fidpose
