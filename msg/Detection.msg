# One detected object in the world frame, or (in a detection map's output) one object hypothesis.
# Object types reuse the numeric values of Body.msg (TYPE_BRICK_RED..TYPE_BRICK_ORANGE = 1..4,
# TYPE_UAV_WALL = 10) so each type is defined once in the project; keep them equal
# (test/python/test_mapping_detection_map.py checks).
uint8 BRICK_RED=1
uint8 BRICK_GREEN=2
uint8 BRICK_BLUE=3
uint8 BRICK_ORANGE=4
uint8 WALL=10
# source
uint8 COLOUR=0   # colour camera: white plate + colour segmentation (paper Sec. 5.3)
uint8 DEPTH=1    # depth camera: wall detection (paper Sec. 5.2)
uint8 FUSED=2    # both
Header header                 # stamp: time of the image; frame_id: the world frame
uint8 type                    # BRICK_* or WALL
geometry_msgs/Point position  # [m] world; brick: its centre; wall: centre of the segment's top (z = height of the top)
float64 heading               # [rad] ccw from +x; mod pi (a brick or wall segment is symmetric)
float64 length                # [m] wall: length of the detected segment; brick: measured length, 0 if unknown
float32 weight                # detection quality 0..1 (the detection map scales its measurement noise by 1/weight)
uint8 source                  # COLOUR, DEPTH or FUSED
uint32 corrections            # detection-map hypotheses: Kalman corrections applied; 0 in raw detections
