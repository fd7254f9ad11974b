// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "camera/camera_model.hpp"
#include "core/status.hpp"
#include "map/marker_map.hpp"
#include "platform/capture/frame_source.hpp"

namespace fidpose::platform {

/// V4L2 capture (a /dev/video* device, mmap streaming).
struct V4l2Config {
  std::string device = "/dev/video0";
  int width = 1280;  ///< requested; the driver's nearest is taken and reported
  int height = 960;
  double fps = 30.0;  ///< requested frame rate (0: the driver's default)
  /// "GREY", "Y16", "Y10", "YUYV", "NV12", or "" for the first of these the device offers.
  std::string pixel_format;
  int buffers = 4;       ///< mmap buffers (2..32)
  int exposure_us = -1;  ///< manual exposure when >= 0 and the device offers it
  int gain = -1;         ///< analogue gain when >= 0 and the device offers it
  /// V4L2_CID_SHARPNESS when >= 0 and the device offers it (clamped to its range; 0 is the least on UVC
  /// cameras): the camera's sharpening overshoots every edge, which the corner model does not know
  /// (docs/imaging_chains.md). -1 leaves it to the device.
  int sharpness = -1;
  int reopen_interval_ms = 500;  ///< after an unplug, how often to try the device again
};

/// libcamera capture (Debian's libcamera 0.0.3).
struct LibcameraConfig {
  std::string camera_id;  ///< "" for the first camera
  int width = 1280;
  int height = 960;
  double fps = 30.0;
  std::string pixel_format;  ///< "R8", "YUV420", "NV12", "YUYV", or "" to choose
  int buffers = 4;
  int reopen_interval_ms = 500;  ///< after a disconnect, how often to ask for the camera again
  /// The ISP's sharpening (controls::Sharpness: 0 none, 1 the pipeline's default) when >= 0; -1 leaves
  /// it to the pipeline. Sharpening overshoots every edge, which the corner model does not know.
  double sharpness = -1.0;
};

/// The synthetic camera: the core renderer on a scene file.
struct SimSourceConfig {
  std::string scene_path;  ///< "" for the scene compiled into the program
  bool paced = true;       ///< hand frames out at the scene's frame rate (false: as fast as asked)
  bool loop = true;        ///< start the trajectory again after its last frame
  /// > 0: render this many frames at start and replay them (so rendering is not timed with the node).
  int prerender_frames = 0;
  int buffers = 4;
};

/// Frames received as image_t on an LCM channel (a test bench's camera).
struct LcmImageSourceConfig {
  std::string lcm_url;  ///< "" for LCM's default
  std::string channel = "FIDPOSE_IMAGE";
  int max_width = 2208;  ///< larger images are refused (counted as errors)
  int max_height = 1242;
  int buffers = 4;
};

/// What a sim source tells the node about its scene: the camera the pipeline is given (calibration error
/// included, as the scene file says) and the nominal map of the scene's first target.
struct SimSceneInfo {
  CameraModel camera;
  MarkerMap* map = nullptr;  ///< filled when not null (init()ed by the caller with enough capacity)
  double fps = 0.0;
  int frames = 0;  ///< frames of one pass of the trajectory
};

/// Opens a V4L2 device and negotiates format, size and rate (fidpose::platform_v4l2).
Status openV4l2Source(const V4l2Config& config, std::unique_ptr<FrameSource>* source);
/// Opens a libcamera camera and configures its stream (fidpose::platform_libcamera).
Status openLibcameraSource(const LibcameraConfig& config, std::unique_ptr<FrameSource>* source);
/// Reads the scene and sizes the renderer (fidpose::platform_sim_capture).
Status openSimSource(const SimSourceConfig& config, std::unique_ptr<FrameSource>* source, SimSceneInfo* info);
/// Subscribes to the image channel (fidpose::platform_lcm_capture).
Status openLcmImageSource(const LcmImageSourceConfig& config, std::unique_ptr<FrameSource>* source);

}  // namespace fidpose::platform
