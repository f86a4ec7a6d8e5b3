%YAML:1.0
---
# hotrack hand model: right-hand geometry in mm at scale 1 (a left hand is its mirror across the hand-local x = 0 plane), angles in rad; see hotrack/hand_model.h
format_version: 1
side: right
scale: 1.
bones:
   -
      name: palm
      parent: none
      length_mm: 84.
      width_mm: 82.
   -
      name: thumb_metacarpal
      parent: palm
      length_mm: 44.
      width_mm: 24.
      origin_mm: [ 20., 24., 6. ]
      rest_rotation: [ -4.1041311978624273e-01, -9.9082491996380095e-01,
          -7.1085637556262415e-01 ]
   -
      name: thumb_proximal
      parent: thumb_metacarpal
      length_mm: 33.
      width_mm: 21.
   -
      name: thumb_distal
      parent: thumb_proximal
      length_mm: 27.
      width_mm: 19.
   -
      name: index_proximal
      parent: palm
      length_mm: 46.
      width_mm: 19.
      origin_mm: [ 23., 80., 0. ]
      rest_rotation: [ 0., 0., 0. ]
   -
      name: index_middle
      parent: index_proximal
      length_mm: 27.
      width_mm: 17.
   -
      name: index_distal
      parent: index_middle
      length_mm: 20.
      width_mm: 15.
   -
      name: middle_proximal
      parent: palm
      length_mm: 50.
      width_mm: 20.
      origin_mm: [ 0., 84., 0. ]
      rest_rotation: [ 0., 0., 0. ]
   -
      name: middle_middle
      parent: middle_proximal
      length_mm: 30.
      width_mm: 18.
   -
      name: middle_distal
      parent: middle_middle
      length_mm: 21.
      width_mm: 16.
   -
      name: ring_proximal
      parent: palm
      length_mm: 47.
      width_mm: 18.
      origin_mm: [ -20., 80., 0. ]
      rest_rotation: [ 0., 0., 0. ]
   -
      name: ring_middle
      parent: ring_proximal
      length_mm: 29.
      width_mm: 16.
   -
      name: ring_distal
      parent: ring_middle
      length_mm: 21.
      width_mm: 15.
   -
      name: little_proximal
      parent: palm
      length_mm: 37.
      width_mm: 16.
      origin_mm: [ -38., 72., 0. ]
      rest_rotation: [ 0., 0., 0. ]
   -
      name: little_middle
      parent: little_proximal
      length_mm: 22.
      width_mm: 14.
   -
      name: little_distal
      parent: little_middle
      length_mm: 19.
      width_mm: 13.
limits:
   thumb_cmc_flexion: [ -2.6179938779914941e-01, 7.8539816339744828e-01 ]
   thumb_cmc_abduction: [ 0., 7.8539816339744828e-01 ]
   thumb_mcp_flexion: [ -1.7453292519943295e-01, 9.5993108859688125e-01 ]
   thumb_ip_flexion: [ -2.6179938779914941e-01, 1.3962634015954636e+00 ]
   index_mcp_flexion: [ -5.2359877559829882e-01, 1.5707963267948966e+00 ]
   index_mcp_abduction: [ -2.6179938779914941e-01,
       2.6179938779914941e-01 ]
   index_pip_flexion: [ 0., 1.9198621771937625e+00 ]
   index_dip_flexion: [ 0., 1.5707963267948966e+00 ]
   middle_mcp_flexion: [ -5.2359877559829882e-01, 1.5707963267948966e+00 ]
   middle_mcp_abduction: [ -2.6179938779914941e-01,
       2.6179938779914941e-01 ]
   middle_pip_flexion: [ 0., 1.9198621771937625e+00 ]
   middle_dip_flexion: [ 0., 1.5707963267948966e+00 ]
   ring_mcp_flexion: [ -5.2359877559829882e-01, 1.5707963267948966e+00 ]
   ring_mcp_abduction: [ -2.6179938779914941e-01, 2.6179938779914941e-01 ]
   ring_pip_flexion: [ 0., 1.9198621771937625e+00 ]
   ring_dip_flexion: [ 0., 1.5707963267948966e+00 ]
   little_mcp_flexion: [ -5.2359877559829882e-01, 1.5707963267948966e+00 ]
   little_mcp_abduction: [ -2.6179938779914941e-01,
       2.6179938779914941e-01 ]
   little_pip_flexion: [ 0., 1.9198621771937625e+00 ]
   little_dip_flexion: [ 0., 1.5707963267948966e+00 ]
gaussians:
   - { bone:palm, offset_mm:[ 22., 64., 0. ], sigma_mm:11., part:palm,
       fingertip:0 }
   - { bone:palm, offset_mm:[ 1., 66., 0. ], sigma_mm:11., part:palm,
       fingertip:0 }
   - { bone:palm, offset_mm:[ -19., 64., 0. ], sigma_mm:11., part:palm,
       fingertip:0 }
   - { bone:palm, offset_mm:[ -35., 58., 0. ], sigma_mm:10., part:palm,
       fingertip:0 }
   - { bone:palm, offset_mm:[ 14., 38., 0. ], sigma_mm:13., part:palm,
       fingertip:0 }
   - { bone:palm, offset_mm:[ -8., 40., 0. ], sigma_mm:13., part:palm,
       fingertip:0 }
   - { bone:palm, offset_mm:[ -28., 38., 0. ], sigma_mm:12., part:palm,
       fingertip:0 }
   - { bone:palm, offset_mm:[ 6., 14., 0. ], sigma_mm:13., part:palm,
       fingertip:0 }
   - { bone:palm, offset_mm:[ -15., 14., 0. ], sigma_mm:12., part:palm,
       fingertip:0 }
   - { bone:thumb_metacarpal, offset_mm:[ 0., 11., 0. ], sigma_mm:12.,
       part:thumb, fingertip:0 }
   - { bone:thumb_metacarpal, offset_mm:[ 0., 33., 0. ], sigma_mm:12.,
       part:thumb, fingertip:0 }
   - { bone:thumb_proximal, offset_mm:[ 0., 8.2500000000000000e+00, 0. ],
       sigma_mm:1.0500000000000000e+01, part:thumb, fingertip:0 }
   - { bone:thumb_proximal, offset_mm:[ 0., 2.4750000000000000e+01, 0. ],
       sigma_mm:1.0500000000000000e+01, part:thumb, fingertip:0 }
   - { bone:thumb_distal, offset_mm:[ 0., 1.7500000000000000e+01, 0. ],
       sigma_mm:9.5000000000000000e+00, part:thumb, fingertip:1 }
   - { bone:index_proximal, offset_mm:[ 0., 1.1500000000000000e+01, 0. ],
       sigma_mm:9.5000000000000000e+00, part:index, fingertip:0 }
   - { bone:index_proximal, offset_mm:[ 0., 3.4500000000000000e+01, 0. ],
       sigma_mm:9.5000000000000000e+00, part:index, fingertip:0 }
   - { bone:index_middle, offset_mm:[ 0., 1.3500000000000000e+01, 0. ],
       sigma_mm:8.5000000000000000e+00, part:index, fingertip:0 }
   - { bone:index_distal, offset_mm:[ 0., 1.2500000000000000e+01, 0. ],
       sigma_mm:7.5000000000000000e+00, part:index, fingertip:1 }
   - { bone:middle_proximal, offset_mm:[ 0., 1.2500000000000000e+01, 0. ],
       sigma_mm:10., part:middle, fingertip:0 }
   - { bone:middle_proximal, offset_mm:[ 0., 3.7500000000000000e+01, 0. ],
       sigma_mm:10., part:middle, fingertip:0 }
   - { bone:middle_middle, offset_mm:[ 0., 15., 0. ], sigma_mm:9.,
       part:middle, fingertip:0 }
   - { bone:middle_distal, offset_mm:[ 0., 13., 0. ], sigma_mm:8.,
       part:middle, fingertip:1 }
   - { bone:ring_proximal, offset_mm:[ 0., 1.1750000000000000e+01, 0. ],
       sigma_mm:9., part:ring, fingertip:0 }
   - { bone:ring_proximal, offset_mm:[ 0., 3.5250000000000000e+01, 0. ],
       sigma_mm:9., part:ring, fingertip:0 }
   - { bone:ring_middle, offset_mm:[ 0., 1.4500000000000000e+01, 0. ],
       sigma_mm:8., part:ring, fingertip:0 }
   - { bone:ring_distal, offset_mm:[ 0., 1.3500000000000000e+01, 0. ],
       sigma_mm:7.5000000000000000e+00, part:ring, fingertip:1 }
   - { bone:little_proximal, offset_mm:[ 0., 9.2500000000000000e+00, 0. ],
       sigma_mm:8., part:little, fingertip:0 }
   - { bone:little_proximal, offset_mm:[ 0., 2.7750000000000000e+01, 0. ],
       sigma_mm:8., part:little, fingertip:0 }
   - { bone:little_middle, offset_mm:[ 0., 11., 0. ], sigma_mm:7.,
       part:little, fingertip:0 }
   - { bone:little_distal, offset_mm:[ 0., 1.2500000000000000e+01, 0. ],
       sigma_mm:6.5000000000000000e+00, part:little, fingertip:1 }
