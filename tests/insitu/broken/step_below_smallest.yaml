# expect: scenes[0].options.step: options.step must lie in [1/1024, 8]
# at: 7:21
scenes:
  - name: a
    isosurfaces: [{level: 1}]
    views: [{name: v}]
    options: {step: 0.0001}
