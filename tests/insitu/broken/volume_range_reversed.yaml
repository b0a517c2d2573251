# expect: needs lo below hi
# at: 6:14
scenes:
  - name: a
    volume:
      range: [1, 0]
      extinction: [[0, 1]]
    views: [{name: v}]
