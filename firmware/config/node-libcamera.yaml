# fidpose-node on a libcamera camera (a Raspberry Pi camera module on the CSI connector).
# Relative paths are resolved against this file's folder.
camera:
  backend: libcamera
  libcamera:
    camera_id: ""           # "" = the first camera libcamera lists
    width: 1280
    height: 960
    fps: 30
    pixel_format: ""        # R8, YUV420, NV12, YUYV, or "" to let the node choose
    buffers: 4              # 2..32 (>= pipeline.ring_frames + 2)
    sharpness: 0            # the ISP's sharpening off (-1 = the pipeline's default): it overshoots every edge
    reopen_interval_ms: 500 # after a disconnect, how often to ask for the camera again (10..60000)
calibration: camera.yaml    # required
detector:
  dictionaries: [DICT_APRILTAG_36h11]
  dots: false
  tone_gamma: 2.2           # the ISP's gamma curve; 1 when it is switched off
  max_candidates: 1024
  max_markers: 64
map:
  initial: map.yaml         # required
  store: /var/lib/fidpose/map.store   # provision it once: fidpose-node --provision
  node_id: 1                # uploads for another node id are refused
  key: credential:map-key   # under firmware/systemd/fidpose-node.service (LoadCredential=map-key:...)
  max_markers: 1024
lcm:
  url: "udpm://239.255.76.67:7667?ttl=1"
  prefix: "CAM1"            # channels CAM1_FIDPOSE_POSE, ... (several nodes on one network)
tracking:
  window_frames: 8
  accel_psd: 1e-3
  angular_accel_psd: 1e-3
  max_coast_frames: 5
  roi_margin_px: 24
pipeline:
  ring_frames: 2
  rt_priority: 50
  cpu: -1
  mlockall: true
  health_period_s: 1.0
  thumbnail_period_s: 0
  publish_detections: true
  timestamp_window_past_ms: 1000  # a sensor stamp outside [receive - 1 s, receive + 10 ms] is replaced
  timestamp_window_future_ms: 10
