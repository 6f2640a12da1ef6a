# Kill a smoke sweep (SIGKILL to the launcher and its workers) once one run is finished and another is mid-way,
# rerun the same command, and compare with an uninterrupted sweep of the same command in /tmp/smk.
import subprocess, os, signal, time, json, glob, sys
cmd = ["crilx","seed=0","+method=cril,cril_vae,dgr,tdgr,finetune,rehearsal,joint","preset=smoke","threads=1","eval.workers=1","progress=false","hydra/launcher=joblib","hydra.launcher.n_jobs=2","out_root=/tmp/smk2","-m"]
def res(root):
    return {p.split(root)[1]: json.load(open(p)) for p in glob.glob(f"{root}/smoke/*/seed=0/results.json")}
t=time.time()
p = subprocess.Popen(cmd, stdout=open("/tmp/smk2.log","w"), stderr=subprocess.STDOUT, start_new_session=True)
while True:
    r = res("/tmp/smk2") if os.path.isdir("/tmp/smk2/smoke") else {}
    done = [k for k,v in r.items() if v.get("status")=="complete"]
    part = [k for k,v in r.items() if v.get("status")=="partial"]
    if done and part: break
    time.sleep(0.2)
os.killpg(p.pid, signal.SIGKILL); p.wait()
before = res("/tmp/smk2")
print(f"killed after {time.time()-t:.0f} s:", {k: v["status"] + f" ({len(v['accuracy'])} tasks)" for k,v in before.items()})
logs = {k: open(f"/tmp/smk2{k.rsplit('/',1)[0]}/metrics.jsonl","rb").read() for k,v in before.items() if v["status"]=="complete"}
t=time.time()
rc = subprocess.run(cmd, stdout=open("/tmp/smk2b.log","w"), stderr=subprocess.STDOUT).returncode
print(f"rerun rc={rc} in {time.time()-t:.0f} s")
after, ref = res("/tmp/smk2"), res("/tmp/smk")
for k in sorted(ref):
    same = after[k]["accuracy"] == ref[k]["accuracy"] and after[k]["success"] == ref[k]["success"]
    print(k, after[k]["status"], "equal to uninterrupted:", same)
for k, b in logs.items():
    print("finished before the kill, log untouched:", k, open(f"/tmp/smk2{k.rsplit('/',1)[0]}/metrics.jsonl","rb").read() == b)
