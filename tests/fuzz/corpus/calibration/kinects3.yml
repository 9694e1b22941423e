%YAML:1.0
---
kinect1:
   K: !!opencv-matrix
      rows: 3
      cols: 3
      dt: d
      data: [ 580., 0., 3.1950000000000000e+02, 0., 580.,
          2.3950000000000000e+02, 0., 0., 1. ]
   width: 640
   height: 480
   world_from_kinect: !!opencv-matrix
      rows: 4
      cols: 4
      dt: d
      data: [ 1., 0., 0., 2.7000000000000002e+00, 0., 1., 0., 0., 0., 0.,
          1., 2., 0., 0., 0., 1. ]
kinect2:
   K: !!opencv-matrix
      rows: 3
      cols: 3
      dt: d
      data: [ 580., 0., 3.1950000000000000e+02, 0., 580.,
          2.3950000000000000e+02, 0., 0., 1. ]
   width: 640
   height: 480
   world_from_kinect: !!opencv-matrix
      rows: 4
      cols: 4
      dt: d
      data: [ -5.0000424144591382e-01, -8.6602295497065007e-01, 0.,
          2.7000000000000002e+00, 8.6602295497065007e-01,
          -5.0000424144591382e-01, 0., 0., 0., 0., 1., 2., 0., 0., 0.,
          1. ]
kinect3:
   K: !!opencv-matrix
      rows: 3
      cols: 3
      dt: d
      data: [ 580., 0., 3.1950000000000000e+02, 0., 580.,
          2.3950000000000000e+02, 0., 0., 1. ]
   width: 640
   height: 480
   world_from_kinect: !!opencv-matrix
      rows: 4
      cols: 4
      dt: d
      data: [ -4.9999151707219291e-01, 8.6603030134969683e-01, 0.,
          2.7000000000000002e+00, -8.6603030134969683e-01,
          -4.9999151707219291e-01, 0., 0., 0., 0., 1., 2., 0., 0., 0.,
          1. ]
provenance: fuzz seed
