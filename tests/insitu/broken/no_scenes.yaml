# expect: needs at least one scene
# at: 3:9
scenes: []
