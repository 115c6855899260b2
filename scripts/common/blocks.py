"""The generated blocks of README.md and docs/: the text between `begin` and the next END marker is replaced."""
import os
import sys

END = "<!-- END GENERATED -->"


def replace_block(path, block, begin):
    """Writes `block` between `begin` and the END marker after it (atomically, and only if it changed)."""
    with open(path) as f:
        text = f.read()
    i = text.find(begin)
    j = text.find(END, i + 1)
    if i < 0 or j < 0:
        sys.exit(f"error: {path}: generated-block markers not found")
    new = text[: i + len(begin)] + "\n" + block + text[j:]
    if new != text:
        with open(path + ".tmp", "w") as f:
            f.write(new)
        os.replace(path + ".tmp", path)
