# expect: scenes[0].views[0].up: camera: up is parallel to the view direction
# at: 6:62
scenes:
  - name: a
    isosurfaces: [{level: 1}]
    views: [{name: v, eye: [1, 0, 5], target: [1, 0, 0], up: [0, 0, 1]}]
