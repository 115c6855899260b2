# expect: the top level is not a mapping
just a string
