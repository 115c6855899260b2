"""The scripts' modules are files under scripts/, not an installed package: put their directories on the path."""
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
for d in ("common", "paper"):
    sys.path.insert(0, os.path.join(ROOT, "scripts", d))
