# expect: 0 is outside [1, 1024]
# at: 3:23
output: {queue_depth: 0}
scenes:
  - name: a
    isosurfaces: [{level: 1}]
    views: [{name: v}]
