# expect: did you mean 'step'?
# at: 7:15
scenes:
  - name: a
    isosurfaces: [{level: 1}]
    views: [{name: v}]
    options: {stpe: 0.5}
