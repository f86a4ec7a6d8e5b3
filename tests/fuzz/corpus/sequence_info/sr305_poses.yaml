%YAML:1.0
---
format_version: 1
fps: 1.5
depth_scale_mm: 0.125
camera:
   width: 640
   height: 480
   fx: 476.007
   fy: 476.007
   cx: 313.683
   cy: 242.755
hand:
   side: right
frames: 11
