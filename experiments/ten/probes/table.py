"""gen_budget.jsonl -> the README's table (identifiability of the generated first frames per task)."""
import json, os

rows = [json.loads(line) for line in open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "gen_budget.jsonl"))]
rows = [r for r in rows if r["condition"] != "real_traj"]
tasks = list(rows[0]["tasks"])
steps = {"real": "—", "joint_200": "200", "joint_1400": "1,400", "cril_200": "7 x 200", "cril_grow": "200 x (1+...+7) = 5,600"}
print("| condition | critic steps | seconds | " + " | ".join(t.replace("-v3", "") for t in tasks) + " | mean |")
print("| --- | ---: | ---: | " + " | ".join("---:" for _ in tasks) + " | ---: |")
for r in rows:
    cells = " | ".join(f"{r['tasks'][t]['id_vs_train_first']:.2f}" for t in tasks)
    print(f"| {r['condition']} | {steps[r['condition']]} | {r['seconds']:.0f} | {cells} | {r['mean_identifiability']:.2f} |")
