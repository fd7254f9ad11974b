// SPDX-License-Identifier: Apache-2.0
#include "platform/lcm/channels.hpp"

namespace fidpose::platform {
namespace {

bool isLetter(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); }
bool isDigit(char c) { return c >= '0' && c <= '9'; }

std::string prefixed(std::string_view prefix, std::string_view base) {
  std::string name;
  name.reserve(prefix.size() + 1 + base.size());
  if (!prefix.empty()) {
    name.append(prefix);
    name.push_back('_');
  }
  name.append(base);
  return name;
}

}  // namespace

Status validateChannelPrefix(std::string_view prefix) {
  if (prefix.empty()) return Status::success();
  if (prefix.size() > kMaxChannelPrefixLength) {
    return Status::failure(StatusCode::kInvalidArgument, "channel prefix longer than 32 characters");
  }
  if (!isLetter(prefix.front())) {
    return Status::failure(StatusCode::kInvalidArgument, "channel prefix must start with a letter");
  }
  for (const char c : prefix) {
    if (!isLetter(c) && !isDigit(c) && c != '_') {
      return Status::failure(StatusCode::kInvalidArgument,
                             "channel prefix may hold only letters, digits and '_'");
    }
  }
  if (prefix.back() == '_') {
    return Status::failure(StatusCode::kInvalidArgument,
                           "channel prefix must not end with '_' (the separator is added)");
  }
  return Status::success();
}

Status makeChannelNames(std::string_view prefix, ChannelNames* names) {
  const Status valid = validateChannelPrefix(prefix);
  if (!valid.ok()) return valid;
  names->pose = prefixed(prefix, kPoseChannel);
  names->detections = prefixed(prefix, kDetectionsChannel);
  names->health = prefixed(prefix, kHealthChannel);
  names->image = prefixed(prefix, kImageChannel);
  names->map_upload = prefixed(prefix, kMapUploadChannel);
  names->map_ack = prefixed(prefix, kMapAckChannel);
  return Status::success();
}

}  // namespace fidpose::platform
