# expect: 9 is outside (0, 8]
# at: 7:21
scenes:
  - name: a
    isosurfaces: [{level: 1}]
    views: [{name: v}]
    options: {step: 9}
