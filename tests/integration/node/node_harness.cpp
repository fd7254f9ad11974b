// SPDX-License-Identifier: Apache-2.0
#include "node_harness.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <time.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <fstream>
#include <span>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "fidpose/map_upload_t.hpp"
#include "platform/lcm/fixed_encoder.hpp"
#include "platform/lcm/member_subscription.hpp"
#include "platform/lcm/message_rules.hpp"
#include "scenario/scenario_renderer.hpp"
#include "support/render_fixture.hpp"
#include "support/test_paths.hpp"
#include "tools/common/evaluation/lcm_log_truth.hpp"
#include "tools/common/pipeline/scene_output.hpp"

namespace fidpose::test {
namespace fs = std::filesystem;

std::string nodeBinary() {
  const char* other = std::getenv("FIDPOSE_TEST_NODE_BINARY");
  return other != nullptr && *other != '\0' ? std::string(other) : std::string(FIDPOSE_NODE_BINARY);
}

bool nodeTimed() {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  return false;
#else
  return nodeBinary() == FIDPOSE_NODE_BINARY;
#endif
}

fs::path nodeScratchDir(const std::string& name) {
  const fs::path dir = fs::path(FIDPOSE_NODE_SCRATCH_DIR) / std::to_string(::getpid()) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void writeKey(const fs::path& path) {
  std::ofstream(path) << "# fidpose map upload key of the node integration tests\n"
                         "00112233445566778899aabbccddeeff00112233445566778899aabbccddeeff\n";
  ::chmod(path.c_str(), 0600);
}

fs::path writeFastScene(const fs::path& dir) {
  std::string s = fidpose::test::shippedSceneText("mockup_rotation.yaml");
  const auto replace = [&](const std::string& a, const std::string& b) {
    const auto at = s.find(a);
    if (at == std::string::npos) throw std::runtime_error("scene: no '" + a + "'");
    s.replace(at, a.size(), b);
  };
  replace("motion_samples: 3", "motion_samples: 1");
  replace("supersample: 4", "supersample: 1");
  const fs::path out = dir / "scene.yaml";
  std::ofstream(out) << s;
  return out;
}

std::string simNodeConfig(const fs::path& dir, const fs::path& scene, const std::string& map_extra,
                          const std::string& store_provision) {
  const tools::LoopTruth truth = tools::LoopTruth::fromScene(scene.string());
  std::ofstream(dir / "initial.map.yaml") << tools::targetMapText(truth.scene()->targets[0]);
  return "camera:\n"
         "  backend: sim\n"
         "  sim: {scene: \"" +
         scene.string() +
         "\", paced: true, loop: true, prerender_frames: 0, buffers: 4}\n"
         "detector: {dictionaries: [DICT_6X6_250], dots: false, max_candidates: 1024, max_markers: 64}\n"
         "map: {initial: \"" +
         (dir / "initial.map.yaml").string() + "\", store: \"" + (dir / "map.store").string() +
         "\", store_provision: " + store_provision + ", key: \"" + (dir / "map.key").string() +
         "\", max_markers: 1024" + map_extra +
         "}\n"
         "lcm: {url: \"" +
         std::string(kTestLcmUrl) +
         "\", prefix: \"\"}\n"
         "tracking: {window_frames: 8}\n"
         "pipeline: {ring_frames: 2, health_period_s: 1.0}\n";
}

std::string lcmBenchConfig(const fs::path& dir, const fs::path& scene, int max_width, int max_height,
                           double health_period_s, const std::string& map_extra, const std::string& prefix,
                           const std::string& image_channel) {
  writeKey(dir / "map.key");
  const tools::LoopTruth truth = tools::LoopTruth::fromScene(scene.string());
  const SceneSpec& spec = *truth.scene();
  std::ofstream(dir / "camera.yaml") << tools::cameraFileText(spec.camera.pipeline_camera);
  std::ofstream(dir / "mockup.map.yaml") << tools::targetMapText(spec.targets[0]);
  std::ostringstream health;
  health << health_period_s;
  return "camera:\n"
         "  backend: lcm\n"
         "  lcm: {channel: " +
         image_channel + ", max_width: " + std::to_string(max_width) +
         ", max_height: " + std::to_string(max_height) +
         ", buffers: 4}\n"
         "calibration: \"" +
         (dir / "camera.yaml").string() +
         "\"\n"
         "detector: {dictionaries: [DICT_6X6_250], dots: false, max_candidates: 1024, max_markers: 64}\n"
         "map: {initial: \"" +
         (dir / "mockup.map.yaml").string() + "\", store: \"" + (dir / "map.store").string() +
         "\", store_provision: auto, key: \"" + (dir / "map.key").string() + "\", max_markers: 1024" +
         map_extra +
         "}\n"
         "lcm: {url: \"" +
         std::string(kTestLcmUrl) + "\", prefix: \"" + prefix +
         "\"}\n"
         "tracking: {window_frames: 8}\n"
         "pipeline: {ring_frames: 2, health_period_s: " +
         health.str() + "}\n";
}

std::string readText(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

namespace {

pid_t spawn(const std::vector<std::string>& argv, const fs::path& log) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      ::close(fd);
    }
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  if (pid < 0) throw std::runtime_error("fork failed");
  return pid;
}

int exitCode(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

template <typename Msg>
bool decodeInto(const lcm::ReceiveBuffer* rbuf, std::vector<Msg>* out) {
  Msg msg{};
  const std::span<const std::uint8_t> bytes(static_cast<const std::uint8_t*>(rbuf->data), rbuf->data_size);
  if (!platform::decodeChecked(bytes, platform::MessageRules<Msg>::encodedSize(), &msg).ok()) return false;
  out->push_back(msg);
  return true;
}

}  // namespace

NodeProcess::NodeProcess(const fs::path& dir, const std::string& config_yaml,
                         const std::vector<std::string>& extra_args)
    : log_path_(dir / "node.log") {
  const fs::path config = dir / "node.yaml";
  std::ofstream(config) << config_yaml;
  std::vector<std::string> argv = {nodeBinary(), "--config", config.string()};
  argv.insert(argv.end(), extra_args.begin(), extra_args.end());
  pid_ = spawn(argv, log_path_);
}

NodeProcess::~NodeProcess() {
  if (pid_ > 0) stop(std::chrono::milliseconds(2000));
}

bool NodeProcess::running() {
  if (pid_ <= 0) return false;
  int status = 0;
  const pid_t r = ::waitpid(pid_, &status, WNOHANG);
  if (r == pid_) {
    status_ = exitCode(status);
    pid_ = -1;
    return false;
  }
  return true;
}

int NodeProcess::stop(std::chrono::milliseconds grace, int sig) {
  if (!running()) return status_;
  ::kill(pid_, sig);
  const auto deadline = std::chrono::steady_clock::now() + grace;
  while (std::chrono::steady_clock::now() < deadline) {
    if (!running()) return status_;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return kill();
}

int NodeProcess::kill() {
  if (!running()) return status_;
  ::kill(pid_, SIGKILL);
  int status = 0;
  ::waitpid(pid_, &status, 0);
  pid_ = -1;
  status_ = exitCode(status);
  return status_;
}

std::string NodeProcess::log() const {
  std::ifstream in(log_path_);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

NodeListener::NodeListener(const std::string& prefix) : lcm_(kTestLcmUrl) {
  if (!lcm_.good()) throw std::runtime_error("cannot open LCM");
  if (!platform::makeChannelNames(prefix, &channels_).ok()) throw std::runtime_error("bad prefix");
  // Deeper than LCM's default 30 messages a subscription: the test may be busy while the node publishes.
  constexpr int kQueue = 10000;
  using platform::subscribeMember;
  if (subscribeMember<NodeListener, &NodeListener::onPose>(lcm_, channels_.pose, this, kQueue) == nullptr ||
      subscribeMember<NodeListener, &NodeListener::onHealth>(lcm_, channels_.health, this, kQueue) ==
          nullptr ||
      subscribeMember<NodeListener, &NodeListener::onAck>(lcm_, channels_.map_ack, this, kQueue) == nullptr ||
      subscribeMember<NodeListener, &NodeListener::onUpload>(lcm_, channels_.map_upload, this, kQueue) ==
          nullptr)
    throw std::runtime_error("cannot subscribe");
}

bool NodeListener::waitFor(const std::function<bool()>& done, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    lcm_.handleTimeout(50);
  }
  return true;
}

void NodeListener::publish(const std::string& channel, const std::vector<std::uint8_t>& bytes) {
  lcm_.publish(channel, bytes.data(), static_cast<unsigned>(bytes.size()));
}

void NodeListener::onPose(const lcm::ReceiveBuffer* rbuf, const std::string&) {
  if (!decodeInto(rbuf, &poses)) ++refused;
}
void NodeListener::onHealth(const lcm::ReceiveBuffer* rbuf, const std::string&) {
  if (!decodeInto(rbuf, &health)) ++refused;
}
void NodeListener::onAck(const lcm::ReceiveBuffer* rbuf, const std::string&) {
  if (!decodeInto(rbuf, &acks)) ++refused;
}
void NodeListener::onUpload(const lcm::ReceiveBuffer* rbuf, const std::string&) {
  const auto* p = static_cast<const std::uint8_t*>(rbuf->data);
  uploads.emplace_back(p, p + rbuf->data_size);
}

int runProgram(const std::vector<std::string>& argv, const fs::path& log) {
  const pid_t pid = spawn(argv, log);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return exitCode(status);
}

UploadRun uploadWith(const fs::path& dir, const fs::path& map, const std::vector<std::string>& args,
                     NodeListener* listener, const std::function<void()>& answer) {
  std::vector<std::string> argv = {FIDPOSE_CLI_BINARY, "map", "upload", map.string(), "--url", kTestLcmUrl};
  argv.insert(argv.end(), args.begin(), args.end());
  const fs::path log = dir / "upload.log";
  std::atomic<bool> done{false};
  UploadRun run;
  std::thread child([&] {
    run.rc = runProgram(argv, log);
    done = true;
  });
  while (!done) {
    listener->waitFor([] { return false; }, std::chrono::milliseconds(20));
    if (answer) answer();
  }
  child.join();
  run.output = readText(log);
  return run;
}

fs::path writeMap(const fs::path& dir, const fs::path& scene, int version) {
  const tools::LoopTruth truth = tools::LoopTruth::fromScene(scene.string());
  const std::string text = tools::targetMapText(truth.scene()->targets[0]);
  const fs::path path = dir / ("map_v" + std::to_string(version) + ".yaml");
  std::ofstream(path) << text;
  return path;
}

fidpose::image_t grayImageMessage(int width, int height) {
  fidpose::image_t image{};
  image.width = width;
  image.height = height;
  image.stride = width;
  image.pixel_format = fidpose::image_t::FORMAT_GRAY8;
  image.scale = 1;
  image.num_bytes = width * height;
  image.data.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0);
  return image;
}

std::vector<std::uint8_t> lyingImageMessage() {
  fidpose::image_t liar = grayImageMessage(64, 48);
  std::fill(liar.data.begin(), liar.data.end(), 0x80);
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(liar.getEncodedSize()));
  liar.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  bytes[36] = 7;  // pixel_format, after the fingerprint (8), utime, frame_seq (16) and three int32 (12)
  return bytes;
}

std::vector<std::uint8_t> fingerprintedJunkUpload(std::size_t size) {
  std::vector<std::uint8_t> junk(std::max<std::size_t>(size, 8), 0);
  const auto hash = static_cast<std::uint64_t>(map_upload_t::getHash());
  for (int i = 0; i < 8; ++i)
    junk[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(hash >> (56 - 8 * i));
  return junk;
}

std::int64_t monotonicUs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000 + ts.tv_nsec / 1000;
}

void paceFrame(std::chrono::steady_clock::time_point t0, int k) {
  std::this_thread::sleep_until(t0 + std::chrono::microseconds(33'333) * k);
}

BenchStream::BenchStream(const fs::path& dir, int frames, const std::string& map_extra) {
  scene_ = writeFastScene(dir);
  config_ = lcmBenchConfig(dir, scene_, 1280, 960, 0.5, map_extra);
  const tools::LoopTruth truth = tools::LoopTruth::fromScene(scene_.string());
  const SceneSpec& spec = *truth.scene();
  ScenarioRenderer renderer;
  if (!renderer.init(spec).ok()) throw std::runtime_error("bench stream: cannot render the scene");
  width_ = spec.camera.camera.width;
  height_ = spec.camera.camera.height;
  if (width_ > 1280 || height_ > 960)
    throw std::runtime_error("bench stream: the scene's frames are too large");
  for (int k = 0; k < frames; ++k) {
    std::vector<std::uint8_t> pixels(static_cast<std::size_t>(width_) * height_);
    if (!renderer.renderFrame(k).ok() ||
        !renderer.exposeFrame(0, ImageViewMut{pixels.data(), width_, height_, width_}).ok())
      throw std::runtime_error("bench stream: cannot render frame " + std::to_string(k));
    pixels_.push_back(std::move(pixels));
  }
  image_ = grayImageMessage(width_, height_);
  wire_.resize(static_cast<std::size_t>(width_) * height_ + 1024);
}

bool BenchStream::publish(lcm_t* lcm, std::int64_t seq, std::int64_t utime) {
  image_.data = pixels_[static_cast<std::size_t>(seq) % pixels_.size()];
  image_.frame_seq = seq;
  image_.utime = utime;
  const platform::EncodeResult r = platform::encodeInto(image_, std::span<std::uint8_t>(wire_));
  return r.ok() && lcm_publish(lcm, "FIDPOSE_IMAGE", wire_.data(), static_cast<unsigned>(r.size)) == 0;
}

int countOk(const std::vector<fidpose::pose_t>& poses) {
  int n = 0;
  for (const fidpose::pose_t& p : poses) n += p.status == fidpose::pose_t::STATUS_OK ? 1 : 0;
  return n;
}

}  // namespace fidpose::test
