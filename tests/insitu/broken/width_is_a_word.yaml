# expect: expected a whole number, got 'wide'
# at: 3:16
image: {width: wide}
scenes:
  - name: a
    isosurfaces: [{level: 1}]
    views: [{name: v}]
