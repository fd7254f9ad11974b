# fidpose-node with the synthetic camera: the core renderer draws a scene, the node tracks it.
# Needs no hardware; the camera and the map come from the scene (calibration and map.initial unused).
#   fidpose-node --config firmware/config/node-sim.yaml --frames 300
# Relative paths are resolved against this file's folder.
camera:
  backend: sim
  sim:
    scene: ""              # "" = the scene built into the program; else a scene file (src/scenario/scene_format.md)
    paced: true            # hand frames out at the scene's frame rate (false: as fast as processing takes them)
    loop: true             # start the trajectory again after its last frame
    prerender_frames: 0    # > 0: render this many frames at start and replay them (rendering not timed)
    buffers: 4             # frame buffers of the source, 2..32 (>= pipeline.ring_frames + 2)
detector:
  dictionaries: [DICT_6X6_250]   # 1..4 of OpenCV's names
  dots: false                    # also look for dot markers (the spacecraft paper's)
  max_candidates: 1024           # quadrilateral candidates per frame (more are dropped, counted)
  max_markers: 64                # decoded markers per frame (more are dropped, counted)
map:
  store: /tmp/fidpose-sim/map.store   # the map store: files map.store.a and map.store.b
  store_provision: auto               # a bench: an absent store starts empty (off: fidpose-node --provision)
  key: ""                             # "" = no key is read, map uploads refused (warned at start)
  node_id: 1                          # the node id uploads must be signed for
  max_markers: 1024                   # map capacity, 1..1024
lcm:
  url: "udpm://239.255.76.67:7667?ttl=0"   # ttl=0: messages stay on this host
  prefix: ""                               # "" = FIDPOSE_POSE, ...; "CAM1" = CAM1_FIDPOSE_POSE, ...
tracking:
  window_frames: 8          # sliding-window bundle adjustment length, 1..64 frames
  accel_psd: 1e-3           # constant-velocity model: acceleration noise PSD, m^2/s^3
  angular_accel_psd: 1e-3   # angular acceleration noise PSD, rad^2/s^3
  max_coast_frames: 5       # frames without markers before LOST
  roi: true                 # search only the predicted region of interest while tracking
  roi_margin_px: 24         # margin around the predicted markers' box, pixels
pipeline:
  ring_frames: 2            # frames waiting between capture and processing; the oldest is overwritten
  rt_priority: 0            # SCHED_FIFO priority 1..99 (0 = normal scheduling)
  cpu: -1                   # CPU of the processing thread (-1 = any)
  mlockall: false           # lock all memory at start
  health_period_s: 1.0      # FIDPOSE_HEALTH period
  thumbnail_period_s: 0     # FIDPOSE_IMAGE thumbnail period (0 = none)
  publish_detections: true  # FIDPOSE_DETECTIONS every frame
  timestamp_window_past_ms: 1000  # not applied to sim (its stamps follow the scene's clock); v4l2,
  timestamp_window_future_ms: 10  #   libcamera and lcm replace a stamp outside the window by the receive time
