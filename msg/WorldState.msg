# /sim/world_state: ground truth of every body, for renderers, scoring and tests only.
Header header
Body[] bodies
