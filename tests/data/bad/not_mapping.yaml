# expect: the top level is not a mapping
- 1
- 2
