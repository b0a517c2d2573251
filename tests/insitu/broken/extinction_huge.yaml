# expect: scenes[0].volume.extinction[0]: scene.volume.transfer.extinction[0].extinction must lie in [0, 1e15]
# at: 5:42
scenes:
  - name: a
    volume: {range: [0, 2], extinction: [[0, 1e20], [1, 1]]}
    views: [{name: v}]
