# expect: 12 is outside [0, 9]
# at: 3:21
output: {png_level: 12}
scenes:
  - name: a
    isosurfaces: [{level: 1}]
    views: [{name: v}]
