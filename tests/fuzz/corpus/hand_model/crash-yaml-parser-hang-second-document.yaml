%YAML:1.0_mm:[ 0., 3.5250000000000000e 0. ]
   -
       sigma_m45000000igma_mm:6.500000
---
# hotrack hand model: right-hand geometry in mm at scale 1 (a lef:0 }
   - { bone:ring_proximal, offset_mm:[ 0., 3.5250000000000000e+01, 0. ],
       sigma_m45000000igma_mm:6.5000000000000000e+0029.
      width_mm: 16.
   -
      name: ring_distal
      parent: ring_middle
      length_mm: 21.
      width_mm ]
        },
        {
            "name": "thumb_proximal",
            "parent": "thumb_metacarpal",
            "length_mm": 33.0,
            "width_mm": 21.0
        },
       {
            "name": "thumb_distal",
            "pa]
        },
        {
            "name": "middle_middle",
            "parent": "middle_proximal",
          : 15.
   -
      name: little_proximal
      parent: palm
      length_mm: 37.
      width_mm:+01, 0. ],
       sigma_h45000000igma_mm:6.500000
---
# hotrack hand model: right-hand geometry in mm at scale 1 (a lef:0 }
   - { boumb_metacarpal",
            "ertip:1 }
