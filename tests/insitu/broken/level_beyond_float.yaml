# expect: scenes[0].isosurfaces[0].level: scene.isosurfaces[0].level must be finite and within float's range
# at: 5:27
scenes:
  - name: a
    isosurfaces: [{level: 1e39}]
    views: [{name: v}]
