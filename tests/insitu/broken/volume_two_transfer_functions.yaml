# expect: give exactly one of 'extinction'
# at: 6:7
scenes:
  - name: a
    volume:
      range: [0, 1]
      extinction: [[0, 1]]
      gaussian: {centre: 0.5, width: 0.1, peak: 2}
    views: [{name: v}]
