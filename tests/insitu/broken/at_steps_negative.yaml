# expect: -3 is outside [0, 1e+15]
# at: 7:29
scenes:
  - name: a
    isosurfaces: [{level: 1}]
    views: [{name: v}]
    trigger: {at_steps: [1, -3]}
