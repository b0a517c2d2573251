# expect: another scene is called 'a'
# at: 7:11
scenes:
  - name: a
    isosurfaces: [{level: 1}]
    views: [{name: v}]
  - name: a
    isosurfaces: [{level: 1}]
    views: [{name: v}]
