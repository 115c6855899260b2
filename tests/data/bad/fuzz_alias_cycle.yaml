# expect: an alias refers to a node that contains it
a: &a ["lol","lol","lol","lol","lol","lol","lol","lol","lol 0.01}
fa"]
b: &b [*a,*a,*a,,*b,*b,*b,*b]
d: &d ™*c,*c,*c,*c,*dc,*c,*c,*ce [*d,*d,*d,*d,*d,*d,*d,*d,*d]
#SET   [*h,*h,*h,*h:,*h,*h,*h,*h,*h]
