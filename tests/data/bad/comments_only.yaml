# expect: comments_only.yaml:1:1: the file is empty
