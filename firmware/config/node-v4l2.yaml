# fidpose-node on a V4L2 camera (a USB or CSI camera with a /dev/video* node), deployed as
# /etc/fidpose/node.yaml for firmware/systemd/fidpose-node.service.
# Relative paths are resolved against this file's folder.
camera:
  backend: v4l2
  v4l2:
    device: /dev/video0
    width: 1280             # requested size, 16..8192; the driver's nearest is taken and printed at start
    height: 960
    fps: 30                 # requested rate (0 = the driver's default)
    pixel_format: GREY      # GREY, Y16, Y10, YUYV, NV12, or "" for the first of these the camera offers
    buffers: 4              # mmap buffers, 2..32 (>= pipeline.ring_frames + 2)
    exposure_us: -1         # manual exposure, microseconds (-1 = the camera's automatic)
    gain: -1                # analogue gain (-1 = automatic)
    sharpness: 0            # V4L2_CID_SHARPNESS, clamped to its range (-1 = the camera's): its least sharpening
calibration: camera.yaml    # OpenCV FileStorage or ROS camera_info YAML; required
detector:
  dictionaries: [DICT_6X6_250]
  dots: false
  tone_gamma: 2.2                      # UVC webcams deliver sRGB-like grey levels; 1 for a linear (raw) sensor
  max_candidates: 1024
  max_markers: 64
map:
  initial: map.yaml                    # the map used until an upload is accepted; required
  store: /var/lib/fidpose/map.store    # the map store (.a/.b); provision it: fidpose-node --provision
  store_provision: off                 # off: a missing store stops the start (no replay after a loss)
  node_id: 1                           # this node's id: uploads signed for another node are refused
  key: credential:map-key              # upload key: systemd's LoadCredential=map-key:/etc/fidpose/map.key
  key_id: 1                            #   (or a path; "" = no key, uploads refused)
  # next_key: credential:map-next-key  # a second key during a rotation, with its own key id
  # next_key_id: 2
  max_markers: 1024
  max_acks_per_s: 10                   # uploads answered per second (more are dropped, counted)
lcm:
  url: "udpm://239.255.76.67:7667?ttl=1"   # ttl=1: reach the ground station on the local network
  prefix: ""
tracking:
  window_frames: 8
  accel_psd: 1e-3
  angular_accel_psd: 1e-3
  max_coast_frames: 5
  roi_margin_px: 24
pipeline:
  ring_frames: 2
  rt_priority: 50           # needs LimitRTPRIO (the systemd unit gives it); refused with a warning otherwise
  cpu: 3                    # pin processing to a core kept free of other work
  mlockall: true            # needs LimitMEMLOCK=infinity; refused with a warning otherwise
  health_period_s: 1.0
  thumbnail_period_s: 2.0   # a thumbnail every 2 s on FIDPOSE_IMAGE
  thumbnail_scale: 4        # downscale factor of the thumbnails
  publish_detections: true
  timestamp_window_past_ms: 1000  # a driver stamp outside [receive - 1 s, receive + 10 ms] is replaced
  timestamp_window_future_ms: 10  #   by the receive time (health's frames_restamped)
