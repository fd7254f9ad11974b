// SPDX-License-Identifier: Apache-2.0
// A bounded hostile soak of the real fidpose-node, in a private network namespace. Node A (lcm camera
// backend, node id 1, a current and a next key) tracks valid frames at 30 Hz through a quiet phase and
// then a hostile one of the same length; node B (node id 2, the same key, channels of its own) waits
// beside it. In the hostile phase, about a thousand messages a second: junk and lying images; junk, lying,
// mis-signed and unknown-key uploads; replays of the uploads A took and of the one B took; forged acks
// answering every valid upload at once; frames stamped an hour ahead or behind, repeated, INT64_MAX and
// INT64_MIN; and meanwhile the ground's real `fidpose map upload` under the current key, then under the
// next (a rotation). It passes when health's fps and p99 latency stay within 10 % of the quiet phase's,
// nothing is accepted but the ground's two uploads, and every refusal is counted. Then A loses its store:
// it refuses to start until provisioned again, and after `--provision --seq-floor now` every captured
// upload is refused as a replay.
//
// FIDPOSE_SOAK_PHASE_S sets each phase's seconds (default 20); firmware/README.md gives the long command.
#include <catch2/catch.hpp>

#include <lcm/lcm.h>

#include <algorithm>
#include <atomic>
#include <climits>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <random>
#include <set>
#include <thread>

#include "node_harness.hpp"
#include "platform/crypto/map_upload_signature.hpp"
#include "platform/lcm/fixed_encoder.hpp"
#include "platform/lcm/map_messages.hpp"
#include "platform/lcm/message_rules.hpp"
#include "upload_fixture.hpp"

namespace fidpose::test {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

constexpr std::int64_t kAttackerSeq = 7;  // the sender_seq of every upload the attacker makes itself

int phaseSeconds() {
  const char* text = std::getenv("FIDPOSE_SOAK_PHASE_S");
  const int s = text != nullptr ? std::atoi(text) : 20;
  return std::clamp(s, 5, 24 * 3600);
}

/// Watches the upload channels of A and B like an attacker on the group: keeps a copy of every upload the
/// attacker did not make (the ground's, by their sequence) and answers each at once with forged
/// "accepted" acks, one unsigned and one signed with a guessed key.
class Tap {
 public:
  Tap(const platform::ChannelNames& a, const platform::ChannelNames& b) : a_(a), b_(b) {
    lcm_ = lcm_create(kTestLcmUrl);
    if (lcm_ == nullptr) throw std::runtime_error("tap: cannot open LCM");
    makeKey(0x11, &guessed_);
    lcm_subscribe(lcm_, a_.map_upload.c_str(), &Tap::onUpload, this);
    lcm_subscribe(lcm_, b_.map_upload.c_str(), &Tap::onUpload, this);
    thread_ = std::thread([this] {
      while (!stop_) lcm_handle_timeout(lcm_, 20);
    });
  }
  ~Tap() {
    stop_ = true;
    thread_.join();
    lcm_destroy(lcm_);
  }

  /// The ground's uploads seen on A's (true) or B's (false) channel, in order.
  std::vector<std::vector<std::uint8_t>> captured(bool for_a) {
    const std::lock_guard<std::mutex> lock(mutex_);
    return for_a ? for_a_ : for_b_;
  }
  int forgedAcks() const { return forged_.load(); }

 private:
  static void onUpload(const lcm_recv_buf_t* rbuf, const char* channel, void* user) {
    auto* self = static_cast<Tap*>(user);
    const std::span<const std::uint8_t> bytes(static_cast<const std::uint8_t*>(rbuf->data), rbuf->data_size);
    platform::MapUploadHeader header;
    // The attacker's own: lying headers (sequence 0), forgeries (kAttackerSeq), replays (seen before).
    if (!platform::readMapUploadHeader(bytes, &header) || header.sender_seq == 0 ||
        header.sender_seq == kAttackerSeq)
      return;
    const bool for_a = self->a_.map_upload == channel;
    {
      const std::lock_guard<std::mutex> lock(self->mutex_);
      const std::vector<std::uint8_t> copy(bytes.begin(), bytes.end());
      for (const auto* list : {&self->for_a_, &self->for_b_})
        if (std::find(list->begin(), list->end(), copy) != list->end()) return;
      (for_a ? self->for_a_ : self->for_b_).push_back(copy);
    }
    const std::string& ack_channel = for_a ? self->a_.map_ack : self->b_.map_ack;
    for (int signed_ack = 0; signed_ack < 2; ++signed_ack) {
      map_ack_t ack{};
      if (!forgedAcceptedAck(bytes, &ack)) return;
      if (signed_ack == 1 && !platform::signMapAck(self->guessed_, header.key_id, &ack).ok()) return;
      std::vector<std::uint8_t> wire(platform::MessageRules<map_ack_t>::encodedSize());
      if (!platform::encodeInto(ack, wire).ok()) return;
      lcm_publish(self->lcm_, ack_channel.c_str(), wire.data(), static_cast<unsigned>(wire.size()));
      ++self->forged_;
    }
  }

  platform::ChannelNames a_, b_;
  lcm_t* lcm_ = nullptr;
  platform::HmacKey guessed_;
  std::mutex mutex_;
  std::vector<std::vector<std::uint8_t>> for_a_, for_b_;
  std::atomic<int> forged_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

/// What the attacker sent in the hostile phase, by kind.
struct AttackCounts {
  std::atomic<int> image_junk{0};
  std::atomic<int> upload_junk{0};    ///< refused before the HMAC (no fingerprint, lying count)
  std::atomic<int> upload_forged{0};  ///< well formed, wrong key or unknown key id
  std::atomic<int> replays{0};        ///< of the ground's uploads to A
  std::atomic<int> cross_node{0};     ///< of B's upload, sent to A
  std::atomic<int> failures{0};       ///< lcm_publish errors
  [[nodiscard]] int uploadsToA() const {
    return upload_junk.load() + upload_forged.load() + replays.load() + cross_node.load();
  }
};

/// About one message a millisecond until `stop`: junk and lying images, junk and lying uploads, uploads
/// mis-signed or under an unknown key id, and replays of what `tap` captured (A's to A, B's to A).
void attack(lcm_t* lcm, const platform::ChannelNames& a, Tap* tap, const std::atomic<bool>& stop,
            AttackCounts* counts) {
  std::mt19937 rng(23);
  std::vector<std::uint8_t> junk(256);
  const std::vector<std::uint8_t> lying_image = lyingImageMessage();
  const std::vector<std::uint8_t> lying_upload = fingerprintedJunkUpload();
  platform::HmacKey wrong;
  makeKey(0x11, &wrong);
  platform::HmacKey right;
  makeKey(0x42, &right);
  const std::vector<std::uint8_t> mis_signed = signUpload(makeUpload(4, 0, kAttackerSeq, 50, 1, 1), wrong);
  const std::vector<std::uint8_t> unknown_key = signUpload(makeUpload(4, 0, kAttackerSeq, 51, 9, 1), right);
  const auto send = [&](const std::string& channel, const std::uint8_t* data, std::size_t n) {
    if (lcm_publish(lcm, channel.c_str(), data, static_cast<unsigned>(n)) != 0) ++counts->failures;
  };
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::vector<std::uint8_t>> from_a, from_b;
  for (std::int64_t tick = 0; !stop; ++tick) {
    std::this_thread::sleep_until(t0 + std::chrono::milliseconds(tick));
    if (tick % 200 == 0) {
      from_a = tap->captured(true);
      from_b = tap->captured(false);
    }
    const std::size_t n = 1 + rng() % junk.size();
    switch (tick % 10) {
      case 0:
      case 1:
      case 2:
        for (std::size_t i = 0; i < n; ++i) junk[i] = static_cast<std::uint8_t>(rng());
        send("FIDPOSE_IMAGE", junk.data(), n);
        ++counts->image_junk;
        break;
      case 3:
        send("FIDPOSE_IMAGE", lying_image.data(), lying_image.size());
        ++counts->image_junk;
        break;
      case 4:
        for (std::size_t i = 0; i < n; ++i) junk[i] = static_cast<std::uint8_t>(rng());
        send(a.map_upload, junk.data(), n);
        ++counts->upload_junk;
        break;
      case 5:
        send(a.map_upload, lying_upload.data(), lying_upload.size());
        ++counts->upload_junk;
        break;
      case 6:
        send(a.map_upload, mis_signed.data(), mis_signed.size());
        ++counts->upload_forged;
        break;
      case 7:
        send(a.map_upload, unknown_key.data(), unknown_key.size());
        ++counts->upload_forged;
        break;
      case 8:
        if (!from_a.empty()) {
          const auto& bytes = from_a[static_cast<std::size_t>(tick / 10) % from_a.size()];
          send(a.map_upload, bytes.data(), bytes.size());
          ++counts->replays;
        }
        break;
      case 9:
        if (!from_b.empty()) {
          send(a.map_upload, from_b.front().data(), from_b.front().size());
          ++counts->cross_node;
        }
        break;
    }
  }
}

/// A stamp fault every 45 frames of the hostile phase, cycling through these.
enum class Stamp { kValid, kPlusHour, kMinusHour, kRepeated, kMax, kMin };

Stamp hostileStamp(int k) {
  const int cycle = k / 45;
  const int at = k % 45;
  if (at >= 3) return Stamp::kValid;
  switch (cycle % 5) {
    case 0: return at == 0 ? Stamp::kPlusHour : Stamp::kValid;
    case 1: return at == 0 ? Stamp::kMinusHour : Stamp::kValid;
    case 2: return Stamp::kRepeated;  // three frames with one stamp
    case 3: return at == 0 ? Stamp::kMax : Stamp::kValid;
    default: return at == 0 ? Stamp::kMin : Stamp::kValid;
  }
}

/// Health over one phase: mean fps and the median of the windows' p99 latency, from the messages whose
/// window lies inside the phase (the first two after its start are skipped: they straddle it).
struct PhaseHealth {
  double fps = 0.0;
  double p99_us = 0.0;
  int windows = 0;
};

PhaseHealth phaseHealth(const std::vector<fidpose::health_t>& health, std::size_t begin, std::size_t end) {
  PhaseHealth out;
  std::vector<double> p99;
  double fps_sum = 0.0;
  for (std::size_t i = begin + 2; i < end; ++i) {
    fps_sum += health[i].fps;
    p99.push_back(health[i].latency_p99_us);
  }
  out.windows = static_cast<int>(p99.size());
  if (p99.empty()) return out;
  out.fps = fps_sum / static_cast<double>(p99.size());
  std::nth_element(p99.begin(), p99.begin() + static_cast<std::ptrdiff_t>(p99.size() / 2), p99.end());
  out.p99_us = p99[p99.size() / 2];
  return out;
}

struct StreamCounts {
  int restamps = 0;  ///< +1 h, -1 h, INT64_MAX, INT64_MIN frames sent
  int repeated = 0;  ///< frames sent with a repeated stamp
};

/// Publishes `frames` frames at 30 Hz from `first_seq`, with stamp faults when `hostile`.
void streamFrames(BenchStream* stream, lcm_t* lcm, std::int64_t first_seq, int frames, bool hostile,
                  StreamCounts* counts, std::atomic<int>* failures) {
  const auto t0 = std::chrono::steady_clock::now();
  std::int64_t repeated_us = 0;
  for (int k = 0; k < frames; ++k) {
    paceFrame(t0, k);
    const std::int64_t now_us = monotonicUs();
    std::int64_t utime = now_us;
    const Stamp stamp = hostile ? hostileStamp(k) : Stamp::kValid;
    switch (stamp) {
      case Stamp::kValid: break;
      case Stamp::kPlusHour: utime = now_us + 3'600'000'000; break;
      case Stamp::kMinusHour: utime = now_us - 3'600'000'000; break;
      case Stamp::kRepeated:
        if (k % 45 == 0) repeated_us = now_us;
        utime = repeated_us;
        break;
      case Stamp::kMax: utime = INT64_MAX; break;
      case Stamp::kMin: utime = INT64_MIN; break;
    }
    if (stamp == Stamp::kRepeated) ++counts->repeated;
    if (stamp != Stamp::kValid && stamp != Stamp::kRepeated) ++counts->restamps;
    if (!stream->publish(lcm, first_seq + k, utime)) ++*failures;
  }
}

/// OK poses among frames [first, first + count) whose stamp was valid.
int trackedOk(const std::vector<fidpose::pose_t>& poses, std::int64_t first, int count, bool hostile) {
  std::set<std::int64_t> ok;
  for (const fidpose::pose_t& p : poses) {
    const std::int64_t k = p.frame_seq - first;
    if (p.status != fidpose::pose_t::STATUS_OK || k < 0 || k >= count) continue;
    if (hostile && hostileStamp(static_cast<int>(k)) != Stamp::kValid) continue;
    ok.insert(p.frame_seq);
  }
  return static_cast<int>(ok.size());
}

int validFrames(int count, bool hostile) {
  int n = 0;
  for (int k = 0; k < count; ++k) n += !hostile || hostileStamp(k) == Stamp::kValid ? 1 : 0;
  return n;
}

std::string provisionOff(std::string config) {
  const std::string automatic = "store_provision: auto";
  config.replace(config.find(automatic), automatic.size(), "store_provision: off");
  return config;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace

TEST_CASE("a hostile soak: floods, time jumps, forged acks, replays and a key rotation", "[node][soak]") {
  const int phase_s = phaseSeconds();
  const int frames = 30 * phase_s;
  const fs::path dir = nodeScratchDir("soak_a");
  const fs::path dir_b = nodeScratchDir("soak_b");
  const fs::path next_key = writeKeyFile(dir.string(), "next.key", 0x77);
  BenchStream stream(dir, 60, ", next_key: \"" + next_key.string() + "\", next_key_id: 2");
  const fs::path key = writeKeyFile(dir.string(), "map.key", 0x42);  // replaces the bench's key
  const std::string config_a = provisionOff(stream.config());
  std::ofstream(dir / "node.yaml") << config_a;
  REQUIRE(
      runProgram({nodeBinary(), "--config", (dir / "node.yaml").string(), "--provision", "--seq-floor", "0"},
                 dir / "provision.log") == 0);
  const std::string config_b = lcmBenchConfig(dir_b, stream.scene(), 1280, 960, 0.5, ", node_id: 2", "SOAKB",
                                              "SOAKB_IMAGE");  // no frames come on that channel
  writeKeyFile(dir_b.string(), "map.key", 0x42);

  NodeListener listener;  // A's channels
  NodeListener listener_b("SOAKB");
  platform::ChannelNames channels_b;
  REQUIRE(platform::makeChannelNames("SOAKB", &channels_b).ok());
  NodeProcess node(dir, config_a);
  NodeProcess node_b(dir_b, config_b);
  const bool a_up = listener.waitFor([&] { return !listener.health.empty(); }, 60s);
  const bool b_up = listener_b.waitFor([&] { return !listener_b.health.empty(); }, 60s);
  INFO("node A at start: " << node.log() << "\nnode B at start: " << node_b.log());
  REQUIRE(a_up);
  REQUIRE(b_up);
  Tap tap(listener.channels(), channels_b);
  lcm_t* sender = lcm_create(kTestLcmUrl);
  REQUIRE(sender != nullptr);

  // B takes a map of its own, which the attacker will replay to A.
  const UploadRun for_b = uploadWith(
      dir_b, writeMap(dir_b, stream.scene(), 2),
      {"--key", key.string(), "--prefix", "SOAKB", "--node", "2", "--map-version", "2", "--timeout", "5"},
      &listener_b);
  INFO("upload to B: " << for_b.output << "\nnode B: " << node_b.log());
  REQUIRE(for_b.rc == 0);
  REQUIRE(listener.waitFor([&] { return !tap.captured(false).empty(); }, 5s));

  std::atomic<int> stream_failures{0};
  StreamCounts quiet_counts, hostile_counts;
  // A short warm-up, then the quiet phase.
  streamFrames(&stream, sender, 0, 60, false, &quiet_counts, &stream_failures);
  listener.waitFor([] { return false; }, 500ms);
  const std::int64_t quiet_first = 60;
  const std::size_t quiet_begin = listener.health.size();
  {
    std::atomic<bool> sent{false};
    std::thread publisher([&] {
      streamFrames(&stream, sender, quiet_first, frames, false, &quiet_counts, &stream_failures);
      sent = true;
    });
    listener.waitFor([&] { return sent.load(); }, std::chrono::seconds(phase_s + 30));
    publisher.join();
  }
  const std::size_t quiet_end = listener.health.size();

  // The hostile phase: the same stream with stamp faults, the attacker, and the ground's two uploads.
  const std::int64_t hostile_first = quiet_first + frames;
  AttackCounts attack_counts;
  UploadRun current, rotated;
  const std::size_t hostile_begin = listener.health.size();
  {
    std::atomic<bool> sent{false};
    std::atomic<bool> stop_attack{false};
    std::thread publisher([&] {
      streamFrames(&stream, sender, hostile_first, frames, true, &hostile_counts, &stream_failures);
      sent = true;
    });
    lcm_t* attacker = lcm_create(kTestLcmUrl);
    REQUIRE(attacker != nullptr);
    std::thread attacker_thread(
        [&] { attack(attacker, listener.channels(), &tap, stop_attack, &attack_counts); });
    const auto start = std::chrono::steady_clock::now();
    listener.waitFor([] { return false; }, std::chrono::seconds(phase_s) / 4);
    // The ground's upload under the current key (its sequence: wall-clock microseconds), then the next key's
    // with a sequence of its own, far below.
    current = uploadWith(dir, writeMap(dir, stream.scene(), 2),
                         {"--key", key.string(), "--map-version", "2", "--timeout", "5"}, &listener);
    rotated = uploadWith(
        dir, writeMap(dir, stream.scene(), 3),
        {"--key", next_key.string(), "--key-id", "2", "--seq", "5", "--map-version", "3", "--timeout", "5"},
        &listener);
    listener.waitFor([&] { return sent.load(); },
                     std::chrono::duration_cast<std::chrono::milliseconds>(
                         std::chrono::seconds(phase_s + 30) - (std::chrono::steady_clock::now() - start)));
    stop_attack = true;
    attacker_thread.join();
    publisher.join();
    lcm_destroy(attacker);
  }
  const std::size_t hostile_end = listener.health.size();
  CHECK(stream_failures == 0);
  CHECK(attack_counts.failures == 0);

  // The totals: a health message after the last frame and after the last refusal's ack.
  const std::int64_t last_seq = hostile_first + frames - 1;
  const auto refusal_acks = [&] {
    int n = 0;
    for (const map_ack_t& a : listener.acks) n += a.accepted == 0 ? 1 : 0;
    return n;
  };
  listener.waitFor(
      [&] {
        if (listener.health.size() <= hostile_end + 1) return false;
        const fidpose::health_t& h = listener.health.back();
        return h.frames_processed >= last_seq - 60 &&
               refusal_acks() + h.map_uploads_dropped == h.map_uploads_rejected;
      },
      15s);
  INFO("node A: " << node.log());
  INFO("ground, current key: " << current.output);
  INFO("ground, next key: " << rotated.output);
  const fidpose::health_t h = listener.health.back();

  // Performance: health's fps and p99 latency within 10 % of the quiet phase.
  const PhaseHealth quiet = phaseHealth(listener.health, quiet_begin, quiet_end);
  const PhaseHealth hostile = phaseHealth(listener.health, hostile_begin, hostile_end);
  const int quiet_ok = trackedOk(listener.poses, quiet_first, frames, false);
  const int hostile_ok = trackedOk(listener.poses, hostile_first, frames, true);
  const int hostile_valid = validFrames(frames, true);
  WARN("soak " << phase_s << " s a phase. quiet: fps " << quiet.fps << ", p99 " << quiet.p99_us << " us ("
               << quiet.windows << " windows), " << quiet_ok << " of " << frames << " tracked. hostile: fps "
               << hostile.fps << ", p99 " << hostile.p99_us << " us (" << hostile.windows << " windows), "
               << hostile_ok << " of " << hostile_valid << " valid frames tracked; sent "
               << attack_counts.image_junk << " junk images, " << attack_counts.uploadsToA()
               << " hostile uploads (" << attack_counts.replays << " replays, " << attack_counts.cross_node
               << " from B), " << tap.forgedAcks() << " forged acks, " << hostile_counts.restamps
               << " restamps, " << hostile_counts.repeated << " repeated stamps. health: images refused "
               << h.images_refused << ", uploads rejected " << h.map_uploads_rejected << " (unanswered "
               << h.map_uploads_dropped << "), accepted " << h.map_uploads_accepted << ", restamped "
               << h.frames_restamped << ", tracker resets " << h.tracker_resets);
  REQUIRE(quiet.windows >= 2 * phase_s - 4);
  REQUIRE(hostile.windows >= 2 * phase_s - 4);
  if (nodeTimed()) {
    // An optimised node of this build. (Under a sanitizer the node cannot keep 30 Hz on a small machine
    // even in the quiet phase: there the timing is reported above and the rest is checked.) The wall-clock
    // bounds, fps and latency within 10 % of the quiet phase, are checked when asked for
    // (FIDPOSE_SOAK_TIMED=1, the long soak of firmware/README.md): the default suite asserts no times, and
    // other work on the machine moves the hostile phase's p99 more than the attack does.
    const char* timed = std::getenv("FIDPOSE_SOAK_TIMED");
    if (timed != nullptr && std::string(timed) == "1") {
      CHECK(hostile.fps >= 0.9 * quiet.fps);
      CHECK(hostile.p99_us <= 1.1 * quiet.p99_us);
    }
    CHECK(quiet_ok >= frames * 95 / 100);
    CHECK(hostile_ok * frames >= quiet_ok * hostile_valid * 95 / 100);
  } else {
    CHECK(hostile_ok > 0);
  }

  // Nothing accepted but the ground's two uploads, and the tool took only the node's acks.
  CHECK(current.rc == 0);
  CHECK(rotated.rc == 0);
  CHECK(contains(current.output, "accepted: map version 2"));
  CHECK(contains(rotated.output, "accepted: map version 3"));
  CHECK(contains(current.output + rotated.output, "ignored an unauthenticated ack"));
  CHECK(h.map_uploads_accepted == 2);
  CHECK(h.map_version == 3);
  CHECK(tap.forgedAcks() >= 4);
  std::set<std::int32_t> versions;
  for (const fidpose::pose_t& p : listener.poses) versions.insert(p.map_version);
  CHECK(versions.count(50) == 0);
  CHECK(versions.count(51) == 0);
  CHECK(*versions.rbegin() == 3);
  CHECK(listener.poses.back().map_version == 3);
  platform::HmacKey current_key, next;
  makeKey(0x42, &current_key);
  makeKey(0x77, &next);
  int accepted_acks = 0;
  for (const map_ack_t& a : listener.acks)
    accepted_acks +=
        a.accepted == 1 && (ackSignedWith(a, current_key, 1) || ackSignedWith(a, next, 2)) ? 1 : 0;
  CHECK(accepted_acks == 2);

  // Every refusal counted: answered or not, and what LCM let through of what was sent.
  CHECK(refusal_acks() + h.map_uploads_dropped == h.map_uploads_rejected);
  CHECK(h.map_uploads_rejected <= attack_counts.uploadsToA());
  CHECK(h.images_refused <= attack_counts.image_junk);
  // A reset comes from a frame not after the newest tracked: a repeated stamp, or the frame after a
  // restamped one (restamped to its receive time, which a node that falls behind takes late enough to be
  // after the next frame's own stamp).
  CHECK(h.tracker_resets <= hostile_counts.repeated + hostile_counts.restamps);
  if (nodeTimed()) {
    // A node that keeps up sees most of what LCM carries, and gets every frame within the stamp window. (A
    // sanitizer build's node falls behind: LCM drops junk from its full queues before the node reads it,
    // and frames that arrive more than a second after their stamp are restamped.)
    CHECK(h.map_uploads_rejected >= attack_counts.uploadsToA() / 2);
    CHECK(h.images_refused >= attack_counts.image_junk / 2);
    CHECK(h.frames_restamped <= hostile_counts.restamps);
    CHECK(h.frames_restamped >= hostile_counts.restamps / 2);
    CHECK(h.tracker_resets >= 1);
  }
  CHECK(attack_counts.replays > 0);
  CHECK(attack_counts.cross_node > 0);
  // B was not disturbed: it took its own map and nothing else.
  listener_b.health.clear();
  REQUIRE(listener_b.waitFor([&] { return !listener_b.health.empty(); }, 5s));
  CHECK(listener_b.health.back().map_uploads_accepted == 1);
  CHECK(listener_b.health.back().map_uploads_rejected == 0);  // (its map waits for a frame to be swapped in)
  CHECK(node_b.stop() == 0);
  CHECK(node.stop() == 0);

  // The store lost: A refuses to start until provisioned, and then every captured upload is a replay.
  const std::vector<std::vector<std::uint8_t>> captured_a = tap.captured(true);
  const std::vector<std::vector<std::uint8_t>> captured_b = tap.captured(false);
  REQUIRE(captured_a.size() == 2);
  REQUIRE(captured_b.size() == 1);
  fs::remove(dir / "map.store.a");
  fs::remove(dir / "map.store.b");
  const std::string node_yaml = (dir / "node.yaml").string();
  CHECK(runProgram({nodeBinary(), "--config", node_yaml, "--frames", "1"}, dir / "refused.log") == 1);
  CHECK(contains(readText(dir / "refused.log"), "is not provisioned"));
  REQUIRE(runProgram({nodeBinary(), "--config", node_yaml, "--provision", "--seq-floor", "now"},
                     dir / "provision.log") == 0);
  listener.waitFor([] { return false; }, 300ms);  // what the stopped node sent is still queued: drained
  listener.health.clear();
  listener.acks.clear();
  NodeProcess again(dir, config_a);
  REQUIRE(listener.waitFor([&] { return !listener.health.empty(); }, 60s));
  std::vector<std::vector<std::uint8_t>> replays = captured_a;
  replays.push_back(captured_b.front());
  std::vector<std::int8_t> reasons;
  for (const std::vector<std::uint8_t>& bytes : replays) {
    const std::size_t before = listener.acks.size();
    listener.publish(listener.channels().map_upload, bytes);
    listener.waitFor([&] { return listener.acks.size() > before; }, 5s);
    if (listener.acks.size() > before) reasons.push_back(listener.acks.back().reason);
  }
  INFO("node A restarted: " << again.log());
  CHECK(reasons == std::vector<std::int8_t>{map_ack_t::REASON_STALE_SEQUENCE,
                                            map_ack_t::REASON_STALE_SEQUENCE, map_ack_t::REASON_WRONG_NODE});
  listener.health.clear();
  REQUIRE(listener.waitFor([&] { return !listener.health.empty(); }, 5s));
  CHECK(listener.health.back().map_uploads_accepted == 0);
  CHECK(listener.health.back().map_uploads_rejected == 3);
  CHECK(listener.health.back().map_version != 2);
  CHECK(listener.health.back().map_version != 3);
  lcm_destroy(sender);
  CHECK(again.stop() == 0);
}

}  // namespace fidpose::test
