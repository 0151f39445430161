#!/usr/bin/python3
"""The folders of a room (common/hil/, emulator/hil/emu/, controller/hil/ctl/, ...) as layers: prints each folder-to-folder include arrow
(`session -> net (3)`: three includes of hil/net/ in hil/session/) and the order they
allow, lowest first; exits 1 if the arrows run in a cycle (a folder that includes, through
others, itself), naming the folders in it.

  /usr/bin/python3 scripts/check-layers.py [common/hil | emulator/hil/emu | ...]
"""
import pathlib
import re
import sys

def include_pattern(root):
    """Includes of root's folders: "hil/X/" for common/hil, "hil/emu/X/" for emulator/hil/emu."""
    prefix = "hil/" if root.name == "hil" else "hil/" + root.name + "/"
    return re.compile(r'^\s*#\s*include\s+"' + re.escape(prefix) + r'([a-z_0-9]+)/', re.MULTILINE)


def arrows(root):
    """{(from, to): count} over the folders of root, own-folder includes left out."""
    found = {}
    INCLUDE = include_pattern(root)
    for folder in sorted(p for p in root.iterdir() if p.is_dir()):
        for source in sorted(folder.rglob("*")):
            if source.suffix not in (".h", ".cpp") or not source.is_file():
                continue
            for to in INCLUDE.findall(source.read_text()):
                if to != folder.name and (root / to).is_dir():
                    key = (folder.name, to)
                    found[key] = found.get(key, 0) + 1
    return found


def layers(folders, edges):
    """The folders lowest first (each after what it includes), and those in cycles."""
    below = {f: {to for (fr, to) in edges if fr == f} for f in folders}
    order = []
    while True:
        ready = sorted(f for f in below if not below[f] - set(order))
        if not ready:
            break
        order += ready
        for f in ready:
            del below[f]
    # What is left includes a cycle; peel off the folders above it to name the cycle only.
    while True:
        top = [f for f in below if not any(f in to for to in below.values())]
        if not top:
            return order, sorted(below)
        for f in top:
            del below[f]


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else
                        pathlib.Path(__file__).resolve().parent.parent / "common" / "hil")
    edges = arrows(root)
    for (fr, to), n in sorted(edges.items()):
        print(f"{fr} -> {to} ({n})")
    folders = sorted(p.name for p in root.iterdir() if p.is_dir())
    order, cyclic = layers(folders, edges)
    print("layers, lowest first: " + ", ".join(order))
    if cyclic:
        print("include cycle among: " + ", ".join(cyclic), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
