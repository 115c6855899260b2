# expect: an alias refers to a node that contains it (got a cycle
a: &a [1, 2, 3]
b: &b [*a, *b]
