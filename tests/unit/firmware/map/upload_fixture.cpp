// SPDX-License-Identifier: Apache-2.0
#include "upload_fixture.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include <sys/stat.h>
#include <unistd.h>

#include "firmware/map/map_store_files.hpp"
#include "firmware/map/upload_map.hpp"
#include "platform/crypto/hmac_sha256.hpp"
#include "platform/crypto/map_upload_signature.hpp"
#include "platform/lcm/fixed_encoder.hpp"
#include "platform/lcm/map_messages.hpp"
#include "platform/lcm/message_rules.hpp"

namespace fidpose::test {

std::string makeTempDir(const std::string& tag) {
  const std::string dir = "/tmp/fidpose_map_test_" + std::to_string(::getpid()) + "_" + tag;
  const std::string command = "rm -rf '" + dir + "'";
  if (std::system(command.c_str()) != 0) throw std::runtime_error("cannot empty " + dir);
  if (::mkdir(dir.c_str(), 0700) != 0) throw std::runtime_error("cannot create " + dir);
  return dir;
}

void makeKey(std::uint8_t fill, platform::HmacKey* key) {
  const std::vector<std::uint8_t> bytes(32, fill);
  if (!key->set(bytes).ok()) throw std::runtime_error("key refused");
}

std::string writeKeyFile(const std::string& dir, const std::string& name, std::uint8_t fill) {
  static const char kDigits[] = "0123456789abcdef";
  std::string hex;
  for (int i = 0; i < 32; ++i) {
    hex.push_back(kDigits[fill >> 4]);
    hex.push_back(kDigits[fill & 15]);
  }
  const std::string path = dir + "/" + name;
  std::ofstream(path) << "# test key\n" << hex << "\n";
  ::chmod(path.c_str(), 0600);
  return path;
}

map_upload_t makeUpload(int markers, int variant, std::int64_t sender_seq, std::int32_t version,
                        std::int32_t key_id, std::int32_t node_id) {
  map_upload_t upload{};
  upload.utime = 1700000000000000 + sender_seq;
  upload.sender_seq = sender_seq;
  upload.key_id = key_id;
  upload.node_id = node_id;
  upload.version = version;
  upload.num_markers = markers;
  upload.markers.resize(static_cast<std::size_t>(markers));
  for (int i = 0; i < markers; ++i) {
    map_marker_t& m = upload.markers[static_cast<std::size_t>(i)];
    m.id = i;
    m.kind = map_marker_t::KIND_DICTIONARY;
    m.dictionary = variant == 0 ? 11 : 20;  // DICT_6X6_1000, DICT_APRILTAG_36h11 (587 ids)
    m.side_m = (variant == 0 ? 0.05 : 0.08) + 0.001 * (i % 7);
    const double angle = 0.01 * (i % 200) + 0.5 * variant;  // below pi: w >= 0
    m.q_T_M_wxyz[0] = std::cos(0.5 * angle);
    m.q_T_M_wxyz[1] = 0.0;
    m.q_T_M_wxyz[2] = 0.0;
    m.q_T_M_wxyz[3] = std::sin(0.5 * angle);
    m.t_T_M_m[0] = 0.1 * i;
    m.t_T_M_m[1] = 0.05 * (i % 5) - 0.3 * variant;
    m.t_T_M_m[2] = 0.01 * variant;
    for (int k = 0; k < 36; ++k) m.cov_T_M[k] = 0.0;
    for (int d = 0; d < 6; ++d) m.cov_T_M[7 * d] = (d < 3 ? 1e-8 : 1e-6) * (1 + (i + variant) % 3);
    m.cov_T_M[1] = m.cov_T_M[6] = 2e-9;
  }
  return upload;
}

std::vector<std::uint8_t> encodeUnsigned(const map_upload_t& upload) {
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(upload.getEncodedSize()));
  if (!platform::encodeInto(upload, bytes).ok()) throw std::runtime_error("upload does not encode");
  return bytes;
}

std::vector<std::uint8_t> signUpload(const map_upload_t& upload, const platform::HmacKey& key) {
  std::vector<std::uint8_t> bytes = encodeUnsigned(upload);
  if (!platform::signMapUpload(key, bytes).ok()) throw std::runtime_error("upload does not sign");
  return bytes;
}

bool ackSignedWith(const map_ack_t& ack, const platform::HmacKey& key, std::int32_t key_id) {
  std::vector<std::uint8_t> bytes(platform::MessageRules<map_ack_t>::encodedSize());
  if (!platform::encodeInto(ack, bytes).ok()) return false;
  return ack.key_id == key_id && platform::verifyMapAck(key, bytes);
}

bool ackUnsigned(const map_ack_t& ack) {
  if (ack.key_id != 0) return false;
  for (const std::uint8_t b : ack.signature) {
    if (b != 0) return false;
  }
  return true;
}

bool ackDigestOf(const map_ack_t& ack, const std::vector<std::uint8_t>& bytes) {
  platform::Digest256 digest{};
  if (!platform::sha256(bytes, &digest)) return false;
  return std::equal(digest.begin(), digest.end(), std::begin(ack.upload_sha256));
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

StoredState loadStoredState(const std::string& store_path) {
  StoredState state;
  if (!state.map.init(1024).ok()) throw std::runtime_error("map init failed");
  node::MapStore store;
  store.init(store_path, nullptr);
  const node::StoredUploadCheck check = [](void*, std::span<const std::uint8_t> bytes) {
    platform::HmacKey key;
    makeKey(0x42, &key);
    return platform::verifyMapUpload(key, bytes);
  };
  node::MapStoreLoad load;
  std::string error;
  if (!store.load(check, nullptr, &load, &error).ok()) return state;
  state.found = true;
  state.generation = load.in_use.generation;
  state.upload_seq = load.in_use.upload_seq;
  state.floor = load.floors.floorOf(1);
  state.fell_back = load.fell_back;
  if (load.in_use.upload.empty()) return state;
  const std::span<const std::uint8_t> bytes(reinterpret_cast<const std::uint8_t*>(load.in_use.upload.data()),
                                            load.in_use.upload.size());
  map_upload_t upload;
  if (!platform::decodeChecked(bytes, bytes.size(), &upload).ok() ||
      !node::markerMapFromUpload(upload, &state.map).accepted()) {
    throw std::runtime_error("stored upload does not decode");
  }
  return state;
}

TestNode::TestNode(const std::string& dir, std::size_t max_markers) {
  config.store_path = dir + "/map.store";
  config.store_provision_auto = true;
  config.key_path = writeKeyFile(dir, "key.hex", 0x42);
  config.key_id = 1;
  config.node_id = 1;
  config.max_acks_per_s = 1000;
  config.max_markers = max_markers;
  if (!active.init(max_markers).ok()) throw std::runtime_error("map init failed");
}

Status TestNode::init() { return manager.init(config, &active, &version); }

map_ack_t TestNode::upload(const std::vector<std::uint8_t>& bytes) {
  map_ack_t ack{};
  if (!manager.handleUpload(bytes, &ack)) throw std::runtime_error("upload dropped by the rate limit");
  return ack;
}

bool forgedAcceptedAck(std::span<const std::uint8_t> upload, map_ack_t* ack) {
  platform::MapUploadHeader header;
  if (!platform::readMapUploadHeader(upload, &header)) return false;
  *ack = map_ack_t{};
  ack->sender_seq = header.sender_seq;
  ack->version = header.version;
  ack->accepted = 1;
  ack->active_version = header.version;
  ack->node_id = header.node_id;
  platform::Digest256 digest{};
  if (!platform::sha256(upload, &digest)) return false;
  std::copy(digest.begin(), digest.end(), std::begin(ack->upload_sha256));
  platform::setMapAckReasonText("accepted", ack);
  return true;
}

}  // namespace fidpose::test
