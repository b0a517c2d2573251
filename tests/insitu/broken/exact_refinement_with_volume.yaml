# expect: scenes[0].options.refinement: options.refinement: exact is for isosurface-only scenes
# at: 7:27
scenes:
  - name: a
    volume: {range: [0, 2], gaussian: {centre: 1, width: 0.1, peak: 1}}
    views: [{name: v}]
    options: {refinement: exact}
