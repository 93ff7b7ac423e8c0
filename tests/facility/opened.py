#!/usr/bin/env python3
"""What a traced ethos opened (strace -f -e trace=%file): every path it wrote must lie in the
project's folder, and none it read may lie in the source or build tree, or in the test's own
folders outside the project.

    opened.py LOG CWD PROJECT FORBIDDEN...    prints each violation; exit 1 if there is one
"""
import os
import re
import sys

log, cwd, project, forbidden = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
WRITES = {"mkdir", "mkdirat", "unlink", "unlinkat", "rename", "renameat", "renameat2", "rmdir", "creat",
          "symlink", "symlinkat", "link", "linkat", "chmod", "fchmodat", "truncate", "utimensat"}
call = re.compile(r'^(?:\d+\s+)?(\w+)\((.*)\)\s+=\s+(-?\d+|\?)')


def inside(path, root):
    return path == root or path.startswith(root.rstrip("/") + "/")


bad = []
with open(log, encoding="utf-8", errors="replace") as f:
    for line in f:
        m = call.match(line)
        if not m:
            continue
        name, args, result = m.groups()
        paths = re.findall(r'"((?:[^"\\]|\\.)*)"', args)
        if not paths or result.startswith("-"):   # a failed call changed nothing and read nothing
            continue
        writes = name in WRITES or (name in ("open", "openat") and re.search(r"O_WRONLY|O_RDWR|O_CREAT", args))
        for p in paths:
            full = os.path.normpath(os.path.join(cwd, p))
            if writes and not inside(full, project) and full != "/dev/null":
                bad.append(f"wrote outside the project: {line.strip()}")
            for root in forbidden:
                if inside(full, root) and not inside(full, project):
                    bad.append(f"opened {root}: {line.strip()}")
for b in bad[:10]:
    print(b)
sys.exit(1 if bad else 0)
