# expect: did you mean 'scenes'?
# at: 3:1
scene:
  - name: a
    isosurfaces: [{level: 1}]
    views: [{name: v}]
