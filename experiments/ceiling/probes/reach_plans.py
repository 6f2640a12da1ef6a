"""`crilx-ceiling` with the reach expert swapped for one of the other plans of `reach_dot.py`: a side-by-side of
plans in closed loop, each collecting its own demonstrations (the plan's version keys the demonstration cache).

    python reach_plans.py PLAN --demos 20 preset=quick task_sequence.limit=1 seed=0 data.workers=1 \
        threads=1 eval.workers=1 progress=false out_root=/work/reach_plans/PLAN

PLAN: registered | x-then-y | beside | y-then-x. `data.workers=1` keeps collection in this process, where the swap is
made. x-then-y is version 3 (registered before version 5); y-then-x makes version 5's moves.
"""

from __future__ import annotations

import sys

from reach_dot import BesideTheRay, XThenY, YThenX

from crilx.cli.ceiling import main
from crilx.experts.base import EXPERTS

PLANS = {"beside": BesideTheRay, "x-then-y": XThenY, "y-then-x": YThenX}

if __name__ == "__main__":
    plan = sys.argv.pop(1)
    if plan != "registered":
        if plan not in PLANS:
            raise SystemExit(f"unknown plan '{plan}'; allowed: registered, {', '.join(PLANS)}")
        if not any(a == "data.workers=1" for a in sys.argv):
            raise SystemExit("data.workers=1 is needed: the swapped expert exists only in this process")
        EXPERTS._items["reach-v3"] = PLANS[plan]  # the registry refuses a second registration by design
    sys.exit(main(sys.argv[1:]))
