# expect: scenes[0].views[0].target: camera: eye equals target
# at: 6:47
scenes:
  - name: a
    isosurfaces: [{level: 1}]
    views: [{name: v, eye: [1, 1, 1], target: [1, 1, 1]}]
