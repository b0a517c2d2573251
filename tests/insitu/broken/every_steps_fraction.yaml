# expect: expected a whole number, got 2.5
# at: 7:28
scenes:
  - name: a
    isosurfaces: [{level: 1}]
    views: [{name: v}]
    trigger: {every_steps: 2.5}
