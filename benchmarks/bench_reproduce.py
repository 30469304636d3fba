"""Time ``biqs reproduce`` (all 25 figures, their data and the claims report), per figure."""

from __future__ import annotations

import tempfile
import time

from biqs.paper import reproduce


def run() -> dict:
    with tempfile.TemporaryDirectory() as out:
        start = time.perf_counter()
        summary = reproduce(out, progress=False)
        total = time.perf_counter() - start
    per_figure = {("claims" if n == 0 else f"fig{n:02d}"): round(item["seconds"], 3)
                  for n, item in summary.items()}
    return {"benchmark": "make reproduce after installation (figures 5-29 + claims)",
            "total_seconds": total, "seconds": per_figure}


if __name__ == "__main__":
    import json

    print(json.dumps(run(), indent=2))
