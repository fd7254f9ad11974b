# fidpose-node fed by a hardware-in-the-loop bench: frames arrive as image_t on an LCM channel
# (`fidpose sim --lcm` publishes them). Relative paths are resolved against this file's folder.
camera:
  backend: lcm
  lcm:
    channel: FIDPOSE_IMAGE  # the bench's image channel (not prefixed)
    max_width: 2208         # larger images are refused and counted as capture errors
    max_height: 1242
    buffers: 4              # received-frame buffers, 2..32 (>= pipeline.ring_frames + 2)
calibration: camera.yaml    # the bench camera's calibration (this folder's example); required
detector:
  dictionaries: [DICT_6X6_250]
  dots: false
  max_candidates: 1024
  max_markers: 64
map:
  initial: map.yaml         # this folder's example map; required
  store: /tmp/fidpose-bench/map.store
  store_provision: auto     # a bench: an absent store starts empty
  key: ""                   # no key is read: uploads are refused (and counted) on the bench
  max_markers: 1024
lcm:
  url: "udpm://239.255.76.67:7667?ttl=0"
  prefix: ""
tracking:
  window_frames: 8
  accel_psd: 1e-3
  angular_accel_psd: 1e-3
  max_coast_frames: 5
  roi_margin_px: 24
pipeline:
  ring_frames: 2
  rt_priority: 0
  cpu: -1
  mlockall: false
  health_period_s: 1.0
  thumbnail_period_s: 0
  publish_detections: true
  # A frame's utime outside [receive - past, receive + future] is replaced by the receive time (counted in
  # health's frames_restamped): a bench on another host's clock gets every frame restamped.
  timestamp_window_past_ms: 1000
  timestamp_window_future_ms: 10
