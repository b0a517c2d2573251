# expect: expected a mapping of keys, got 'hello'
# at: 3:1
hello
