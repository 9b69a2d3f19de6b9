# Detections of one image (or the hypotheses of a detection map), all in header.frame_id (world).
Header header
Detection[] detections
