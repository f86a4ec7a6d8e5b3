%YAML:1.0
---
format_version: 1
shape: sphere
size_mm: [ 80. ]
n_gaussians: 1
seed: 1
fit: { samples_per_gaussian:256, coverage_quantile:9.7999999999999998e-01,
    voxel_mm:0. }
gaussians:
   - { mean:[ 5.3754270264258053e-02, -2.6993419791489243e-01,
       -2.7197007628134998e-02 ], sigma:3.9738737369811538e+01 }
