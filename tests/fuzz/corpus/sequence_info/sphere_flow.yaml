%YAML:1.0
format_version: 1
fps: 1e1
depth_scale_mm: 2
camera: {width: 32, height: 24, fx: 20, fy: 20.5, cx: 16, cy: 12}
hand: {side: right, scale: 1}
object: {shape: sphere, size_mm: [80]}
frames: 0
