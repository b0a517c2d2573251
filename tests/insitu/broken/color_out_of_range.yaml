# expect: 2 is outside [0, 1]
# at: 5:38
scenes:
  - name: a
    isosurfaces: [{level: 1, color: [2, 0, 0]}]
    views: [{name: v}]
