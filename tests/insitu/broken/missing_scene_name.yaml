# expect: missing required key 'name'
# at: 4:5
scenes:
  - isosurfaces: [{level: 1}]
    views: [{name: v}]
