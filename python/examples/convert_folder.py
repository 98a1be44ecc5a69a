"""Converts every RPC model in a folder tree to .RPB (.json when GDAL's RPC
cannot hold it) in one process, skipping the other files by their kind.

    python3 convert_folder.py SRC DST

Prints one line per file: "converted", or "skipped (KIND)" with the reason.
"""
import pathlib
import sys

import rfm


def convert_folder(src, dst):
    """Returns {path: "converted" | error kind} for every file under src."""
    src, dst = pathlib.Path(src), pathlib.Path(dst)
    outcome = {}
    for path in sorted(p for p in src.rglob("*") if p.is_file()):
        try:
            model = rfm.read(path)
        except rfm.NotAModelError:
            outcome[path] = "not-a-model"      # an image, a .IMD, a README...
            continue
        except rfm.Error as e:                 # broken, unsupported, unreadable
            outcome[path] = e.kind
            print(f"{path}: skipped ({e.kind}): {e}", file=sys.stderr)
            continue
        rel = path.relative_to(src)
        suffix = ".RPB" if model.is_plain_rpc00b else ".json"
        out = dst / rel.parent / (rel.name.replace(".", "_") + suffix)
        out.parent.mkdir(parents=True, exist_ok=True)
        model.write(out, overwrite=True)
        outcome[path] = "converted"
    return outcome


if __name__ == "__main__":
    for path, what in convert_folder(sys.argv[1], sys.argv[2]).items():
        print(f"{path}: {'converted' if what == 'converted' else 'skipped (' + what + ')'}")
