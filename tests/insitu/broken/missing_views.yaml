# expect: missing required key 'views'
# at: 4:5
scenes:
  - name: a
    isosurfaces: [{level: 1}]
