# expect: values must not decrease
# at: 7:30
scenes:
  - name: a
    volume:
      range: [0, 1]
      extinction: [[0.5, 1], [0.2, 1]]
    views: [{name: v}]
