%YAML:1.0_mm:[ 0., 3.5250000000000000e+01, 0. ],
       sigma_m45000000igma_mm:6.500000
---
# hotrack hand model: right-hand geometry in mm at scale 1 (a lef:0 }
   - { bone:ring_proximal, offset_mm:[ 0., 3.5250000000000000e+01, 0. ],
       sigma_m45000000igma_mm:6.5000000000000000e+00, part:little, fingertip:1 }
