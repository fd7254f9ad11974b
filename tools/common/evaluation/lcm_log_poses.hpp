// SPDX-License-Identifier: Apache-2.0
#pragma once

// The poses a node published on its pose channel (pose_t), read from an LCM log or received live, turned
// into what `fidpose eval` compares with the truth: one LoggedFrame per pose, paired with the truth of
// the scene frame it shows (LoopTruth), and the per-frame results with the node's own influencing
// parameters.

#include <cstdint>
#include <string>
#include <vector>

#include "fidpose/pose_t.hpp"
#include "tools/common/evaluation/eval_frames.hpp"
#include "tools/common/evaluation/lcm_log_truth.hpp"
#include "tools/common/io/pose_log.hpp"

namespace fidpose::tools {

/// One pose of a node, with where it came from.
struct NodePose {
  std::int64_t event_number = 0;   ///< the log's event number (0 for a pose received live)
  std::int64_t receive_utime = 0;  ///< the logger's or monitor's receive time, microseconds
  fidpose::pose_t msg{};
};

/// The name of a pose_t status ("OK", "PREDICTED", "NO_MARKERS", ...), "UNKNOWN" for another value.
const char* poseStatusName(std::int8_t status);

/// The pose T_C_T of a message (quaternion normalised) and its 6x6 covariance (DESIGN.md convention).
Pose poseOf(const fidpose::pose_t& msg);
Matrix6d covarianceOf(const fidpose::pose_t& msg);

/// Every pose_t event on `channel` of the LCM log `path`, decoded with decodeChecked. Throws ToolError
/// naming the file and the event for a damaged log (see readLcmLog) or a message on the channel that is
/// not a valid pose_t, and when the log holds no event on the channel (naming the channels it holds).
/// A log whose last event is cut short is read up to it, with `warning` set (see readLcmLog).
std::vector<NodePose> readNodePoses(const std::string& path, const std::string& channel,
                                    std::string* warning);

/// The poses paired with their truth: a truth file with one frame per pose (the truth of the scene frame
/// it shows, numbered and named after the pose's frame_seq, so that the loops of the trajectory stay
/// apart; evaluateFrames orders its results by that number) and the
/// matching pipeline log. Only STATUS_OK poses count as estimates; the others carry their status as the
/// failure. Poses whose frame has no truth (see LoopTruth::sceneFrame) are left out and counted in
/// `*skipped`.
struct PairedPoses {
  TruthFile truth;
  std::vector<LoggedFrame> log;
  std::vector<const NodePose*> poses;  ///< the pose of each log entry (pointers into the input)
  int skipped = 0;
};
PairedPoses pairWithTruth(const std::vector<NodePose>& poses, const LoopTruth& truth, int loop_frames = 0);

/// Compares paired poses with their truth (evaluateFrames) and takes the influencing parameters from
/// the node's messages (the node computed them over the points it used; the log has no detections).
std::vector<FrameResult> evaluateNodePoses(const PairedPoses& paired, int target, const MarkerMap& map,
                                           const std::string& log_path);

}  // namespace fidpose::tools
