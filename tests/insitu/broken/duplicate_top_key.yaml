# expect: duplicate key
# at: 8:1
output: {directory: a}
scenes:
  - name: a
    isosurfaces: [{level: 1}]
    views: [{name: v}]
output: {directory: b}
