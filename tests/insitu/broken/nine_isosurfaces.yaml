# expect: scenes[0].isosurfaces: scene.isosurfaces: at most 8 per scene
# at: 5:18
scenes:
  - name: a
    isosurfaces: [{level: 1}, {level: 2}, {level: 3}, {level: 4}, {level: 5}, {level: 6}, {level: 7}, {level: 8}, {level: 9}]
    views: [{name: v}]
