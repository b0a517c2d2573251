# expect: expected a mapping of keys, got a sequence
# at: 3:1
- scenes
