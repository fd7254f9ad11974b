// SPDX-License-Identifier: Apache-2.0
// Writes the generated part of the fuzz targets' seed corpora (tests/fuzz/corpus/<target>/): valid
// examples of each binary input made with the project's own encoders, and a few hostile ones. The text
// seeds copied from the tree's configs are added by make_seeds.sh, which runs this program.
//
//   fuzz_make_seeds <corpus folder>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "dict/dictionary.hpp"
#include "firmware/map/map_store.hpp"
#include "map/grid_board.hpp"
#include "map/map_yaml.hpp"
#include "platform/lcm/fixed_encoder.hpp"
#include "platform/lcm/map_messages.hpp"
#include "platform/lcm/message_rules.hpp"

namespace {

using Bytes = std::vector<std::uint8_t>;
namespace fs = std::filesystem;

fs::path g_root;

void write(const std::string& target, const std::string& name, const void* data, std::size_t size) {
  const fs::path dir = g_root / target;
  fs::create_directories(dir);
  std::ofstream out(dir / name, std::ios::binary);
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
}
void write(const std::string& target, const std::string& name, const Bytes& b) {
  write(target, name, b.data(), b.size());
}
void write(const std::string& target, const std::string& name, const std::string& s) {
  write(target, name, s.data(), s.size());
}

template <typename Msg>
Bytes encode(const Msg& msg) {
  Bytes bytes(static_cast<std::size_t>(msg.getEncodedSize()));
  if (!fidpose::platform::encodeInto(msg, bytes).ok()) {
    std::fprintf(stderr, "make_seeds: a seed message does not encode\n");
    std::exit(1);
  }
  return bytes;
}

void putBig32(Bytes* b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) (*b)[at + i] = static_cast<std::uint8_t>(v >> (24 - 8 * i));
}

fidpose::image_t image(int width, int height, int stride) {
  fidpose::image_t msg{};
  msg.utime = 1700000000000000;
  msg.frame_seq = 42;
  msg.width = width;
  msg.height = height;
  msg.stride = stride;
  msg.pixel_format = fidpose::image_t::FORMAT_GRAY8;
  msg.scale = 1;
  msg.num_bytes = stride * height;
  msg.data.resize(static_cast<std::size_t>(msg.num_bytes));
  for (std::size_t i = 0; i < msg.data.size(); ++i) msg.data[i] = static_cast<std::uint8_t>(i * 7);
  return msg;
}

fidpose::map_upload_t upload(int markers, std::int64_t seq, std::int32_t version) {
  fidpose::map_upload_t u{};
  u.utime = 1700000000000000;
  u.sender_seq = seq;
  u.key_id = 1;
  u.node_id = 1;
  u.version = version;
  u.num_markers = markers;
  u.markers.resize(static_cast<std::size_t>(markers));
  for (int i = 0; i < markers; ++i) {
    fidpose::map_marker_t& m = u.markers[static_cast<std::size_t>(i)];
    m.id = i;
    m.kind = fidpose::map_marker_t::KIND_DICTIONARY;
    m.dictionary = 10;  // DICT_6X6_250
    m.side_m = 0.05;
    m.q_T_M_wxyz[0] = 1.0;
    m.t_T_M_m[0] = 0.1 * i;
    for (int d = 0; d < 6; ++d) m.cov_T_M[7 * d] = 1e-6;
  }
  return u;
}

void imageSeeds() {
  const Bytes small = encode(image(8, 4, 8));
  const Bytes padded = encode(image(16, 16, 20));
  for (const char* t : {"image_wire", "lcm_decode"}) {
    write(t, "image_8x4", small);
    write(t, "image_16x16_stride20", padded);
  }
  // Hostile: num_bytes negative, width over the limit, stride below width, cut short.
  Bytes b = small;
  putBig32(&b, 39, 0xFFFFFFF0u);
  write("image_wire", "hostile_num_bytes_negative", b);
  b = small;
  putBig32(&b, 24, 100000);
  write("image_wire", "hostile_width_huge", b);
  b = small;
  putBig32(&b, 32, 2);
  write("image_wire", "hostile_stride_below_width", b);
  b.assign(small.begin(), small.begin() + 30);
  write("image_wire", "hostile_cut_short", b);
}

void messageSeeds() {
  using namespace fidpose;
  pose_t pose{};
  pose.utime = 1;
  pose.status = pose_t::STATUS_OK;
  pose.q_C_T_wxyz[0] = 1.0;
  write("lcm_decode", "pose", encode(pose));
  detections_t det{};
  det.num_markers = 2;
  det.markers[0].id = 7;
  det.markers[1].id = 9;
  write("lcm_decode", "detections", encode(det));
  det.num_markers = 64;
  Bytes b = encode(det);
  putBig32(&b, 24, 65);  // num_markers over MAX_MARKERS
  write("lcm_decode", "hostile_detections_count", b);
  health_t health{};
  health.fps = 30.0f;
  write("lcm_decode", "health", encode(health));
  map_ack_t ack{};
  ack.accepted = 1;
  platform::setMapAckReasonText("accepted", &ack);
  write("lcm_decode", "map_ack", encode(ack));
  for (const char* t : {"lcm_decode", "map_upload"}) {
    write(t, "upload_0_markers", encode(upload(0, 5, 2)));
    write(t, "upload_3_markers", encode(upload(3, 6, 3)));
  }
  b = encode(upload(2, 7, 4));
  putBig32(&b, 36, 0x7FFFFFFF);  // num_markers
  write("map_upload", "hostile_count", b);
  map_upload_t dup = upload(2, 8, 5);
  dup.markers[1].id = 0;
  write("map_upload", "hostile_duplicate", encode(dup));
  map_upload_t bad = upload(1, 9, 6);
  bad.markers[0].side_m = std::nan("");
  write("map_upload", "hostile_nan_side", encode(bad));
}

fidpose::MarkerMap gridMap() {
  fidpose::MarkerMap map;
  if (!map.init(64).ok() ||
      !fidpose::makeGridBoard(2, 3, 0.05, 0.01, fidpose::DictionaryId::DICT_6X6_250, 0, &map).ok()) {
    std::fprintf(stderr, "make_seeds: the grid map does not build\n");
    std::exit(1);
  }
  return map;
}

void mapSeeds() {
  const fidpose::MarkerMap map = gridMap();
  const std::string text = fidpose::formatMarkerMap(map);
  write("marker_map", "grid_2x3", text);
  write("marker_map", "hostile_nested", std::string(300, '[') + std::string(300, ']'));
  write("marker_map", "hostile_huge_number", "version: 1e999\nmarkers: []\n");
  // A generation holding a (fuzz-signed) upload of three markers, and a provisioned one without.
  const Bytes bytes = encode(upload(3, 1734567890123456, 7));
  fidpose::node::StoreGeneration generation;
  generation.generation = 12;
  generation.floors.raiseAll(1734000000000000);
  generation.upload_key_id = 1;
  generation.upload_seq = 1734567890123456;
  (void)generation.floors.raise(1, generation.upload_seq);
  generation.upload.assign(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  const std::string store = fidpose::node::encodeStoreGeneration(generation);
  write("map_store", "store_upload_3", std::string(1, '\0') + store);
  fidpose::node::StoreGeneration provisioned;
  provisioned.generation = 1;
  provisioned.floors.raiseAll(5);
  write("map_store", "store_provisioned",
        std::string(1, '\0') + fidpose::node::encodeStoreGeneration(provisioned));
  write("map_store", "upload_3", std::string(1, '\1') + generation.upload);
  std::string damaged = store;
  damaged[damaged.size() - 3] ^= 1;
  write("map_store", "hostile_damaged_map", std::string(1, '\0') + damaged);
  write("map_store", "hostile_cut_header", std::string(1, '\0') + store.substr(0, 40));
}

void keySeeds() {
  write("key_file", "key_32", "# fidpose map upload key\n" + std::string(64, 'a') + "\n");
  write("key_file", "key_64_two_lines", std::string(64, 'F') + "\n  " + std::string(64, '0') + "\n");
  write("key_file", "hostile_odd", std::string(65, 'a'));
  write("key_file", "hostile_long", std::string(258, 'b'));
  write("key_file", "hostile_nul", std::string("ab\0cd", 5) + std::string(60, 'e'));
}

void jsonSeeds() {
  write("json", "object", R"({"name": "fidpose", "n": [1, -2.5e3, true, false, null], "s": "a\"\u00e9\n"})");
  write("json", "nested", R"([[{"a": {"b": []}}], {}])");
  write("json", "hostile_deep", std::string(400, '['));
  write("json", "hostile_huge", "[1e999, -1e999]");
  write("json", "hostile_duplicate", R"({"a": 1, "a": 2})");
  write("json", "hostile_surrogate", R"(["\ud800", "\udc00x"])");
}

void appendEvent(Bytes* log, std::int64_t number, const std::string& channel, const Bytes& data) {
  const std::size_t at = log->size();
  log->resize(at + 28);
  putBig32(log, at, 0xEDA1DA01u);
  putBig32(log, at + 4, static_cast<std::uint32_t>(number >> 32));
  putBig32(log, at + 8, static_cast<std::uint32_t>(number));
  putBig32(log, at + 12, 0);
  putBig32(log, at + 16, 1700000000u);
  putBig32(log, at + 20, static_cast<std::uint32_t>(channel.size()));
  putBig32(log, at + 24, static_cast<std::uint32_t>(data.size()));
  log->insert(log->end(), channel.begin(), channel.end());
  log->insert(log->end(), data.begin(), data.end());
}

void logSeeds() {
  fidpose::pose_t pose{};
  pose.q_C_T_wxyz[0] = 1.0;
  Bytes log;
  appendEvent(&log, 0, "FIDPOSE_POSE", encode(pose));
  appendEvent(&log, 1, "FIDPOSE_HEALTH", encode(fidpose::health_t{}));
  appendEvent(&log, 3, "FIDPOSE_POSE", encode(pose));
  for (std::uint8_t filter : {0, 1}) {
    Bytes seed{filter};
    seed.insert(seed.end(), log.begin(), log.end());
    write("lcm_log", filter == 0 ? "log_all" : "log_pose", seed);
  }
  Bytes cut{0};
  cut.insert(cut.end(), log.begin(), log.end() - 10);
  write("lcm_log", "hostile_last_event_cut", cut);
  Bytes bad{0};
  bad.insert(bad.end(), log.begin(), log.end());
  putBig32(&bad, 1 + 24, 0x7FFFFFFF);  // data length
  write("lcm_log", "hostile_data_length", bad);
}

/// A 64x64 image of marker `id` of `dict` (interior + border cells, 8 px quiet zone) in the detector
/// target's input format with mode byte `mode`.
void markerSeed(const std::string& name, fidpose::DictionaryId dict, int id, std::uint8_t mode) {
  const fidpose::Dictionary& d = fidpose::dictionary(dict);
  const int cells = d.marker_size + 2;
  std::vector<std::uint8_t> grid(static_cast<std::size_t>(cells * cells));
  fidpose::markerCells(d, id, grid.data());
  const int cell_px = 48 / cells;
  const int origin = (64 - cell_px * cells) / 2;
  Bytes seed{63, 63, 0, mode, 8, 8, 72, 72};  // width 64, height 64, no padding, mode, region 0,0 64x64
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) {
      const int cx = (x - origin) / cell_px;
      const int cy = (y - origin) / cell_px;
      const bool inside = x >= origin && y >= origin && cx < cells && cy < cells;
      const bool white = !inside || grid[static_cast<std::size_t>(cy * cells + cx)] != 0;
      seed.push_back(white ? 230 : 20);
    }
  }
  write("detector", name, seed);
}

void detectorSeeds() {
  markerSeed("aruco_4x4_50_id3", fidpose::DictionaryId::DICT_4X4_50, 3, 0);
  markerSeed("aruco_6x6_250_id17", fidpose::DictionaryId::DICT_6X6_250, 17, 10);
  markerSeed("apriltag_36h11_id5_roi", fidpose::DictionaryId::DICT_APRILTAG_36h11, 5, 0x80 | 20);
  write("detector", "hostile_tiny", Bytes{0, 0, 7, 0x80, 255, 255, 255, 255});
  Bytes noise{40, 30, 3, 0x20};
  for (int i = 0; i < 44 * 31; ++i) noise.push_back(static_cast<std::uint8_t>((i * 2654435761u) >> 24));
  write("detector", "noise_dots", noise);
}

void v4l2Seeds() {
  for (int format = 0; format < 5; ++format) {
    Bytes pass(160, 0);  // every call answered by the fake
    pass[0] = static_cast<std::uint8_t>(format);
    pass[1] = 3;
    pass[2] = 2;
    write("v4l2", "pass_format" + std::to_string(format), pass);
  }
  Bytes faults(160, 0);
  for (std::size_t i = 40; i < faults.size(); i += 5) faults[i] = static_cast<std::uint8_t>(200 + i % 32);
  write("v4l2", "hostile_faults", faults);
  Bytes overwrite(200, 0);
  for (std::size_t i = 30; i < overwrite.size(); i += 9) overwrite[i] = 0xFF;
  write("v4l2", "hostile_overwrites", overwrite);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_make_seeds <corpus folder>\n");
    return 2;
  }
  g_root = argv[1];
  imageSeeds();
  messageSeeds();
  mapSeeds();
  keySeeds();
  jsonSeeds();
  logSeeds();
  detectorSeeds();
  v4l2Seeds();
  return 0;
}
