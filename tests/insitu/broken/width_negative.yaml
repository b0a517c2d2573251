# expect: -4 is outside [1, 16384]
# at: 4:10
image:
  width: -4
scenes:
  - name: a
    isosurfaces: [{level: 1}]
    views: [{name: v}]
