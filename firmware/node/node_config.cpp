// SPDX-License-Identifier: Apache-2.0
#include "firmware/node/node_config.hpp"

#include "dict/dictionary.hpp"
#include "platform/crypto/key_file.hpp"
#include "platform/files/text_file.hpp"
#include "platform/lcm/channels.hpp"
#include "text/fields.hpp"
#include "text/yaml.hpp"

namespace fidpose::node {

namespace {

constexpr int kMinSide = 16;
constexpr int kMaxSide = 8192;
constexpr int kMinBuffers = 2;
constexpr int kMaxBuffers = 32;
constexpr double kMaxFps = 1000.0;

void readV4l2(Fields f, platform::V4l2Config* c) {
  f.allowKeys({"device", "width", "height", "fps", "pixel_format", "buffers", "exposure_us", "gain",
               "sharpness", "reopen_interval_ms"});
  f.text("device", &c->device, true);
  f.integer("width", kMinSide, kMaxSide, &c->width);
  f.integer("height", kMinSide, kMaxSide, &c->height);
  f.number("fps", 0.0, kMaxFps, &c->fps);
  f.choice("pixel_format", {"", "GREY", "Y16", "Y10", "YUYV", "NV12"}, &c->pixel_format);
  f.integer("buffers", kMinBuffers, kMaxBuffers, &c->buffers);
  f.integer("exposure_us", -1, 10'000'000, &c->exposure_us);
  f.integer("gain", -1, 1'000'000, &c->gain);
  f.integer("sharpness", -1, 1'000'000, &c->sharpness);
  f.integer("reopen_interval_ms", 10, 60'000, &c->reopen_interval_ms);
}

void readLibcamera(Fields f, platform::LibcameraConfig* c) {
  f.allowKeys(
      {"camera_id", "width", "height", "fps", "pixel_format", "buffers", "sharpness", "reopen_interval_ms"});
  f.text("camera_id", &c->camera_id);
  f.integer("width", kMinSide, kMaxSide, &c->width);
  f.integer("height", kMinSide, kMaxSide, &c->height);
  f.number("fps", 0.0, kMaxFps, &c->fps);
  f.choice("pixel_format", {"", "R8", "YUV420", "NV12", "YUYV"}, &c->pixel_format);
  f.integer("buffers", kMinBuffers, kMaxBuffers, &c->buffers);
  f.number("sharpness", -1.0, 16.0, &c->sharpness);  // libcamera's range for controls::Sharpness
  f.integer("reopen_interval_ms", 10, 60'000, &c->reopen_interval_ms);
}

void readSim(Fields f, const std::string& base_dir, platform::SimSourceConfig* c) {
  f.allowKeys({"scene", "paced", "loop", "prerender_frames", "buffers"});
  f.path("scene", base_dir, &c->scene_path);
  f.boolean("paced", &c->paced);
  f.boolean("loop", &c->loop);
  f.integer("prerender_frames", 0, 100'000, &c->prerender_frames);
  f.integer("buffers", kMinBuffers, kMaxBuffers, &c->buffers);
}

void readLcmImage(Fields f, platform::LcmImageSourceConfig* c) {
  f.allowKeys({"channel", "max_width", "max_height", "buffers"});
  f.text("channel", &c->channel, true);
  f.integer("max_width", kMinSide, kMaxSide, &c->max_width);
  f.integer("max_height", kMinSide, kMaxSide, &c->max_height);
  f.integer("buffers", kMinBuffers, kMaxBuffers, &c->buffers);
}

void readCamera(Fields f, const std::string& base_dir, CameraSection* c) {
  f.allowKeys({"backend", "v4l2", "libcamera", "sim", "lcm"});
  f.require("backend");
  std::string backend;
  f.choice("backend", {"v4l2", "libcamera", "sim", "lcm"}, &backend);
  if (!f.ok()) return;
  if (backend == "v4l2") c->backend = CameraBackend::kV4l2;
  if (backend == "libcamera") c->backend = CameraBackend::kLibcamera;
  if (backend == "sim") c->backend = CameraBackend::kSim;
  if (backend == "lcm") c->backend = CameraBackend::kLcm;
  // Only the chosen backend's section is read; the others may be present (a file kept for several
  // cameras) but must still be mappings.
  switch (c->backend) {
    case CameraBackend::kV4l2: readV4l2(f.section("v4l2"), &c->v4l2); break;
    case CameraBackend::kLibcamera: readLibcamera(f.section("libcamera"), &c->libcamera); break;
    case CameraBackend::kSim: readSim(f.section("sim"), base_dir, &c->sim); break;
    case CameraBackend::kLcm: readLcmImage(f.section("lcm"), &c->lcm); break;
  }
}

void readDetector(Fields f, DetectorSection* d) {
  f.allowKeys({"dictionaries", "dots", "tone_gamma", "max_candidates", "max_markers"});
  if (const YamlNode* list = f.value("dictionaries"); list != nullptr && f.ok()) {
    if (!list->isSequence() || list->items.empty() || list->items.size() > kMaxDictionariesPerPass) {
      f.failAt(*list, f.pathOf("dictionaries"),
               "must be a list of 1 to " + std::to_string(kMaxDictionariesPerPass) + " dictionary names");
      return;
    }
    int count = 0;
    for (const YamlNode& item : list->items) {
      const Dictionary* dict = item.isScalar() ? findDictionary(item.text) : nullptr;
      if (dict == nullptr) {
        f.failAt(item, f.pathOf("dictionaries"),
                 "unknown dictionary '" + item.text +
                     "' (OpenCV's names, e.g. DICT_6X6_250, DICT_APRILTAG_36h11)");
        return;
      }
      for (int k = 0; k < count; ++k) {
        if (d->params.dictionaries[k] == dict->id) {
          f.failAt(item, f.pathOf("dictionaries"), "dictionary '" + item.text + "' listed twice");
          return;
        }
      }
      d->params.dictionaries[count++] = dict->id;
    }
    d->params.dictionary_count = count;
  }
  f.boolean("dots", &d->params.detect_dots);
  f.number("tone_gamma", 0.2, 5.0, &d->params.tone_gamma);
  f.integer("max_candidates", 1, 65'536, &d->max_candidates);
  f.integer("max_markers", 1, 1024, &d->max_markers);
}

// A key file: a path (resolved against the config's folder) or credential:NAME, kept as it is (resolved
// against $CREDENTIALS_DIRECTORY when the key is read, platform/crypto/key_file.hpp).
void readKeyPath(Fields* f, std::string_view key, const std::string& base_dir, std::string* out) {
  std::string raw;
  const bool present = f->has(key);
  f->text(key, &raw);
  if (!f->ok() || !present) return;
  const bool credential =
      raw.compare(0, platform::kCredentialPrefix.size(), platform::kCredentialPrefix) == 0;
  if (credential &&
      (raw.size() == platform::kCredentialPrefix.size() || raw.find('/') != std::string::npos)) {
    f->fail(key, "credential:NAME needs a credential name without '/' (systemd LoadCredential=NAME:PATH)");
    return;
  }
  *out = credential ? raw : resolvePath(base_dir, raw);
}

void readMap(Fields f, const std::string& base_dir, MapManagerConfig* m) {
  f.allowKeys({"initial", "store", "store_provision", "key", "key_id", "next_key", "next_key_id", "node_id",
               "max_markers", "max_acks_per_s"});
  f.path("initial", base_dir, &m->initial_map_path);
  f.path("store", base_dir, &m->store_path, true);
  std::string provision = m->store_provision_auto ? "auto" : "off";
  f.choice("store_provision", {"off", "auto"}, &provision);
  m->store_provision_auto = provision == "auto";
  readKeyPath(&f, "key", base_dir, &m->key_path);
  readKeyPath(&f, "next_key", base_dir, &m->next_key_path);
  int key_id = m->key_id;
  f.integer("key_id", 1, 2'147'483'647, &key_id);
  m->key_id = key_id;
  int next_key_id = m->next_key_id;
  f.integer("next_key_id", 1, 2'147'483'647, &next_key_id);
  m->next_key_id = next_key_id;
  if (f.ok() && !m->next_key_path.empty() && m->next_key_id == m->key_id) {
    f.fail("next_key_id", "must differ from key_id (" + std::to_string(m->key_id) + ")");
  }
  int node_id = m->node_id;
  f.integer("node_id", 1, 2'147'483'647, &node_id);
  m->node_id = node_id;
  int max_markers = static_cast<int>(m->max_markers);
  f.integer("max_markers", 1, 1024, &max_markers);
  m->max_markers = static_cast<std::size_t>(max_markers);
  f.integer("max_acks_per_s", 1, 1000, &m->max_acks_per_s);
}

void readLcm(Fields f, LcmSection* l) {
  f.allowKeys({"url", "prefix"});
  f.text("url", &l->url, true);
  if (f.ok() && f.has("url") && l->url.find("://") == std::string::npos) {
    f.fail("url", "must be an LCM provider URL such as udpm://239.255.76.67:7667?ttl=0");
  }
  f.text("prefix", &l->prefix);
  if (f.ok()) {
    const Status prefix = platform::validateChannelPrefix(l->prefix);
    if (!prefix.ok()) f.fail("prefix", prefix.detail != nullptr ? prefix.detail : "invalid channel prefix");
  }
}

void readTracking(Fields f, TrackerConfig* t) {
  f.allowKeys({"window_frames", "accel_psd", "angular_accel_psd", "max_coast_frames", "max_coast_s", "roi",
               "roi_margin_px", "max_iterations"});
  f.integer("window_frames", 1, 64, &t->window_frames);
  f.number("accel_psd", 0.0, 1e6, &t->accel_psd, true);
  f.number("angular_accel_psd", 0.0, 1e6, &t->angular_accel_psd, true);
  f.integer("max_coast_frames", 0, 10'000, &t->max_coast_frames);
  f.number("max_coast_s", 0.0, 3600.0, &t->max_coast_s);
  f.boolean("roi", &t->roi_search);
  f.number("roi_margin_px", 0.0, 4096.0, &t->roi_margin_px);
  f.integer("max_iterations", 1, 100, &t->max_iterations);
}

void readPipeline(Fields f, PipelineSection* p) {
  f.allowKeys({"ring_frames", "rt_priority", "cpu", "mlockall", "health_period_s", "thumbnail_period_s",
               "thumbnail_scale", "publish_detections", "timestamp_window_past_ms",
               "timestamp_window_future_ms"});
  f.integer("ring_frames", 1, kMaxBuffers - 2, &p->ring_frames);
  f.integer("rt_priority", 0, 99, &p->rt_priority);
  f.integer("cpu", -1, 1023, &p->cpu);
  f.boolean("mlockall", &p->mlockall);
  f.number("health_period_s", 0.1, 60.0, &p->health_period_s);
  f.number("thumbnail_period_s", 0.0, 3600.0, &p->thumbnail_period_s);
  f.integer("thumbnail_scale", 1, 64, &p->thumbnail_scale);
  f.integer("timestamp_window_past_ms", 0, 3'600'000, &p->timestamp_window_past_ms);
  f.integer("timestamp_window_future_ms", 0, 3'600'000, &p->timestamp_window_future_ms);
  f.boolean("publish_detections", &p->publish_detections);
}

}  // namespace

const char* cameraBackendName(CameraBackend backend) {
  switch (backend) {
    case CameraBackend::kV4l2: return "v4l2";
    case CameraBackend::kLibcamera: return "libcamera";
    case CameraBackend::kSim: return "sim";
    case CameraBackend::kLcm: return "lcm";
  }
  return "unknown";
}

int NodeConfig::captureBuffers() const {
  switch (camera.backend) {
    case CameraBackend::kV4l2: return camera.v4l2.buffers;
    case CameraBackend::kLibcamera: return camera.libcamera.buffers;
    case CameraBackend::kSim: return camera.sim.buffers;
    case CameraBackend::kLcm: return camera.lcm.buffers;
  }
  return 0;
}

ParseError parseNodeConfig(std::string_view text, const std::string& base_dir, NodeConfig* config) {
  // The first error, of the YAML or of a field.
  YamlNode root;
  ParseError first_error = parseYaml(text, &root);
  if (!first_error.ok()) return first_error;
  if (root.isNull())
    return ParseError::failure(StatusCode::kParseError, 0, 0, "",
                               "the config is empty (camera.backend is required)");
  NodeConfig c;
  Fields top(&root, "", &first_error);
  top.allowKeys({"camera", "calibration", "detector", "map", "lcm", "tracking", "pipeline"});
  top.require("camera");
  readCamera(top.section("camera"), base_dir, &c.camera);
  top.path("calibration", base_dir, &c.calibration_path);
  readDetector(top.section("detector"), &c.detector);
  readMap(top.section("map"), base_dir, &c.map);
  readLcm(top.section("lcm"), &c.lcm);
  readTracking(top.section("tracking"), &c.tracking);
  readPipeline(top.section("pipeline"), &c.pipeline);

  // Rules across sections.
  const bool sim = c.camera.backend == CameraBackend::kSim;
  if (top.ok() && !sim && c.calibration_path.empty()) {
    top.fail("calibration", std::string("required with camera.backend ") +
                                cameraBackendName(c.camera.backend) +
                                " (only the sim backend takes its scene's camera)");
  }
  if (top.ok() && !sim && c.map.initial_map_path.empty()) {
    Fields map = top.section("map");
    map.fail("initial", std::string("required with camera.backend ") + cameraBackendName(c.camera.backend) +
                            " (only the sim backend takes its scene's map)");
  }
  if (top.ok() && c.pipeline.ring_frames > c.captureBuffers() - 2) {
    // The capture thread holds the ring's frames, the one being processed and the one it is receiving, and
    // a source lends at most bufferCount() - 1 frames at once.
    Fields pipeline = top.section("pipeline");
    pipeline.fail("ring_frames", "must be at most camera." +
                                     std::string(cameraBackendName(c.camera.backend)) +
                                     ".buffers - 2 = " + std::to_string(c.captureBuffers() - 2));
  }
  if (top.ok() && c.detector.max_markers < c.tracking.max_markers)
    c.tracking.max_markers = c.detector.max_markers;
  if (!top.ok()) return first_error;
  *config = std::move(c);
  return ParseError::success();
}

bool loadNodeConfig(const std::string& path, NodeConfig* config, std::string* error) {
  std::string text;
  std::string read_error;
  if (!platform::readTextFile(path, &text, &read_error, 1u << 20)) {
    *error = read_error;
    return false;
  }
  const std::size_t slash = path.find_last_of('/');
  const std::string base_dir = slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
  const ParseError parsed = parseNodeConfig(text, base_dir, config);
  if (!parsed.ok()) {
    *error = "'" + path + "': " + parsed.message;
    return false;
  }
  return true;
}

}  // namespace fidpose::node
