%YAML:1.0
---
format_version: 1
fps: 30.
depth_scale_mm: 1.
camera:
   width: 320
   height: 240
   fx: 224.50200000000001
   fy: 230.494
   cx: 160.
   cy: 120.
hand:
   side: left
   scale: 0.94999999999999996
object:
   shape: box
   size_mm: [ 60., 40., 100. ]
   hsv_low: [ 100, 120, 40 ]
   hsv_high: [ 130, 255, 255 ]
frames: 60
