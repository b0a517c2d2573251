# expect: 0 is outside (0, 1]
# at: 5:39
scenes:
  - name: a
    isosurfaces: [{level: 1, opacity: 0}]
    views: [{name: v}]
