# expect: an orbit key in a view with an 'eye'
# at: 6:48
scenes:
  - name: a
    isosurfaces: [{level: 1}]
    views: [{name: v, eye: [0, 0, 5], azimuth: 30}]
